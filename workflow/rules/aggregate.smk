# Tidy tables from the runs, one rule each: results/<run>/aggregates/<table>.csv.


rule aggregate_convergence:
    input:
        **main_runs(CONVERGENCE_POLICIES),
    output:
        results("aggregates/convergence.csv"),
    log:
        logs("aggregate/convergence.log"),
    localrule: True
    params:
        code=code("tables/convergence.py"),
        policies=CONVERGENCE_POLICIES,
        window=FIG["moving_average_slots"],
        stride=FIG["convergence_stride_slots"],
    script:
        "../scripts/tables/convergence.py"


rule aggregate_duration:
    input:
        **main_runs(DURATION_POLICIES),
    output:
        results("aggregates/duration.csv"),
    log:
        logs("aggregate/duration.log"),
    localrule: True
    params:
        code=code("tables/duration.py"),
        policies=DURATION_POLICIES,
        durations=FIG["durations"],
    script:
        "../scripts/tables/duration.py"


rule aggregate_regret:
    input:
        **main_runs(conf.policy_names(config)),
    output:
        results("aggregates/regret.csv"),
    log:
        logs("aggregate/regret.log"),
    localrule: True
    params:
        code=code("tables/regret.py"),
        policies=conf.policy_names(config),
    script:
        "../scripts/tables/regret.py"


rule aggregate_learning:
    input:
        **{s: run_files(MAIN, names.SHOWCASE_LEARNER, s) for s in LEARNING_SETS},
    output:
        results("aggregates/learning.csv"),
    log:
        logs("aggregate/learning.log"),
    localrule: True
    params:
        code=code("tables/learning.py"),
        learning={s: conf.learning_section(config, s) for s in LEARNING_SETS},
    script:
        "../scripts/tables/learning.py"


rule aggregate_locations:
    input:
        **main_runs(names.LEARNERS),
        scenario=MAIN_SCENARIO_FILE,
    output:
        results("aggregates/locations.csv"),
    log:
        logs("aggregate/locations.log"),
    localrule: True
    params:
        code=code("tables/locations.py"),
        policies=names.LEARNERS,
        slots=FIG["location_slots"],
        seed=FIG["representative_seed"],
    script:
        "../scripts/tables/locations.py"


rule aggregate_occupancy:
    input:
        runs=run_files(MAIN, names.SHOWCASE_LEARNER),
        scenario=MAIN_SCENARIO_FILE,
    output:
        results("aggregates/occupancy.csv"),
    log:
        logs("aggregate/occupancy.log"),
    localrule: True
    params:
        code=code("tables/occupancy.py"),
        from_slot=FIG["occupancy_from_slot"],
    script:
        "../scripts/tables/occupancy.py"


rule aggregate_study_mismatch:
    input:
        runs=study_files("mismatch"),
    output:
        results("aggregates/study_mismatch.csv"),
    log:
        logs("aggregate/study_mismatch.log"),
    localrule: True
    params:
        code=code("tables/study.py"),
        study="mismatch",
        groups=study_groups("mismatch"),
        parameter=names.STUDIES["mismatch"],
        expert_cd=mismatch_grid(),
        versus_policy=None,
        versus_value=mismatch_reference(),
    script:
        "../scripts/tables/study.py"


rule aggregate_study_speed:
    input:
        runs=study_files("speed"),
    output:
        results("aggregates/study_speed.csv"),
    log:
        logs("aggregate/study_speed.log"),
    localrule: True
    params:
        code=code("tables/study.py"),
        study="speed",
        groups=study_groups("speed"),
        parameter=names.STUDIES["speed"],
        expert_cd=[],
        versus_policy="heuristic",
        versus_value=None,
    script:
        "../scripts/tables/study.py"


rule aggregate_study_users:
    input:
        runs=study_files("users"),
    output:
        results("aggregates/study_users.csv"),
    log:
        logs("aggregate/study_users.log"),
    localrule: True
    params:
        code=code("tables/study.py"),
        study="users",
        groups=study_groups("users"),
        parameter=names.STUDIES["users"],
        expert_cd=[],
        versus_policy="heuristic",
        versus_value=None,
    script:
        "../scripts/tables/study.py"


rule aggregate_study_density:
    input:
        runs=study_files("density"),
    output:
        results("aggregates/study_density.csv"),
    log:
        logs("aggregate/study_density.log"),
    localrule: True
    params:
        code=code("tables/study.py"),
        study="density",
        groups=study_groups("density"),
        parameter=names.STUDIES["density"],
        expert_cd=[],
        versus_policy="heuristic",
        versus_value=None,
    script:
        "../scripts/tables/study.py"


rule aggregate_regime_map:
    input:
        **{
            f"level{i}": city_batches(conf.map_family(config, share))
            for i, share in enumerate(CITIES["map"]["built_share"])
        },
    output:
        map=results("aggregates/regime_map.csv"),
        cities=results("aggregates/city_effects.csv"),
    log:
        logs("aggregate/regime_map.log"),
    localrule: True
    params:
        code=code("tables/regime_map.py"),
        built_share=CITIES["map"]["built_share"],
        families=[conf.map_family(config, s) for s in CITIES["map"]["built_share"]],
        headline=CITIES["headline"],
        durations=FIG["durations"],
        block_slots=CITIES["block_slots"],
        claims={**config["claims"], "moving_average_slots": FIG["moving_average_slots"]},
        root_seed=config["root_seed"],
    script:
        "../scripts/tables/regime_map.py"


rule aggregate_ensemble_convergence:
    input:
        batches=city_batches(CITIES["headline"]),
    output:
        results("aggregates/ensemble_convergence.csv"),
    log:
        logs("aggregate/ensemble_convergence.log"),
    localrule: True
    params:
        code=code("tables/ensemble_convergence.py"),
        policies=CONVERGENCE_POLICIES,
        window=FIG["moving_average_slots"],
        stride=FIG["convergence_stride_slots"],
        block_slots=CITIES["block_slots"],
        resamples=config["claims"]["bootstrap_resamples"],
        root_seed=config["root_seed"],
    script:
        "../scripts/tables/ensemble_convergence.py"


rule aggregate_ensemble_duration:
    input:
        batches=city_batches(CITIES["headline"]),
    output:
        results("aggregates/ensemble_duration.csv"),
    log:
        logs("aggregate/ensemble_duration.log"),
    localrule: True
    params:
        code=code("tables/ensemble_duration.py"),
        policies=DURATION_POLICIES,
        resamples=config["claims"]["bootstrap_resamples"],
        root_seed=config["root_seed"],
    script:
        "../scripts/tables/ensemble_duration.py"


rule aggregate_fairness:
    input:
        batches=city_batches(CITIES["headline"]),
    output:
        results("aggregates/fairness.csv"),
    log:
        logs("aggregate/fairness.log"),
    localrule: True
    params:
        code=code("tables/fairness.py"),
        policies=FAIR_TABLE_POLICIES,
        resamples=config["claims"]["bootstrap_resamples"],
        root_seed=config["root_seed"],
    script:
        "../scripts/tables/fairness.py"


rule aggregate_fairness_illustrative:
    input:
        **main_runs(MAIN_FAIR_POLICIES),
    output:
        results("aggregates/fairness_illustrative.csv"),
    log:
        logs("aggregate/fairness_illustrative.log"),
    localrule: True
    params:
        code=code("tables/fairness_illustrative.py"),
        policies=MAIN_FAIR_POLICIES,
    script:
        "../scripts/tables/fairness_illustrative.py"


# Every design against every other over the headline cities (docs/preregistration.md, registration 6).
DESIGN_TABLES = [
    results(f"aggregates/{t}.csv")
    for t in ("interquartile_mean", "probability_of_improvement", "performance_profile")
]


rule aggregate_interquartile_mean:
    input:
        batches=city_batches(CITIES["headline"]),
    output:
        results("aggregates/interquartile_mean.csv"),
    log:
        logs("aggregate/interquartile_mean.log"),
    localrule: True
    params:
        code=code("tables/interquartile_mean.py"),
        resamples=config["claims"]["bootstrap_resamples"],
        root_seed=config["root_seed"],
    script:
        "../scripts/tables/interquartile_mean.py"


rule aggregate_probability_of_improvement:
    input:
        batches=city_batches(CITIES["headline"]),
    output:
        results("aggregates/probability_of_improvement.csv"),
    log:
        logs("aggregate/probability_of_improvement.log"),
    localrule: True
    params:
        code=code("tables/probability_of_improvement.py"),
        resamples=config["claims"]["bootstrap_resamples"],
        root_seed=config["root_seed"],
    script:
        "../scripts/tables/probability_of_improvement.py"


rule aggregate_performance_profile:
    input:
        batches=city_batches(CITIES["headline"]),
    output:
        results("aggregates/performance_profile.csv"),
    log:
        logs("aggregate/performance_profile.log"),
    localrule: True
    params:
        code=code("tables/performance_profile.py"),
        resamples=config["claims"]["bootstrap_resamples"],
        root_seed=config["root_seed"],
        points=FIG["profile_points"],
    script:
        "../scripts/tables/performance_profile.py"
