# Tidy tables from the runs: one rule for the main-scenario tables, one for the studies.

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
    return {**inputs, "code": code("aggregate", "runs", "scenario")}


rule aggregate:
    input:
        unpack(aggregate_inputs),
    output:
        "results/aggregates/{table}.csv",
    wildcard_constraints:
        table="|".join(TABLES),
    params:
        runs=lambda w: TABLES[w.table]["runs"](),
        options=lambda w: TABLES[w.table]["params"],
    log:
        "logs/aggregate/{table}.log",
    script:
        "../scripts/aggregate.py"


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


rule aggregate_study:
    input:
        runs=lambda w: [f for _, _, files in study_groups(w.study) for f in files],
        code=code("aggregate", "runs"),
    output:
        "results/aggregates/study_{study}.csv",
    wildcard_constraints:
        study="|".join(STUDY_PARAMETERS),
    params:
        groups=lambda w: study_groups(w.study),
        parameter=lambda w: STUDY_PARAMETERS[w.study],
        values_cd=lambda w: [(C, D) for C in STUDIES["mismatch"]["C"] for D in STUDIES["mismatch"]["D"]],
    log:
        "logs/aggregate/study_{study}.log",
    script:
        "../scripts/aggregate_study.py"
