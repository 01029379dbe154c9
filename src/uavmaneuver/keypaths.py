"""Config values named by dotted key paths (``learning.offgrid_penalty``), and stable names for
sets of them: what a multiverse reading sets, and how a specification is named. Standard library
only, so that tables and figures can name specifications without loading simulation code."""

import copy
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


def spec_id(readings):
    """Stable name of a specification from its readings ((key path, value) pairs or a mapping):
    ``spec-`` and ten hex digits of a hash of their canonical text, whatever their order."""
    return "spec-" + hashlib.sha256(canonical(dict(readings)).encode()).hexdigest()[:10]
