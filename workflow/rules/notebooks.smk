# Jupytext notebooks executed against the pipeline's outputs and rendered to HTML.

NOTEBOOK_DATA = {
    "explore_scenario": [MAIN_SCENARIO_FILE]
    + run_files(MAIN, "enhanced_plos")
    + run_files(MAIN, "enhanced_los"),
    "read_results": [
        MAIN_SCENARIO_FILE,
        results("aggregates/convergence.csv"),
        results("aggregates/duration.csv"),
    ]
    + run_files(MAIN, "enhanced_plos"),
}
NOTEBOOK_OUTPUTS = [results(f"notebooks/{name}.html") for name in names.NOTEBOOKS]


rule notebook:
    input:
        notebook="notebooks/{notebook}.py",
        data=lambda w: NOTEBOOK_DATA[w.notebook],
    output:
        html=results("notebooks/{notebook}.html"),
    log:
        logs("notebooks/{notebook}.log"),
    wildcard_constraints:
        notebook="|".join(names.NOTEBOOKS),
    localrule: True
    params:
        code=notebook_code,
        timeout_s=600,
    script:
        "../scripts/render_notebook.py"


rule notebooks:
    input:
        NOTEBOOK_OUTPUTS,
