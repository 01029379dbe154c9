# The multiverse (config/README.md, "The multiverse"): the claims under every pre-registered reading
# of the paper's open choices, in results/<run>/multiverse/. Its own target: `snakemake multiverse`.

from uavmaneuver import multiverse

MV = multiverse.Choices.from_config(config)
MV_HEADLINE = CITIES["headline"]
MV_PREREGISTERED = MV.preregistered()
# Simulated specifications of each design, grouped by what changes a city's build (one job per
# group and chunk of cities shares that build); analysis-only readings reuse the stored curves.
MV_SIMULATED = {
    "one_at_a_time": [
        s
        for s in MV.one_at_a_time()
        if s.simulation(MV) != MV_PREREGISTERED.simulation(MV)
    ],
    "joint": MV.joint_sample(config["root_seed"]),
}
MV_ANALYSIS_ONLY = [
    s for s in MV.one_at_a_time() if s not in MV_SIMULATED["one_at_a_time"]
]
MV_GROUPS = {d: multiverse.city_groups(specs, MV) for d, specs in MV_SIMULATED.items()}
MV_CITIES = {
    "one_at_a_time": (0, CITIES["count"], CITIES["seeds"]),
    "joint": (MV.joint["first_city"], MV.joint["cities"], MV.joint["seeds"]),
    "favourable_fresh": (
        MV.favourable["first_city"],
        MV.favourable["cities"],
        MV.favourable["seeds"],
    ),
}
MV_FRESH = "fresh"
MV_OUTPUTS = [
    results(f"multiverse/{name}")
    for name in (
        "specifications.csv",
        "robustness.csv",
        "robustness.md",
        "robustness.tex",
    )
] + figure_files(["multiverse"])


def mv_readings(specs):
    """{spec_id: simulation readings as [key path, value] pairs} (a job's params)."""
    return {s.spec_id: [list(r) for r in s.simulation(MV)] for s in specs}


def mv_batches(design, group):
    first, count, _ = MV_CITIES[design]
    return [
        results(f"multiverse/batches/{design}/{group}/cities{lo}-{hi}.npz")
        for lo, hi in multiverse.city_chunks(first, count, CITIES["cities_per_job"])
    ]


def mv_parts():
    """(design, group) of every claims job: the pre-registered and analysis-only specifications
    on the headline's batches, each simulated group on its own."""
    parts = [("preregistered", "headline"), ("one_at_a_time", "analysis")]
    parts += [(d, g) for d in MV_GROUPS for g in MV_GROUPS[d]]
    return parts + [("favourable_fresh", MV_FRESH)]


def mv_part_specs(design, group):
    if design == "preregistered":
        return [MV_PREREGISTERED]
    if group == "analysis":
        return MV_ANALYSIS_ONLY
    if design == "favourable_fresh":
        return []  # picked from the joint tables when the job runs
    return MV_GROUPS[design][group]


def mv_part_batches(w):
    if w.group in ("headline", "analysis"):
        return city_batches(MV_HEADLINE)
    return mv_batches(w.design, w.group)


def mv_joint_tables():
    return [results(f"multiverse/parts/joint/{g}.csv") for g in MV_GROUPS["joint"]]


rule multiverse:
    input:
        MV_OUTPUTS,
    localrule: True


rule multiverse_batch:
    input:
        code=code("multiverse_batch.py", "online"),
        agents=[conf.plugin_source(p["entry"]) for p in PLUGINS.values()],
    output:
        results("multiverse/batches/{design}/{group}/cities{first}-{last}.npz"),
    log:
        logs("multiverse/batches/{design}/{group}/cities{first}-{last}.log"),
    benchmark:
        benchmarks("multiverse/batches/{design}/{group}/cities{first}-{last}.tsv")
    wildcard_constraints:
        design="one_at_a_time|joint",
    params:
        config=conf.city_config(config, MV_HEADLINE),
        family=MV_HEADLINE,
        specs=lambda w: mv_readings(MV_GROUPS[w.design][w.group]),
        seeds=lambda w: MV_CITIES[w.design][2],
    script:
        "../scripts/multiverse_batch.py"


use rule multiverse_batch as multiverse_favourable_batch with:
    input:
        joint=mv_joint_tables(),
        code=code("multiverse_batch.py", "online"),
        agents=[conf.plugin_source(p["entry"]) for p in PLUGINS.values()],
    wildcard_constraints:
        design="favourable_fresh",
        group=MV_FRESH,
    params:
        config=conf.city_config(config, MV_HEADLINE),
        family=MV_HEADLINE,
        specs=mv_readings(MV_SIMULATED["joint"]),
        seeds=MV_CITIES["favourable_fresh"][2],


rule multiverse_part:
    input:
        batches=mv_part_batches,
        joint=lambda w: mv_joint_tables() if w.design == "favourable_fresh" else [],
        code=code("multiverse_part.py"),
    output:
        results("multiverse/parts/{design}/{group}.csv"),
    log:
        logs("multiverse/parts/{design}/{group}.log"),
    benchmark:
        benchmarks("multiverse/parts/{design}/{group}.tsv")
    params:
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
        code=code("multiverse_tables.py"),
    output:
        specifications=results("multiverse/specifications.csv"),
        csv=results("multiverse/robustness.csv"),
        md=results("multiverse/robustness.md"),
        tex=results("multiverse/robustness.tex"),
    log:
        logs("multiverse/tables.log"),
    localrule: True
    params:
        multiverse=config["multiverse"],
        block_slots=CITIES["block_slots"],
    script:
        "../scripts/multiverse_tables.py"


rule multiverse_figure:
    input:
        specifications=results("multiverse/specifications.csv"),
        code=code("figures/multiverse.py"),
    output:
        **figure_outputs("multiverse"),
    log:
        logs("figures/multiverse.log"),
    localrule: True
    params:
        multiverse=config["multiverse"],
        block_slots=CITIES["block_slots"],
    script:
        "../scripts/figures/multiverse.py"
