# The reproduction report: generated LaTeX inputs, then latexmk -> results/paper/report.pdf.
# Needs only the global `config`; every figure and number arrives as a tracked file.

import os

PAPER_FIGURES = [
    "fig1_setup",
    "fig2_convergence",
    "fig3_locations",
    "fig4_duration",
    "fig5_learning",
    "fig6_regret",
    "study_mismatch",
    "study_speed",
    "study_users",
    "study_density",
]
PAPER_GENERATED = ["params", "claims", "numbers", "paths"]
PAPER_GENERATED_DIR = "results/paper/generated"


rule paper_inputs:
    input:
        claims="results/claims/claims.csv",
        figures=expand("results/figures/{name}.pdf", name=PAPER_FIGURES),
        scenario=f"results/scenarios/{MAIN}.npz",
        duration="results/aggregates/duration.csv",
        regret="results/aggregates/regret.csv",
        code=report_code("tables", "scenario", "configuration"),
    output:
        **{name: f"{PAPER_GENERATED_DIR}/{name}.tex" for name in PAPER_GENERATED},
    params:
        config=config,
        figures_dir=lambda wildcards, input: os.path.dirname(input.figures[0]),
    log:
        "logs/paper/paper_inputs.log",
    script:
        "../scripts/paper_inputs.py"


rule paper:
    input:
        tex="paper/report.tex",
        figures=expand("results/figures/{name}.pdf", name=PAPER_FIGURES),
        generated=expand(f"{PAPER_GENERATED_DIR}/{{name}}.tex", name=PAPER_GENERATED),
    output:
        pdf="results/paper/report.pdf",
    params:
        build=lambda wildcards, output: os.path.join(os.path.dirname(output.pdf), "build"),
        # Generated inputs first, then the sources, then TeX's own tree (empty entry).
        texinputs=lambda wildcards, input: (
            f"{os.path.dirname(input.generated[0])}:{os.path.dirname(input.tex)}:"
        ),
    log:
        "logs/paper/latexmk.log",
    shell:
        "TEXINPUTS='{params.texinputs}' max_print_line=1000 "
        "latexmk -pdf -g -interaction=nonstopmode -halt-on-error -file-line-error "
        "-outdir={params.build} {input.tex} > {log} 2>&1 "
        "&& cp {params.build}/report.pdf {output.pdf}.tmp "
        "&& mv {output.pdf}.tmp {output.pdf}"
