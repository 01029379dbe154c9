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
        code=code("plotting", "runs", "scenario", "configuration", "learning", "channel", "stats"),
    output:
        html="results/notebooks/{notebook}.html",
    wildcard_constraints:
        notebook="|".join(NOTEBOOKS),
    params:
        ipynb=lambda w: f"results/notebooks/{w.notebook}.ipynb",
    log:
        "logs/notebooks/{notebook}.log",
    shell:
        "(jupytext --to ipynb --output {params.ipynb} {input.notebook} && "
        "UAVMANEUVER_ROOT=$PWD jupyter nbconvert --to html --execute "
        "--ExecutePreprocessor.kernel_name=python3 --ExecutePreprocessor.timeout=600 "
        "--output-dir results/notebooks --output {wildcards.notebook}.html {params.ipynb} && "
        "rm -f {params.ipynb}) > {log} 2>&1"


rule notebooks:
    input:
        NOTEBOOK_OUTPUTS,
