# Scenarios: city, grid, user walks and exact LoS flags; and the oracle's expected-rate table.


rule scenario:
    output:
        results("scenarios/{scenario}.npz"),
    log:
        logs("scenario/{scenario}.log"),
    benchmark:
        benchmarks("scenario/{scenario}.tsv")
    params:
        code=code("scenario.py", "sightlines"),
        section=lambda w: conf.scenario_section(config, w.scenario)[0],
        horizon=lambda w: conf.scenario_section(config, w.scenario)[1],
        root_seed=config["root_seed"],
    script:
        "../scripts/scenario.py"


rule expected_rate:
    input:
        scenario=results("scenarios/{scenario}.npz"),
    output:
        results("expected/{scenario}.npz"),
    log:
        logs("expected_rate/{scenario}.log"),
    benchmark:
        benchmarks("expected_rate/{scenario}.tsv")
    params:
        code=code("expected_rate.py", "symmetric"),
        channel=config["channel"],
        mc_samples=config["oracle"]["mc_samples"],
        root_seed=config["root_seed"],
        symmetric=lambda w: w.scenario == MAIN,  # the fair oracle flies the main scenario only
    script:
        "../scripts/expected_rate.py"
