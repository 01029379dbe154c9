"""The config's plug-in policies (``policies`` entries ``{name, entry, params}``): their names,
their checks and the files their jobs track. :mod:`uavmaneuver.pipeline.configuration` exports them."""


def plugin_policies(config):
    """The plug-in agents of ``policies``, in config order: name -> {"entry", "params"}."""
    return {p["name"]: {"entry": p["entry"], "params": dict(p.get("params") or {})}
            for p in config["policies"] if isinstance(p, dict)}


def policy_names(config):
    """Every policy of ``policies`` by name, built-in and plug-in, in config order."""
    return [p["name"] if isinstance(p, dict) else p for p in config["policies"]]


def check_plugins(config):
    """Each plug-in imports and has the agent interface, under a name of its own (a built-in's
    name would share that policy's random stream); a ValueError naming the entry otherwise."""
    from ..agents.plugins import check_entry
    from ..names import CITY_POLICIES, FAIR_POLICIES, NETWORK_LEARNERS

    built_in = CITY_POLICIES + FAIR_POLICIES + NETWORK_LEARNERS
    for name in dict.fromkeys(p["name"] for p in config["policies"] if isinstance(p, dict)):
        entries = [p["entry"] for p in config["policies"] if isinstance(p, dict) and p["name"] == name]
        if name in built_in:
            raise ValueError(f"policies: plug-in name {name!r} is a built-in policy's; give the plug-in a name "
                             f"of its own (built-in: {', '.join(built_in)})")
        if len(entries) > 1:
            raise ValueError(f"policies (with plugins): {len(entries)} plug-ins are named {name!r} (entries "
                             f"{', '.join(map(repr, entries))}); give each a name of its own")
    for name, spec in plugin_policies(config).items():
        try:
            check_entry(spec["entry"], spec["params"])
        except ValueError as err:
            raise ValueError(f"policies: plug-in {name!r}: {err}") from None


def plugin_source(entry):
    """The file of a plug-in's module (a tracked input: editing the agent reruns its jobs),
    relative to the working directory when it lies in it, so a copied workflow tracks its own."""
    import importlib.util
    import os

    origin = importlib.util.find_spec(entry.partition(":")[0]).origin
    relative = os.path.relpath(origin)
    return origin if relative.startswith("..") else relative
