# The city ensemble: every policy on many generated cities, several cities per job.


rule city_batch:
    output:
        results("cities/{family}/cities{first}-{last}.npz"),
    log:
        logs("cities/{family}/cities{first}-{last}.log"),
    benchmark:
        benchmarks("cities/{family}/cities{first}-{last}.tsv")
    wildcard_constraints:
        family="|".join(map(re.escape, FAMILIES)),
    params:
        code=code("city_batch.py", "online", plugins=PLUGINS),
        config=lambda w: conf.city_config(config, w.family),
        seeds=lambda w: FAMILIES[w.family][2],
    script:
        "../scripts/city_batch.py"
