"""The sensitivity studies described as they run: what each changes beside its own parameter,
read from the configuration of its scenarios (what each found: :mod:`.study_findings`).

A study's runs are not the illustrative city's main runs with one value changed: the studies of
user speed, number of users and building density run scenarios of their own (their own horizon,
``studies.horizon_slots``, and their own channel draws, which are named by the scenario), and the
users and density studies also replace the users' paths by random-waypoint walks, the density
study the buildings by a Manhattan grid. :func:`study_changes` lists these differences from the
scenario sections themselves (:func:`uavmaneuver.pipeline.configuration.scenario_section`), so that a
change to how a study builds its scenario changes what its figure and the report say. No pandas:
the workflow calls this while it builds its DAG.
"""

from collections.abc import Mapping

from ..names import MAIN_SCENARIO, STUDIES
from ..pipeline.configuration import n_users, scenario_section, study_scenarios

#: The scenario keys each study varies (its own parameter), which are not "changes".
OWN_KEYS = {"speed": ("users.speed_m_per_slot",), "users": ("users.n_users",),
            "density": ("buildings.fill_probability", "buildings.layout_seed")}
#: What every study scenario changes: the channel draws, whose streams are named by the scenario.
OWN_DRAWS = "its own channel draws"
#: Keys that belong to a mobility model: they change with it and are not listed on their own.
_MOBILITY_KEYS = ("users.mobility", "users.waypoints", "users.at_end", "users.n_users", "users.users_seed")


def _flat(section, prefix=""):
    out = {}
    for key, value in section.items():
        path = f"{prefix}{key}"
        out.update(_flat(value, f"{path}.") if isinstance(value, Mapping) else {path: value})
    return out


def _buildings_phrase(buildings, layouts):
    """The buildings of a study scenario, in words."""
    if buildings.get("layout") != "manhattan":
        return f"the buildings: a {buildings.get('layout')} layout"
    spread = buildings.get("height_std_m") or 0
    height = f"{buildings['height_m']:g} m tall" + (f" (spread {spread:g} m)" if spread else "")
    return (f"the buildings: a seeded Manhattan grid ({buildings['block_m']:g} m blocks, {buildings['street_m']:g} m "
            f"streets, {height}), {layouts} layout{'s' if layouts > 1 else ''} per setting")


def study_changes(config, study):
    """Everything study `study`'s runs change beside its own parameter, relative to the
    illustrative city's main runs, as phrases (the horizon and the seeds aside: every study table
    records its own, ``horizon_slots`` and ``n_seeds``).

    Parameters
    ----------
    config : the pipeline config (mapping)
    study : one of :data:`uavmaneuver.names.STUDIES`

    Returns
    -------
    list of str, empty when the study runs the main scenario itself (the mismatch study)
    """
    if study == "mismatch":
        return []
    scenarios = study_scenarios(config).get(study)
    if not scenarios:
        raise ValueError(f"studies: no scenarios for study {study!r}; allowed: {', '.join(study_scenarios(config))}")
    main, _ = scenario_section(config, MAIN_SCENARIO)
    own, _ = scenario_section(config, scenarios[0])
    before, after = _flat(main), _flat(own)
    changed = {k for k in before.keys() | after.keys() if before.get(k) != after.get(k)} - set(OWN_KEYS[study])
    phrases = []
    if any(k.startswith("buildings.") for k in changed):
        layouts = int(config["studies"].get("density", {}).get("layouts", 1)) if study == "density" else 1
        phrases.append(_buildings_phrase(own["buildings"], layouts))
    if "users.mobility" in changed:
        k = int(after.get("users.n_users", n_users(config)))
        count = f"{k} users" if study != "users" else "the users"
        phrases.append(f"{count} on seeded {after['users.mobility'].replace('_', '-')} walks, not the city's paths")
    elif "users.n_users" in changed:
        phrases.append(f"{after['users.n_users']} users")
    rest = sorted(k for k in changed if not k.startswith("buildings.") and k not in _MOBILITY_KEYS)
    phrases += [f"scenario.{k} = {after.get(k)}" for k in rest]
    phrases.append(OWN_DRAWS)  # streams are named by the scenario, never the main one's
    return phrases


def changes_phrase(config, study):
    """:func:`study_changes` as one sentence, for the study's figure and the report: "Beside the
    <parameter>, it changes: a; b; c.", or that it runs on the illustrative city itself."""
    changes = study_changes(config, study)
    if not changes:
        return "It runs on the illustrative city itself, as its main runs fly it."
    return f"Beside the {STUDIES[study]}, it changes: " + "; ".join(changes) + "."


def mixed_phrase(config, studies):
    """Which of `studies` change more than their own parameter and their channel draws (so their
    results mix the two), as a sentence; empty when none does."""
    mixed = [s for s in studies if set(study_changes(config, s)) - {OWN_DRAWS}]
    if not mixed:
        return ""
    names = mixed[0] if len(mixed) == 1 else ", ".join(mixed[:-1]) + f" and {mixed[-1]}"
    verb = "changes" if len(mixed) == 1 else "change"
    return (f"The {names} {'study' if len(mixed) == 1 else 'studies'} thus {verb} more than the quantity "
            f"{'it varies' if len(mixed) == 1 else 'they vary'}, so {'its' if len(mixed) == 1 else 'their'} results "
            "mix the two.")
