# Jupytext notebooks executed against the pipeline's outputs and rendered to HTML.

NOTEBOOKS = {
    "explore_scenario": [f"results/scenarios/{MAIN}.npz"]
    + run_files(MAIN, "enhanced_plos")
    + run_files(MAIN, "enhanced_los"),
    "read_results": [f"results/scenarios/{MAIN}.npz", "results/aggregates/convergence.csv",
                     "results/aggregates/duration.csv"] + run_files(MAIN, "enhanced_plos"),
}
NOTEBOOK_OUTPUTS = [f"results/notebooks/{name}.html" for name in NOTEBOOKS]


rule notebook:
    input:
        notebook="notebooks/{notebook}.py",
        data=lambda w: NOTEBOOKS[w.notebook],
        code=report_code("plotting", "runs", "scenario", "configuration", "learning", "channel", "stats"),
    output:
        html="results/notebooks/{notebook}.html",
    wildcard_constraints:
        notebook="|".join(NOTEBOOKS),
    params:
        timeout_s=600,
    log:
        "logs/notebooks/{notebook}.log",
    script:
        "../scripts/render_notebook.py"


rule notebooks:
    input:
        NOTEBOOK_OUTPUTS,
