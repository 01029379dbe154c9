# Figures: plots only, from the aggregate tables. Each also has a target rule (fig1 ... fig6,
# study_mismatch ... ) so it can be rebuilt alone: `snakemake -j2 fig2`.

FIGURES = {
    "fig1_setup": {"kind": "setup", "tables": {}, "params": {"los_slot": FIG["los_region_slot"]}, "scenario": True},
    "fig2_convergence": {"kind": "convergence", "tables": {"table": "convergence"},
                         "params": {"policies": CONVERGENCE_POLICIES}},
    "fig3_locations": {"kind": "locations", "tables": {"table": "locations", "occupancy": "occupancy"},
                       "params": {"occupancy_policy": "enhanced_plos"}, "scenario": True},
    "fig4_duration": {"kind": "duration", "tables": {"table": "duration"}, "params": {"policies": DURATION_POLICIES}},
    "fig5_learning": {"kind": "learning", "tables": {"table": "learning"}, "params": {}},
    "fig6_regret": {"kind": "regret", "tables": {"table": "regret"}, "params": {}},
    "study_mismatch": {"kind": "mismatch", "tables": {"table": "study_mismatch"}, "params": {}},
    "study_speed": {"kind": "study", "tables": {"table": "study_speed"}, "params": {"xlabel": STUDY_PARAMETERS["speed"]}},
    "study_users": {"kind": "study", "tables": {"table": "study_users"}, "params": {"xlabel": STUDY_PARAMETERS["users"]}},
    "study_density": {"kind": "study", "tables": {"table": "study_density"},
                      "params": {"xlabel": STUDY_PARAMETERS["density"]}},
}
CAPTIONS = "workflow/report/{fig}.rst"
MAIN_FIGURES = [f for f in FIGURES if f.startswith("fig")]
STUDY_FIGURES = [f for f in FIGURES if f.startswith("study")]


def figure_files(fig):
    return [f"results/figures/{fig}.{ext}" for ext in ("pdf", "png", "csv")]


ALL_FIGURES = [f for fig in MAIN_FIGURES + (STUDY_FIGURES if STUDIES["in_all"] else []) for f in figure_files(fig)]


def figure_inputs(w):
    spec = FIGURES[w.fig]
    inputs = {name: f"results/aggregates/{table}.csv" for name, table in spec["tables"].items()}
    if spec.get("scenario"):
        inputs["scenario"] = f"results/scenarios/{MAIN}.npz"
    return {**inputs, "code": code("plotting", "scenario")}


rule figure:
    input:
        unpack(figure_inputs),
    output:
        pdf="results/figures/{fig}.pdf",
        png=report("results/figures/{fig}.png", caption="../report/{fig}.rst", category="Figures"),
        csv="results/figures/{fig}.csv",
    wildcard_constraints:
        fig="|".join(FIGURES),
    params:
        kind=lambda w: FIGURES[w.fig]["kind"],
        tables=lambda w: {name: f"results/aggregates/{t}.csv" for name, t in FIGURES[w.fig]["tables"].items()},
        options=lambda w: {**FIGURES[w.fig]["params"],
                           **({"scenario_path": f"results/scenarios/{MAIN}.npz"} if FIGURES[w.fig].get("scenario") else {})},
    log:
        "logs/figure/{fig}.log",
    script:
        "../scripts/figure.py"


rule fig1:
    input:
        figure_files("fig1_setup"),


rule fig2:
    input:
        figure_files("fig2_convergence"),


rule fig3:
    input:
        figure_files("fig3_locations"),


rule fig4:
    input:
        figure_files("fig4_duration"),


rule fig5:
    input:
        figure_files("fig5_learning"),


rule fig6:
    input:
        figure_files("fig6_regret"),


rule study_mismatch:
    input:
        figure_files("study_mismatch"),


rule study_speed:
    input:
        figure_files("study_speed"),


rule study_users:
    input:
        figure_files("study_users"),


rule study_density:
    input:
        figure_files("study_density"),


rule studies:
    input:
        [f for fig in STUDY_FIGURES for f in figure_files(fig)],
