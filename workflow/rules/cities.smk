# The city ensemble: every policy on many generated cities, several cities per job.

CITIES = config["cities"]
FAMILIES = conf.city_families(config)


def city_batches(family):
    """Batch artifacts of one family: cities first..last of it."""
    count = FAMILIES[family][1]
    return [
        results(f"cities/{family}/cities{first}-{last}.npz")
        for first, last in conf.seed_batches(count, CITIES["cities_per_job"])
    ]


rule city_batch:
    input:
        code=code("city_batch.py", "online"),
    output:
        results("cities/{family}/cities{first}-{last}.npz"),
    log:
        logs("cities/{family}/cities{first}-{last}.log"),
    benchmark:
        benchmarks("cities/{family}/cities{first}-{last}.tsv")
    wildcard_constraints:
        family="|".join(FAMILIES),
    params:
        config=lambda w: conf.city_config(config, w.family),
        seeds=lambda w: FAMILIES[w.family][2],
    script:
        "../scripts/city_batch.py"
