# Figures: plots only, from the aggregate tables. Each also has a target rule (fig1 ... fig6,
# study_mismatch ... ) so it can be rebuilt alone: `snakemake -j2 fig2`.

rule figure:
    input:
        unpack(figure_inputs),
    output:
        pdf="results/figures/{fig}.pdf",
        png=report("results/figures/{fig}.png", caption="../report/figure.rst", category="Figures"),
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
