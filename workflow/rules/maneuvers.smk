# The paper's extension (docs/preregistration.md, "The paper's extension"; docs/maneuvers.md): the
# headline family's first cities flown with the paper's four moves and with full at several
# altitude levels, claims M1-M5 and fig8, in results/<run>/maneuvers/. Its own target:
# `snakemake maneuvers` (the default run reads none of it).

MANEUVER_OUTPUTS = [
    results(f"maneuvers/{table}")
    for table in ("claims.csv", "claims.md", "designs.csv", "altitude.csv")
] + figure_files(MANEUVER_FIGURES)


rule maneuvers:
    input:
        MANEUVER_OUTPUTS,
    localrule: True


rule maneuvers_batch:
    output:
        results("maneuvers/batches/cities{first}-{last}.npz"),
    log:
        logs("maneuvers/batches/cities{first}-{last}.log"),
    benchmark:
        benchmarks("maneuvers/batches/cities{first}-{last}.tsv")
    params:
        code=code("maneuvers_batch.py", "online", "dqn", plugins=PLUGINS),
        # what a chunk depends on: a changed key elsewhere reruns no chunk
        config=conf.study_config(config),
    script:
        "../scripts/maneuvers_batch.py"


rule maneuvers_tables:
    input:
        batches=[
            results(f"maneuvers/batches/cities{first}-{last}.npz")
            for first, last in conf.seed_batches(
                config["maneuvers"]["cities"], config["maneuvers"]["cities_per_job"]
            )
        ],
    output:
        claims=results("maneuvers/claims.csv"),
        md=results("maneuvers/claims.md"),
        designs=results("maneuvers/designs.csv"),
        altitude=results("maneuvers/altitude.csv"),
    log:
        logs("maneuvers/tables.log"),
    localrule: True
    params:
        code=code("maneuvers_tables.py"),
        durations=FIG["durations"],
        block_slots=CITIES["block_slots"],
        claims=config["claims"],
        root_seed=config["root_seed"],
    script:
        "../scripts/maneuvers_tables.py"


rule fig8:
    input:
        designs=results("maneuvers/designs.csv"),
        altitude=results("maneuvers/altitude.csv"),
    output:
        **figure_outputs("fig8"),
    log:
        logs("figures/fig8_maneuvers.log"),
    localrule: True
    params:
        code=code("figures/fig8_maneuvers.py"),
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig8_maneuvers.py"
