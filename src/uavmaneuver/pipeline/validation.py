"""What a layered config means, checked before any job: schema errors in one line, keys that
contradict each other, entries removed with null, slots beyond the horizon, and the run's name.

Snakemake layers configs: ``config/config.yaml`` is the base, each ``--configfile`` merges over it
key by key (nested mappings merge, lists and scalars replace) and ``--config`` overrides last. A
partial file therefore inherits everything it does not say, which is what users expect, but it
also inherits keys that belong to an alternative it did not choose (the explicit city's boxes
under a generator layout): those are errors here, and null removes an inherited key or entry.
"""

import copy
import difflib
import hashlib
import json
import re
from pathlib import Path

from ..core.sources import PACKAGE_ROOT

#: The paper's configuration, the base every other config layers over (in a clone of the repository).
PAPER_CONFIG = PACKAGE_ROOT.parents[1] / "config" / "config.yaml"

#: Keys each building layout and each mobility model takes (besides ``layout`` / ``mobility``).
LAYOUT_KEYS = {
    "explicit": ("boxes",),
    "manhattan": ("block_m", "street_m", "height_m", "height_std_m", "fill_probability", "layout_seed"),
    "file": ("path",),
}
MOBILITY_KEYS = {"waypoints": ("waypoints", "at_end"), "random_waypoint": ("n_users", "users_seed")}
#: Name-keyed mappings whose entries a layered config may remove with null.
NAMED_ENTRIES = ("learning_sweep", "experts")
#: A run's name: one plain folder name (no separator; not ``.`` or ``..``, nor hidden).
RUN_NAME = r"[A-Za-z0-9][A-Za-z0-9._-]*"
#: The run name of the paper's config, reserved for it.
PAPER_RUN = "paper"


def merge(base, overlay):
    """`overlay` layered over `base` as Snakemake layers config files: mappings merge key by key,
    everything else (lists included) replaces. Returns a new dict."""
    out = copy.deepcopy(base)
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def read_yaml(path):
    """A YAML file's content, read with libyaml's safe loader where PyYAML has it (the workflow
    reads the config and its schema every time it starts: the pure-Python loader takes a tenth of
    a second for each), else the pure-Python one; both build the same objects."""
    import yaml

    return yaml.load(Path(path).read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


def layered_config(*overlays, base=None):
    """The config the pipeline would see for ``--configfile`` `overlays` (YAML paths or dicts)
    over the paper's: for using a run's config from Python (notebooks, the Gymnasium env)."""

    def read(source):
        if isinstance(source, dict):
            return source
        if not Path(source).is_file():
            raise FileNotFoundError(f"config file {str(source)!r} does not exist")
        content = read_yaml(source) or {}
        if not isinstance(content, dict):
            raise ValueError(f"config file {str(source)!r}: not a mapping of config keys (a {type(content).__name__})")
        return content

    base = PAPER_CONFIG if base is None else base
    if not Path(base).is_file():
        raise FileNotFoundError(f"the paper's config is not at {base} (package installed without the "
                                "repository?): pass a whole config as a dict")
    config = read(base)
    for overlay in overlays:
        config = merge(config, read(overlay))
    drop_removed_entries(config)
    add_plugins(config)
    return config


def coerce_strings(config, schema):
    """Read strings where the schema wants a number or a boolean, in place.

    ``--config learning='{alpha: 0.5}'`` reaches the workflow with 0.5 as the string '0.5'
    (Snakemake parses nested values without types); the schema says what it should be.
    """
    import yaml

    wanted = {"number": (int, float), "integer": (int,), "boolean": (bool,)}

    def resolve(node):
        while "$ref" in node:
            node = schema["$defs"][node["$ref"].split("/")[-1]]
        return node

    def walk(value, node):
        node = resolve(node)
        if isinstance(value, dict):
            props, extra = node.get("properties", {}), node.get("additionalProperties")
            for key, item in value.items():
                sub = props.get(key, extra if isinstance(extra, dict) else None)
                if sub is not None:
                    value[key] = walk(item, sub)
        elif isinstance(value, list) and isinstance(node.get("items"), dict):
            return [walk(item, node["items"]) for item in value]
        elif isinstance(value, str):
            types = node.get("type", [])
            allowed = tuple(t for name in ([types] if isinstance(types, str) else types) for t in wanted.get(name, ()))
            parsed = yaml.safe_load(value) if allowed else value
            if allowed and isinstance(parsed, allowed) and not (isinstance(parsed, bool) and bool not in allowed):
                return parsed
        return value

    walk(config, schema)


def schema_error(config, schema):
    """The first violation of `schema` as one sentence naming the key path and what is allowed,
    with the closest valid names for an unknown key; None if the config is valid."""
    from jsonschema import Draft202012Validator
    from jsonschema.exceptions import best_match

    error = best_match(Draft202012Validator(schema).iter_errors(config))
    if error is None:
        return None
    path = ".".join(str(p) for p in error.absolute_path)
    where = f"config key '{path}'" if path else "the config"
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        unknown = sorted(set(error.instance) - set(allowed))
        hints = []
        for key in unknown:
            close = difflib.get_close_matches(key, allowed, n=3)
            hints.append(f"'{_join(path, key)}' is not a known key" + (f" (did you mean {_names(path, close)}?)" if close else ""))
        return f"{'; '.join(hints)}; allowed under {path or 'the top level'}: {', '.join(allowed)}"
    if error.validator == "pattern":
        kind = "the name" if "propertyNames" in error.relative_schema_path else "the value"
        return f"{where}: {kind} {error.instance!r} is not allowed: it must match the pattern {error.validator_value}"
    if error.validator == "enum":
        return f"{where}: {error.instance!r} is not one of {', '.join(map(repr, error.validator_value))}"
    return f"{where}: {error.message}"


def _join(path, key):
    return f"{path}.{key}" if path else key


def _names(path, keys):
    return " or ".join(f"'{_join(path, k)}'" for k in keys)


def check_alternatives(config):
    """Raise a ValueError for keys of a building layout or mobility model other than the chosen
    one (typically inherited from the base config), naming both; keys set to null are removed."""
    for section, choice, table in (("buildings", "layout", LAYOUT_KEYS), ("users", "mobility", MOBILITY_KEYS)):
        node = config["scenario"][section]
        for key in [k for k, v in node.items() if v is None]:
            del node[key]
        chosen = node[choice]
        for other, keys in table.items():
            stray = [k for k in keys if k in node and other != chosen and k not in table[chosen]]
            if stray:
                raise ValueError(
                    f"scenario.{section}: {choice} '{chosen}' does not take {', '.join(map(repr, stray))} "
                    f"(keys of {choice} '{other}', e.g. inherited from config/config.yaml); "
                    f"set scenario.{section}.{stray[0]}: null in your config to drop it")


def drop_removed_entries(config):
    """Entries of name-keyed mappings (learning sets, experts) set to null in a layered config."""
    for section in NAMED_ENTRIES:
        entries = config.get(section) or {}
        for name in [n for n, v in entries.items() if v is None and not (section == "learning_sweep" and n == "paper")]:
            del entries[name]


def add_plugins(config):
    """Move the top-level ``plugins`` list to the end of ``policies``, in place.

    Lists replace when configs layer, so a plug-in given in ``policies`` means restating every
    built-in policy; under ``plugins`` it is added to the ones the config inherits. A ``policies``
    list holding only plug-ins (which would run no built-in policy) is an error pointing there.
    """
    plugins = config.pop("plugins", None) or []
    policies = list(config.get("policies") or [])
    if policies and not any(isinstance(p, str) for p in policies):
        raise ValueError(f"policies: {', '.join(repr(p.get('name')) for p in policies)} replaces the whole list, "
                         "so no built-in policy would run; to add plug-ins to the built-in policies, list them "
                         "under the top-level key 'plugins' (each {name, entry, params}) instead")
    config["policies"] = policies + list(plugins)


def fit_to_horizon(config):
    """Drop figure durations and slots beyond the horizon (the horizon itself is always a
    duration); returns what was changed, one sentence each, for the log."""
    horizon, fig, notes = int(config["horizon_slots"]), config["figures"], []
    durations = [n for n in fig["durations"] if 1 <= n <= horizon]
    if horizon not in durations:
        durations.append(horizon)
    if durations != fig["durations"]:
        notes.append(f"figures.durations {fig['durations']} -> {durations} (horizon_slots {horizon})")
        fig["durations"] = durations
    slots = [n for n in fig["location_slots"] if n < horizon] or [horizon - 1]
    if slots != fig["location_slots"]:
        notes.append(f"figures.location_slots {fig['location_slots']} -> {slots}")
        fig["location_slots"] = slots
    if fig["occupancy_from_slot"] >= horizon:
        notes.append(f"figures.occupancy_from_slot {fig['occupancy_from_slot']} -> {horizon // 2}")
        fig["occupancy_from_slot"] = horizon // 2
    return notes


def run_name(config, base):
    """The results folder's name: ``run`` if the config sets it, the paper's run for the base
    config itself, else a name derived from the config's content, so that no other config can
    overwrite the paper's results.

    A set ``run`` must be one plain folder name (:data:`RUN_NAME`), since it names
    ``results/<run>/``, ``logs/<run>/`` and ``benchmarks/<run>/``; and ``paper`` is reserved for
    the paper's config. A ValueError naming the key ``run`` otherwise.
    """
    name = config.get("run")
    if name is None or name == "":
        if config == base:
            return PAPER_RUN
        digest = hashlib.sha256(json.dumps(config, sort_keys=True, default=str).encode()).hexdigest()
        return f"custom-{digest[:8]}"
    name = str(name)
    if not re.fullmatch(RUN_NAME, name):
        raise ValueError(f"config key 'run': {name!r} is not a plain folder name (it names results/<run>/, "
                         "logs/<run>/ and benchmarks/<run>/); allowed: letters, digits, '.', '_' and '-', "
                         "starting with a letter or a digit")
    if name == PAPER_RUN:
        changed = differences(base, {k: v for k, v in config.items() if k != "run"})
        if changed:
            raise ValueError(f"config key 'run': {PAPER_RUN!r} is reserved for the paper's config "
                             f"(config/config.yaml alone), and this config changes {', '.join(changed[:3])}"
                             f"{' and more' if len(changed) > 3 else ''}; give the run another name, or none "
                             "(then it gets its own results/custom-<hash>/)")
    return name


def differences(old, new, prefix=""):
    """Dotted key paths at which the mappings `old` and `new` differ (keys present in one only
    included), in sorted order; a list is compared whole, values with ``==`` (as ``config ==
    base`` does)."""
    found = []
    for key in sorted(set(old) | set(new), key=str):
        path = f"{prefix}{key}"
        a, b = old.get(key, _ABSENT), new.get(key, _ABSENT)
        if isinstance(a, dict) and isinstance(b, dict):
            found += differences(a, b, f"{path}.")
        elif a != b:
            found.append(path)
    return found


_ABSENT = object()
