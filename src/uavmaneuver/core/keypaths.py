"""Config values named by dotted key paths (``learning.offgrid_penalty``), and stable names for
sets of them: what a multiverse reading sets, whether the config schema has the key, and how a
specification is named. Standard library
only, so that tables and figures can name specifications without loading simulation code."""

import copy
import difflib
import hashlib
import json
import math
import numbers

#: Keys a reading may set although the config may lack them (their absence means the default).
OPTIONAL_KEYS = {"pretrain.budget_episodes": None, "channel.shadowing_spread": "variance_db2"}


def canonical(value):
    """A stable text form of a JSON-like value (sorted keys, no spaces): equal values, equal text."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=str)


def same_reading(a, b):
    """Whether two readings of a choice are one value: the one equality of readings, used to
    refuse a choice listing a reading twice, to match the first reading with the config's value
    and to find a specification's readings in a table.

    Written two ways or read back from a CSV, a reading is still itself: a missing value (NaN) is
    the null reading, numbers compare as numbers (10 and 10.0, a number and its text: "10"), lists
    and mappings item by item. Python's ``==`` never finds two values equal that this does not, so
    a choice's readings, distinct here, are distinct for ``==`` as well.
    """
    a, b = (None if isinstance(v, float) and math.isnan(v) else v for v in (a, b))
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, numbers.Real) or isinstance(b, numbers.Real):
        x = _as_number(a)
        return (x is not None and x == _as_number(b)) or str(a) == str(b)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(map(same_reading, a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_reading(a[k], b[k]) for k in a)
    return str(a) == str(b)


def _as_number(value):
    """`value` as a float if it is a number (numpy's scalars included) or a number's text, else None."""
    if isinstance(value, (list, tuple, dict)):
        return None
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def set_key_path(config, path, value):
    """A copy of `config` with the dotted key `path` set to `value`.

    Raises a ValueError naming the path when a section on it is missing or not a mapping, or when
    its last key does not exist (except the :data:`OPTIONAL_KEYS`): a reading of a key that no
    code reads would silently change nothing.
    """
    out = copy.deepcopy(config)
    *sections, last = path.split(".")
    node = out
    for depth, key in enumerate(sections):
        if not isinstance(node.get(key), dict):
            raise ValueError(f"multiverse: key path {path!r}: no section {'.'.join(sections[:depth + 1])!r} in the config")
        node = node[key]
    if last not in node and path not in OPTIONAL_KEYS:
        raise ValueError(f"multiverse: key path {path!r}: no key {last!r} in section {'.'.join(sections)!r}")
    node[last] = copy.deepcopy(value)
    return out


def get_key_path(config, path):
    """The value at dotted key `path` (:data:`OPTIONAL_KEYS` default to their default)."""
    node = config
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            if path in OPTIONAL_KEYS:
                return OPTIONAL_KEYS[path]
            raise ValueError(f"multiverse: key path {path!r} does not exist in the config")
        node = node[key]
    return node


def with_readings(config, readings):
    """`config` with every (key path, value) of `readings` applied, in order."""
    for path, value in dict(readings).items():
        config = set_key_path(config, path, value)
    return config


def key_path_problem(schema, path):
    """Why the dotted key `path` names no key the config `schema` (a JSON Schema) has: an unknown
    key, with the closest ones the schema allows there; None if it names one. Keys under a
    mapping of named entries (experts, families) are any name."""
    node, done = schema, []
    for key in path.split("."):
        choices = _alternatives(schema, node)
        known = [c["properties"][key] for c in choices if key in c.get("properties", {})]
        known += [c["additionalProperties"] for c in choices if isinstance(c.get("additionalProperties"), dict)]
        if not known:
            allowed = sorted({k for c in choices for k in c.get("properties", {})})
            close = " or ".join(repr(".".join([*done, c])) for c in difflib.get_close_matches(key, allowed, n=3))
            where = ".".join(done) or "the top level"
            hint = f" (did you mean {close}?)" if close else ""
            keys = f"allowed under {where}: {', '.join(allowed)}" if allowed else f"{where} has no keys"
            return f"{'.'.join([*done, key])!r} is not a known key{hint}; {keys}"
        node, done = known[0], [*done, key]
    return None


def _alternatives(schema, node):
    """`node` and the alternatives of its ``anyOf``/``oneOf``, each with its ``$ref`` resolved."""
    while "$ref" in node:
        node = schema["$defs"][node["$ref"].split("/")[-1]]
    found = [node]
    for sub in node.get("anyOf", []) + node.get("oneOf", []):
        found += _alternatives(schema, sub)
    return found


def spec_id(readings):
    """Stable name of a specification from its readings ((key path, value) pairs or a mapping):
    ``spec-`` and ten hex digits of a hash of their canonical text, whatever their order."""
    return "spec-" + hashlib.sha256(canonical(dict(readings)).encode()).hexdigest()[:10]
