# The enhanced learners' initial Q-tables, trained on an expert model at the users' start positions.


rule pretrain:
    input:
        scenario=results("scenarios/{scenario}.npz"),
    output:
        results("pretrain/{scenario}/{expert}/{lset}.npz"),
    log:
        logs("pretrain/{scenario}/{expert}/{lset}.log"),
    benchmark:
        benchmarks("pretrain/{scenario}/{expert}/{lset}.tsv")
    params:
        code=code("pretrain.py"),
        channel=config["channel"],
        expert=lambda w: EXPERTS[w.expert.removesuffix(FAIR_SUFFIX)],
        reward=lambda w: (
            "symmetric_rate" if w.expert.endswith(FAIR_SUFFIX) else "sum_rate"
        ),
        learning=lambda w: conf.learning_section(config, w.lset),
        pretrain=config["pretrain"],
        root_seed=config["root_seed"],
    script:
        "../scripts/pretrain.py"
