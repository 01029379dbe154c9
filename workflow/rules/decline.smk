# The late decline (docs/preregistration.md, "The late decline"): each design's peak and decline over the
# headline cities, and the registered test of its explanation, whose variants of the headline
# family run through the multiverse's city batches. Target: `snakemake -j2 decline`.


rule decline:
    input:
        DECLINE_OUTPUTS,
    localrule: True


rule aggregate_decline:
    input:
        batches=city_batches(DECLINE_HEADLINE),
    output:
        results("aggregates/decline.csv"),
    log:
        logs("aggregate/decline.log"),
    localrule: True
    params:
        code=code("tables/decline.py"),
        window=FIG["moving_average_slots"],
        final_window=config["claims"]["final_window_slots"],
        block_slots=CITIES["block_slots"],
        resamples=config["claims"]["bootstrap_resamples"],
        root_seed=config["root_seed"],
    script:
        "../scripts/tables/decline.py"


rule decline_batch:
    input:
        headline=decline_headline_batch,
    output:
        results("decline/batches/cities{first}-{last}.npz"),
    log:
        logs("decline/batches/cities{first}-{last}.log"),
    benchmark:
        benchmarks("decline/batches/cities{first}-{last}.tsv")
    params:
        code=code("multiverse_batch.py", "online", plugins=PLUGINS),
        config=DECLINE_CONFIG,
        family=DECLINE_HEADLINE,
        specs=DECLINE_VARIANTS,
        seeds=CITIES["seeds"],
    script:
        "../scripts/multiverse_batch.py"


rule aggregate_decline_mechanism:
    input:
        headline=city_batches(DECLINE_HEADLINE),
        variants=[
            results(f"decline/batches/cities{lo}-{hi}.npz")
            for lo, hi in DECLINE_CHUNKS
        ],
    output:
        mechanism=results("aggregates/decline_mechanism.csv"),
        predictions=results("aggregates/decline_predictions.csv"),
    log:
        logs("aggregate/decline_mechanism.log"),
    localrule: True
    params:
        code=code("tables/decline_mechanism.py"),
        cities=DECLINE["cities"],
        policies=DECLINE["policies"],
        variants=list(DECLINE_VARIANTS),
        bound=DECLINE["vanishes_below_bps_hz"],
        window=FIG["moving_average_slots"],
        final_window=config["claims"]["final_window_slots"],
        block_slots=CITIES["block_slots"],
        resamples=config["claims"]["bootstrap_resamples"],
        root_seed=config["root_seed"],
    script:
        "../scripts/tables/decline_mechanism.py"
