# Config validation, wildcard constraints, output paths and input functions shared by all rules.

from snakemake.utils import validate

from uavmaneuver import configuration as conf
from uavmaneuver.artifacts import module_sources
from uavmaneuver.runs import DEFAULT_EXPERT
from uavmaneuver.policies import POLICIES, LEARNERS

validate(config, schema="../schemas/config.schema.yaml", set_default=True)
conf.check_config(config)  # semantic checks (cells, files, names): ValueError naming the key


localrules:
    all,
    aggregate,
    aggregate_study,
    figure,
    claims,
    notebook,
    paper_inputs,
    paper,


wildcard_constraints:
    scenario=r"[A-Za-z0-9.]+",
    expert=r"[A-Za-z0-9.]+",
    lset=r"[A-Za-z0-9.]+",
    policy="|".join(POLICIES),
    first=r"\d+",
    last=r"\d+",


MAIN = conf.MAIN_SCENARIO
STUDIES = config["studies"]
STUDY_SCENARIOS = conf.study_scenarios(config)
EXPERTS = conf.expert_sections(config)


def simulation_code(*modules):
    """The package source a simulation-side step runs (the modules it uses, what they import, and
    the step glue): a tracked input, so editing a module reruns exactly the steps that use it."""
    return list(module_sources("simulation_steps", *modules))


def report_code(*modules):
    """The same for report-side steps: editing plotting or claims code reruns no simulation."""
    return list(module_sources("report_steps", *modules))


def run_files(scenario, policy, lset="paper", expert=None, n_seeds=None):
    """All seed-batch artifacts of one (scenario, learning set, policy, expert) run."""
    expert = expert or DEFAULT_EXPERT[policy]
    n_seeds = n_seeds or (config["seeds"] if scenario == MAIN else STUDIES["seeds"])
    return [
        f"results/runs/{scenario}/{lset}/{policy}/{expert}/seeds{first}-{last}.npz"
        for first, last in conf.seed_batches(n_seeds, config["seeds_per_job"])
    ]


def main_runs(policies, lset="paper"):
    return {p: run_files(MAIN, p, lset) for p in policies}


# --- simulate ---------------------------------------------------------------------------------


def simulate_inputs(w):
    inputs = {"scenario": f"results/scenarios/{w.scenario}.npz", "code": simulation_code("runs", "scenario")}
    if w.policy in LEARNERS and w.policy != "rl":
        inputs["q0"] = f"results/pretrain/{w.scenario}/{w.expert}/{w.lset}.npz"
    if w.policy in ("oracle", "static_best"):
        inputs["expected"] = f"results/expected/{w.scenario}.npz"
    return inputs


# --- aggregate: which runs feed which table ------------------------------------------------------

CONVERGENCE_POLICIES = ["rl", "enhanced_los", "enhanced_plos", "heuristic", "oracle"]
DURATION_POLICIES = ["rl", "enhanced_los", "enhanced_plos", "heuristic", "oracle", "static_best"]
LEARNER_POLICIES = ["rl", "enhanced_plos", "enhanced_los"]
FIG = config["figures"]

TABLES = {
    "convergence": {"runs": lambda: main_runs(CONVERGENCE_POLICIES),
                    "params": {"window": FIG["moving_average_slots"], "stride": FIG["convergence_stride_slots"]}},
    "duration": {"runs": lambda: main_runs(DURATION_POLICIES), "params": {"durations": FIG["durations"]}},
    "regret": {"runs": lambda: main_runs(config["policies"]), "params": {}},
    "learning": {"runs": lambda: {s: run_files(MAIN, "enhanced_plos", s) for s in config["learning_sweep"]},
                 "params": {"learning": {s: conf.learning_section(config, s) for s in config["learning_sweep"]}}},
    "locations": {"runs": lambda: main_runs(LEARNER_POLICIES),
                  "params": {"scenario_path": f"results/scenarios/{MAIN}.npz", "slots": FIG["location_slots"],
                             "seed": FIG["representative_seed"]}},
    "occupancy": {"runs": lambda: main_runs(["enhanced_plos"]),
                  "params": {"scenario_path": f"results/scenarios/{MAIN}.npz", "policy": "enhanced_plos",
                             "from_slot": FIG["occupancy_from_slot"]}},
}


def aggregate_inputs(w):
    inputs = dict(TABLES[w.table]["runs"]())
    if "scenario_path" in TABLES[w.table]["params"]:
        inputs["scenario"] = TABLES[w.table]["params"]["scenario_path"]
    return {**inputs, "code": report_code("aggregate", "runs", "scenario")}


def study_groups(study):
    """(value, policy, run files) for every point of a study; density pools its layouts."""
    n = STUDIES["seeds"]
    if study == "mismatch":
        grid = STUDIES["mismatch"]
        return [
            (conf.mismatch_expert_name(C, D), "enhanced_plos",
             run_files(MAIN, "enhanced_plos", expert=conf.mismatch_expert_name(C, D), n_seeds=n))
            for C in grid["C"] for D in grid["D"]
        ]
    if study == "speed":
        values = zip(STUDIES["user_speed_m_per_slot"], STUDY_SCENARIOS["speed"])
        return [(v, p, run_files(s, p, n_seeds=n)) for v, s in values for p in STUDIES["policies"]]
    if study == "users":
        values = zip(STUDIES["n_users"], STUDY_SCENARIOS["users"])
        return [(v, p, run_files(s, p, n_seeds=n)) for v, s in values for p in STUDIES["policies"]]
    if study == "density":
        d = STUDIES["density"]
        return [
            (v, p, [f for j in range(d["layouts"]) for f in run_files(f"density{v:g}layout{j}", p, n_seeds=n)])
            for v in d["fill_probability"] for p in STUDIES["policies"]
        ]
    raise ValueError(f"unknown study {study!r}")


STUDY_PARAMETERS = {
    "mismatch": "expert (C, D)",
    "speed": "user speed (m per slot)",
    "users": "number of users K",
    "density": "share of blocks built",
}


# --- figures ----------------------------------------------------------------------------------

FIGURES = {
    "fig1_setup": {"kind": "setup", "tables": {}, "params": {"los_slot": FIG["los_region_slot"]}, "scenario": True},
    "fig2_convergence": {"kind": "convergence", "tables": {"table": "convergence"},
                         "params": {"policies": CONVERGENCE_POLICIES}},
    "fig3_locations": {"kind": "locations", "tables": {"table": "locations", "occupancy": "occupancy"},
                       "params": {"occupancy_policy": "enhanced_plos"}, "scenario": True},
    "fig4_duration": {"kind": "duration", "tables": {"table": "duration"}, "params": {"policies": DURATION_POLICIES}},
    "fig5_learning": {"kind": "learning", "tables": {"table": "learning"}, "params": {}},
    "fig6_regret": {"kind": "regret", "tables": {"table": "regret"}, "params": {}},
    "study_mismatch": {"kind": "mismatch", "tables": {"table": "study_mismatch"}, "params": {}},
    "study_speed": {"kind": "study", "tables": {"table": "study_speed"}, "params": {"xlabel": STUDY_PARAMETERS["speed"]}},
    "study_users": {"kind": "study", "tables": {"table": "study_users"}, "params": {"xlabel": STUDY_PARAMETERS["users"]}},
    "study_density": {"kind": "study", "tables": {"table": "study_density"},
                      "params": {"xlabel": STUDY_PARAMETERS["density"]}},
}
CAPTIONS = "workflow/report/{fig}.rst"
MAIN_FIGURES = [f for f in FIGURES if f.startswith("fig")]
STUDY_FIGURES = [f for f in FIGURES if f.startswith("study")]


def figure_files(fig):
    return [f"results/figures/{fig}.{ext}" for ext in ("pdf", "png", "csv")]


ALL_FIGURES = [f for fig in MAIN_FIGURES + (STUDY_FIGURES if STUDIES["in_all"] else []) for f in figure_files(fig)]


def figure_inputs(w):
    spec = FIGURES[w.fig]
    inputs = {name: f"results/aggregates/{table}.csv" for name, table in spec["tables"].items()}
    if spec.get("scenario"):
        inputs["scenario"] = f"results/scenarios/{MAIN}.npz"
    return {**inputs, "code": report_code("plotting", "scenario")}
