# The multiverse (docs/preregistration.md, "The multiverse"): the claims under every pre-registered reading
# of the paper's open choices, in results/<run>/multiverse/. Its own target: `snakemake multiverse`.


rule multiverse:
    input:
        MV_OUTPUTS,
        MV_CHECK,
    localrule: True


rule multiverse_batch:
    input:
        headline=mv_headline_batch,
    output:
        results("multiverse/batches/{design}/{group}/cities{first}-{last}.npz"),
    log:
        logs("multiverse/batches/{design}/{group}/cities{first}-{last}.log"),
    benchmark:
        benchmarks("multiverse/batches/{design}/{group}/cities{first}-{last}.tsv")
    wildcard_constraints:
        design="one_at_a_time|joint",
    params:
        code=code("multiverse_batch.py", "online", plugins=PLUGINS),
        config=conf.city_config(config, MV_HEADLINE, fairness=False),
        family=MV_HEADLINE,
        specs=lambda w: mv_readings(MV_GROUPS[w.design][w.group]),
        seeds=lambda w: MV_CITIES[w.design][2],
    script:
        "../scripts/multiverse_batch.py"


use rule multiverse_batch as multiverse_favourable_batch with:
    input:
        joint=mv_joint_tables(),
    wildcard_constraints:
        design="favourable_fresh",
        group=MV_FRESH,
    params:
        code=code("multiverse_batch.py", "online", plugins=PLUGINS),
        config=conf.city_config(config, MV_HEADLINE, fairness=False),
        family=MV_HEADLINE,
        specs=mv_readings(MV_SIMULATED["joint"]),
        seeds=MV_CITIES["favourable_fresh"][2],


rule multiverse_part:
    input:
        batches=mv_part_batches,
        joint=lambda w: mv_joint_tables() if w.design == "favourable_fresh" else [],
    output:
        claims=results("multiverse/parts/{design}/{group}.csv"),
        # each specification's per-city effects, from the same evaluation as its claims
        cities=results("multiverse/parts/{design}/{group}.cities.csv"),
    log:
        logs("multiverse/parts/{design}/{group}.log"),
    benchmark:
        benchmarks("multiverse/parts/{design}/{group}.tsv")
    wildcard_constraints:
        group=r"[^/.]+",
    params:
        code=code("multiverse_part.py", "ensemble_claims"),
        multiverse=config["multiverse"],
        config={
            "claims": config["claims"],
            "figures": FIG,
            "cities": {"block_slots": CITIES["block_slots"]},
        },
        block_slots=CITIES["block_slots"],
        specs=lambda w: [
            [s.design, [list(r) for r in s.readings]]
            for s in mv_part_specs(w.design, w.group)
        ],
        joint=[[s.design, [list(r) for r in s.readings]] for s in MV_SIMULATED["joint"]],
        root_seed=config["root_seed"],
    script:
        "../scripts/multiverse_part.py"


rule multiverse_tables:
    input:
        parts=[results(f"multiverse/parts/{d}/{g}.csv") for d, g in mv_parts()],
        # the joint specifications' city effects: the joint null test
        cities=[
            results(f"multiverse/parts/joint/{g}.cities.csv")
            for g in MV_GROUPS["joint"]
        ],
    output:
        specifications=results("multiverse/specifications.csv"),
        csv=results("multiverse/robustness.csv"),
        md=results("multiverse/robustness.md"),
        tex=results("multiverse/robustness.tex"),
        sensitivity=results("multiverse/decision_sensitivity.csv"),
    log:
        logs("multiverse/tables.log"),
    localrule: True
    params:
        code=code("multiverse_tables.py"),
        multiverse=config["multiverse"],
        block_slots=CITIES["block_slots"],
        claims=config["claims"],
        root_seed=config["root_seed"],
    script:
        "../scripts/multiverse_tables.py"


rule multiverse_figure:
    input:
        specifications=results("multiverse/specifications.csv"),
    output:
        **figure_outputs("multiverse"),
    log:
        logs("figures/multiverse.log"),
    localrule: True
    params:
        code=code("figures/multiverse.py"),
        multiverse=config["multiverse"],
        horizon_slots=config["horizon_slots"],
        # each claim's registered rule: the threshold an interval is judged against
        claims=config["claims"],
    script:
        "../scripts/figures/multiverse.py"


rule multiverse_sensitivity_figure:
    input:
        sensitivity=results("multiverse/decision_sensitivity.csv"),
    output:
        **figure_outputs("decision_sensitivity"),
    log:
        logs("figures/decision_sensitivity.log"),
    localrule: True
    params:
        code=code("figures/decision_sensitivity.py"),
        multiverse=config["multiverse"],
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/decision_sensitivity.py"


rule multiverse_check:
    input:
        robustness=results("multiverse/robustness.csv"),
        expected=MV_EXPECTED,
    output:
        results("multiverse/check.txt"),
    log:
        logs("multiverse/check.log"),
    localrule: True
    params:
        code=code("multiverse_check.py"),
    script:
        "../scripts/multiverse_check.py"
