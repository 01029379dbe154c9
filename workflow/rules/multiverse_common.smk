# The multiverse's specifications, grouped into jobs, and the helpers its rules use
# (workflow/rules/multiverse.smk).

from uavmaneuver.analysis import multiverse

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
# Committed verdict counts (python -m uavmaneuver.report.digest update): checked whenever they exist.
MV_EXPECTED = f"expected/{RUN}-multiverse.csv"
MV_CHECK = [results("multiverse/check.txt")] if os.path.isfile(MV_EXPECTED) else []
MV_OUTPUTS = [
    results(f"multiverse/{name}")
    for name in (
        "specifications.csv",
        "robustness.csv",
        "robustness.md",
        "robustness.tex",
        "decision_sensitivity.csv",
    )
] + figure_files(["multiverse", *INFERENCE_FIGURES])


def mv_readings(specs):
    """{spec_id: simulation readings as [key path, value] pairs} (a job's params)."""
    return {s.spec_id: [list(r) for r in s.simulation(MV)] for s in specs}


def mv_batches(design, group):
    first, count, _ = MV_CITIES[design]
    return [
        results(f"multiverse/batches/{design}/{group}/cities{lo}-{hi}.npz")
        for lo, hi in multiverse.city_chunks(first, count, CITIES["cities_per_job"])
    ]


def mv_headline_batch(w):
    """The headline's batch of the same cities: the one-at-a-time specifications take the runs
    they share with it instead of simulating them again."""
    if w.design != "one_at_a_time":
        return []
    return results(f"cities/{MV_HEADLINE}/cities{w.first}-{w.last}.npz")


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
