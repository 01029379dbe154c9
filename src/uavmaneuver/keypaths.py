"""Config values named by dotted key paths (``learning.offgrid_penalty``), and stable names for
sets of them: what a multiverse reading sets, and how a specification is named. Standard library
only, so that tables and figures can name specifications without loading simulation code."""

import copy
import hashlib
import json

#: Keys a reading may set although the config may lack them (their absence means the default).
OPTIONAL_KEYS = {"pretrain.budget_episodes": None, "channel.shadowing_spread": "variance_db2"}


def canonical(value):
    """A stable text form of a JSON-like value (sorted keys, no spaces): equal values, equal text."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=str)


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
