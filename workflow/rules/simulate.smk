# One policy for one batch of seeds, simulated together in one process.


rule simulate:
    input:
        unpack(simulate_inputs),
    output:
        results("runs/{scenario}/{lset}/{policy}/{expert}/seeds{first}-{last}.npz"),
    log:
        logs("simulate/{scenario}/{lset}/{policy}/{expert}/seeds{first}-{last}.log"),
    benchmark:
        benchmarks(
            "simulate/{scenario}/{lset}/{policy}/{expert}/seeds{first}-{last}.tsv"
        )
    params:
        code=simulate_code,
        seeds=lambda w: list(range(int(w.first), int(w.last) + 1)),
        channel=config["channel"],
        learning=lambda w: conf.learning_section(config, w.lset),
        expert=lambda w: EXPERTS.get(w.expert, {}),
        root_seed=config["root_seed"],
        chunk_slots=config["chunk_slots"],
        plugin=lambda w: PLUGINS.get(w.policy, {}),
        pretrain=lambda w: (
            config["pretrain"] if w.policy in names.NETWORK_LEARNERS else {}
        ),
    script:
        "../scripts/simulate.py"
