"""From the pipeline's config dict to the package's objects, and the study variants it implies.

The pipeline names every scenario, expert and learning-parameter set; this module is the one place
that says what a name means, so rules, scripts, notebooks and tests agree.
"""

import copy

import numpy as np

from ..agents.learning import QLearningParams
from ..names import MAIN_SCENARIO, NETWORK_LEARNERS, PAPER_LEARNING_SET, POLICIES, REQUIRED_POLICIES
from ..physics.channel import ExpertModel, SegmentedChannel
from ..physics.maneuvers import check_altitudes, scenario_space, without_paper_space
from .plugin_config import check_plugins, plugin_policies, plugin_source, policy_names

__all__ = ["channel_model", "check_config", "check_maneuvers", "check_plugins", "city_config", "city_families", "expert_model",
           "expert_sections", "learning_params", "learning_section", "map_family", "mismatch_expert_name", "n_users",
           "plugin_policies", "plugin_source", "policy_names", "scenario_section", "seed_batches", "study_config",
           "study_scenarios"]


def learning_params(config, set_name=PAPER_LEARNING_SET):
    """:class:`QLearningParams` of a named set in ``learning_sweep`` (``paper`` = ``learning``)."""
    sweep = config.get("learning_sweep", {})
    if set_name != PAPER_LEARNING_SET and set_name not in sweep:
        allowed = [PAPER_LEARNING_SET, *(name for name in sweep if name != PAPER_LEARNING_SET)]
        raise ValueError(f"unknown learning set {set_name!r}; allowed: {', '.join(allowed)}")
    values = {**config["learning"], **(sweep.get(set_name) or {})}
    return QLearningParams(**values)


def channel_model(config):
    return SegmentedChannel.from_config(config["channel"])


def _fmt(value):
    return f"{value:g}"


def mismatch_expert_name(C, D):
    return f"plosC{_fmt(C)}D{_fmt(D)}"


def expert_sections(config):
    """Every expert the pipeline may need: the configured ones and the mismatch-study grid."""
    experts = dict(config["experts"])
    mismatch = config.get("studies", {}).get("mismatch")
    if mismatch:
        for C in mismatch["C"]:
            for D in mismatch["D"]:
                experts[mismatch_expert_name(C, D)] = {**config["experts"]["plos"], "C": C, "D": D}
    return experts


def expert_model(config, name):
    experts = expert_sections(config)
    if name not in experts:
        raise ValueError(f"unknown expert {name!r}; allowed: {', '.join(experts)}")
    return ExpertModel.from_config(experts[name])


def study_scenarios(config):
    """Names of the scenarios the sensitivity studies run on, grouped by study."""
    studies = config.get("studies", {})
    out = {}
    if "user_speed_m_per_slot" in studies:
        out["speed"] = [f"speed{_fmt(v)}" for v in studies["user_speed_m_per_slot"]]
    if "n_users" in studies:
        out["users"] = [f"users{k}" for k in studies["n_users"]]
    if "density" in studies:
        d = studies["density"]
        out["density"] = [
            f"density{_fmt(p)}layout{j}" for p in d["fill_probability"] for j in range(d["layouts"])
        ]
    return out


def scenario_section(config, name):
    """(scenario config dict, horizon_slots) for a scenario name; the paper's maneuvers and one
    level leave no ``maneuvers`` and ``altitudes_m`` in it (:func:`~uavmaneuver.physics.maneuvers.without_paper_space`)."""
    base = without_paper_space(copy.deepcopy(config["scenario"]))
    if name == MAIN_SCENARIO:
        return base, int(config["horizon_slots"])
    studies = config.get("studies", {})
    horizon = int(studies.get("horizon_slots", config["horizon_slots"]))
    for v in studies.get("user_speed_m_per_slot", []):
        if name == f"speed{_fmt(v)}":
            base["users"]["speed_m_per_slot"] = v
            return base, horizon
    for k in studies.get("n_users", []):
        if name == f"users{k}":
            base["users"] = {
                "mobility": "random_waypoint",
                "n_users": int(k),
                "speed_m_per_slot": base["users"]["speed_m_per_slot"],
            }
            return base, horizon
    d = studies.get("density")
    if d:
        for p in d["fill_probability"]:
            for j in range(d["layouts"]):
                if name == f"density{_fmt(p)}layout{j}":
                    base["buildings"] = {
                        "layout": "manhattan",
                        "block_m": d["block_m"],
                        "street_m": d["street_m"],
                        "height_m": d["height_m"],
                        "height_std_m": d.get("height_std_m", 0.0),
                        "fill_probability": p,
                        "layout_seed": j,
                    }
                    base["users"] = {
                        "mobility": "random_waypoint",
                        "n_users": len(config["scenario"]["users"].get("waypoints", [])) or 3,
                        "speed_m_per_slot": base["users"]["speed_m_per_slot"],
                    }
                    return base, horizon
    known = [MAIN_SCENARIO] + [s for group in study_scenarios(config).values() for s in group]
    raise ValueError(f"unknown scenario {name!r}; allowed: {', '.join(known)}")


def seed_batches(n_seeds, per_job):
    """Split seeds 0..n_seeds-1 into consecutive batches of at most `per_job`: [(first, last), ...]."""
    return [(lo, min(lo + per_job, n_seeds) - 1) for lo in range(0, n_seeds, per_job)]


def learning_section(config, set_name=PAPER_LEARNING_SET):
    """The resolved learning parameters of a named set, as a plain dict (for Snakemake params)."""
    return learning_params(config, set_name).section()


def check_config(config):
    """Semantic checks the schema cannot express, run before any job: cheap object construction
    that raises a ValueError naming the offending key."""
    _check_policies(config)
    cities = config.get("cities")
    if cities:
        families = [name for name, family in cities["families"].items() if family is not None]
        if cities["headline"] not in families:
            raise ValueError(f"cities.headline: {cities['headline']!r} is not a family of cities.families; "
                             f"families: {', '.join(families) or 'none'}")
    channel_model(config)
    for name in expert_sections(config):
        expert_model(config, name)
    for set_name in [PAPER_LEARNING_SET, *config.get("learning_sweep", {})]:
        learning_params(config, set_name)
    if PAPER_LEARNING_SET not in config.get("learning_sweep", {PAPER_LEARNING_SET: {}}):
        raise ValueError(f"learning_sweep must contain the paper's set under the name {PAPER_LEARNING_SET!r}")
    grid = _check_scenario(config["scenario"])
    _check_buildings(config["scenario"]["buildings"])
    _check_users(config["scenario"]["users"], grid)
    scenario_space(config["scenario"])  # the levels start at uav_height_m and the moves can reach them
    _check_figures(config)
    if "maneuvers" in config:
        check_maneuvers(config)


def _check_policies(config):
    """The built-in policies are known (the paper's, the references and the Q-network learners)
    and include the required ones; the plug-ins load."""
    builtin = [p for p in config["policies"] if not isinstance(p, dict)]
    for key, policies in (("policies", builtin), ("studies.policies", config.get("studies", {}).get("policies", []))):
        for policy in policies:
            if policy not in POLICIES + NETWORK_LEARNERS:
                raise ValueError(f"{key}: unknown policy {policy!r}; allowed: {', '.join(POLICIES + NETWORK_LEARNERS)}, "
                                 "or a plug-in {name: ..., entry: 'module:Class', params: {...}}")
    for required in REQUIRED_POLICIES:
        if required not in builtin:
            raise ValueError(f"policies: {required!r} is required by the figures and claims; got {builtin}")
    check_plugins(config)


def _check_scenario(sc):
    """The grid of ``scenario``, checked: the UAV starts in it and moves whole cells."""
    from ..physics.geometry import Grid

    grid = Grid(float(sc["area_m"]), int(sc["grid_cells"]))
    grid.cell_of(sc["uav_start_m"], name="scenario.uav_start_m")
    cells = sc["step_m"] / grid.cell_m
    if abs(cells - round(cells)) > 1e-9 or round(cells) < 1:
        raise ValueError(f"scenario.step_m ({sc['step_m']}) must be a whole number of cells ({grid.cell_m} m each)")
    return grid


def _check_buildings(b):
    """``scenario.buildings``: explicit boxes valid, a buildings file present and readable, a
    Manhattan layout's sizes given."""
    if b["layout"] == "explicit":
        from ..physics.geometry import check_buildings

        try:
            check_buildings(b["boxes"])
        except ValueError as err:
            raise ValueError(f"scenario.buildings.boxes: {err}") from None
    if b["layout"] == "file":
        from pathlib import Path

        if "path" not in b or not Path(b["path"]).is_file():
            raise ValueError(f"scenario.buildings.path: buildings file {b.get('path')!r} does not exist "
                             "(layout 'file' needs a CSV with columns xmin,ymin,xmax,ymax,height_m)")
        from ..physics.scenario import load_buildings_csv

        load_buildings_csv(b["path"])
    if b["layout"] == "manhattan":
        for key in ("block_m", "street_m", "height_m"):
            if key not in b:
                raise ValueError(f"scenario.buildings.{key} is required for layout 'manhattan'")


def _check_users(users, grid):
    """``scenario.users``: a count for random waypoints, paths of [x, y] points inside the area."""
    if users["mobility"] == "random_waypoint" and "n_users" not in users:
        raise ValueError("scenario.users.n_users is required for mobility 'random_waypoint'")
    if users["mobility"] == "waypoints":
        if len(users.get("waypoints", [])) == 0:
            raise ValueError("scenario.users.waypoints: need at least one user (K >= 1)")
        half = grid.area_m / 2
        for k, path in enumerate(users["waypoints"]):
            pts = np.asarray(path, float)
            if pts.ndim != 2 or pts.shape[1] != 2:
                raise ValueError(f"scenario.users.waypoints[{k}]: expected a list of [x, y] points")
            if np.any(np.abs(pts) > half):
                raise ValueError(f"scenario.users.waypoints[{k}]: points must lie in [-{half}, {half}] m")


def _check_figures(config):
    """The figures' durations and location slots lie within the horizon, the seed shown is run."""
    horizon = int(config["horizon_slots"])
    bad = [n for n in config["figures"]["durations"] if n > horizon or n < 1]
    if bad:
        raise ValueError(f"figures.durations: {bad} outside 1..horizon_slots ({horizon})")
    bad = [n for n in config["figures"]["location_slots"] if n >= horizon]
    if bad:
        raise ValueError(f"figures.location_slots: {bad} must be < horizon_slots ({horizon})")
    if config["figures"]["representative_seed"] >= config["seeds"]:
        raise ValueError("figures.representative_seed must be < seeds")


def n_users(config):
    """K of the main scenario."""
    users = config["scenario"]["users"]
    return len(users["waypoints"]) if users["mobility"] == "waypoints" else int(users["n_users"])


def map_family(config, built_share):
    """Name of the regime map's family at `built_share`: the headline family itself at its own
    share, else the headline family with alpha replaced."""
    cities = config["cities"]
    head = cities["families"][cities["headline"]]
    return cities["headline"] if built_share == head["alpha"] else f"built{_fmt(built_share)}"


def city_families(config):
    """Every family the ensemble runs: name -> (generator parameters, number of cities, seeds)."""
    cities = config["cities"]
    head = cities["families"][cities["headline"]]
    families = {cities["headline"]: (head, cities["count"], cities["seeds"])}
    for share in cities["map"]["built_share"]:
        name = map_family(config, share)
        if name not in families:
            families[name] = ({**head, "alpha": share}, cities["map"]["count"], cities["map"]["seeds"])
    return families


def city_config(config, family, fairness=True):
    """What a city batch of `family` depends on, as the config dict the ensemble reads: a changed
    city count or an unrelated key reruns no batch. ``cities.fairness`` (the fair designs and
    per-user rates) is on for the headline family only, and off everywhere with ``fairness=False``
    (the multiverse's specifications, which decide the paper's claims and ours, not fairness)."""
    keys = ("root_seed", "horizon_slots", "chunk_slots", "scenario", "channel", "experts", "learning",
            "learning_sweep", "pretrain", "policies")
    cities = {k: v for k, v in config["cities"].items() if k in ("mc_samples", "pretrain_method", "block_slots")}
    section = {k: without_paper_space(config[k]) if k == "scenario" else config[k] for k in keys}
    return {**section, "figures": {"durations": config["figures"]["durations"]},
            "cities": {**cities, "families": {family: city_families(config)[family][0]},
                       "fairness": fairness and family == config["cities"]["headline"]}}


def check_maneuvers(config):
    """The ``maneuvers`` section (the extension's study, :mod:`uavmaneuver.ensembles.maneuvers`),
    checked before any simulation: a ValueError names the key and the allowed values."""
    section = config["maneuvers"]
    check_altitudes(section["altitudes_m"], config["scenario"]["uav_height_m"], key="maneuvers.altitudes_m")
    for key, least in (("cities", 2), ("seeds", 2), ("cities_per_job", 1)):
        value = section[key]
        if isinstance(value, bool) or not isinstance(value, int) or value < least:
            raise ValueError(f"maneuvers.{key} must be an integer >= {least}, got {value!r}")
    networks = list(section["networks"])
    unknown = [n for n in networks if n not in NETWORK_LEARNERS]
    if unknown or "dqn" not in networks or len(set(networks)) != len(networks):
        raise ValueError(f"maneuvers.networks must list dqn (claims M3 and M4 compare it) and may add "
                         f"enhanced_dqn, each once; allowed: {', '.join(NETWORK_LEARNERS)}; got {networks}")


def study_config(config):
    """What the extension's batches depend on (:mod:`uavmaneuver.ensembles.maneuvers`): the
    headline family's city batch config without the fair designs (:func:`city_config`) and the
    ``maneuvers`` section, so that a key the study does not read reruns none of its jobs."""
    return {**city_config(config, config["cities"]["headline"], fairness=False), "maneuvers": config["maneuvers"]}
