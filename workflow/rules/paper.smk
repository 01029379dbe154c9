# The reproduction report: generated LaTeX inputs, then latexmk -> results/<run>/report/report.pdf.
# Needs only the global `config`; every figure and number arrives as a tracked file.

import os

# The multiverse's section reads its tables and figure where this config has a multiverse (its
# readings are the config's own values); otherwise the section says why it is absent.
PAPER_MULTIVERSE = multiverse_unavailable() is None
PAPER_FIGURES = (
    [
        f
        for t, f in names.FIGURES.items()
        if PAPER_MULTIVERSE or t not in names.MULTIVERSE_FIGURES
    ]
    + (list(INFERENCE_FIGURES.values()) if PAPER_MULTIVERSE else [])
    + list(MANEUVER_FIGURES.values())
)
PAPER_GENERATED = [
    "params",
    "claims",
    "numbers",
    "paths",
    "robustness",
    "verdicts",
    "findings",
    "maneuvers",
]
PAPER_GENERATED_DIR = results("report/generated")


rule paper_inputs:
    input:
        claims=results("claims/claims.csv"),
        pairs=results("claims/pairs.csv"),
        censoring=results("claims/censoring.csv"),
        survival=results("claims/convergence_survival.csv"),
        figures=expand(results("figures/{name}.pdf"), name=PAPER_FIGURES),
        scenario=MAIN_SCENARIO_FILE,
        convergence=results("aggregates/convergence.csv"),
        decline=DECLINE_OUTPUTS,
        duration=results("aggregates/duration.csv"),
        regret=results("aggregates/regret.csv"),
        illustrative=results("claims/illustrative.csv"),
        regime_map=results("aggregates/regime_map.csv"),
        cities=results("aggregates/city_effects.csv"),
        locations=results("aggregates/locations.csv"),
        studies=expand(results("aggregates/study_{study}.csv"), study=names.STUDIES),
        fairness=results("aggregates/fairness.csv"),
        interquartile_mean=results("aggregates/interquartile_mean.csv"),
        improvement=results("aggregates/probability_of_improvement.csv"),
        robustness=results("multiverse/robustness.csv") if PAPER_MULTIVERSE else [],
        specifications=(
            results("multiverse/specifications.csv") if PAPER_MULTIVERSE else []
        ),
        sensitivity=(
            results("multiverse/decision_sensitivity.csv") if PAPER_MULTIVERSE else []
        ),
        maneuver_claims=results("maneuvers/claims.csv"),
        maneuver_designs=results("maneuvers/designs.csv"),
    output:
        **{name: f"{PAPER_GENERATED_DIR}/{name}.tex" for name in PAPER_GENERATED},
    log:
        logs("report/paper_inputs.log"),
    localrule: True
    params:
        code=code("paper_inputs.py"),
        # the scenario as its jobs see it: the paper's maneuvers and one level leave no keys
        config={**config, "scenario": conf.scenario_section(config, MAIN)[0]},
        durations=FIG["durations"],
        studies=list(names.STUDIES),
        plugins=list(PLUGINS),
        floor=DECLINE["variants"].get(decline.FLOOR, {}).get("learning.epsilon_min"),
        multiverse_absent=multiverse_unavailable(),
    script:
        "../scripts/paper_inputs.py"


rule paper:
    input:
        tex="paper/report.tex",
        figures=expand(results("figures/{name}.pdf"), name=PAPER_FIGURES),
        generated=expand(f"{PAPER_GENERATED_DIR}/{{name}}.tex", name=PAPER_GENERATED),
    output:
        pdf=results("report/report.pdf"),
    log:
        logs("report/latexmk.log"),
    localrule: True
    params:
        build=lambda wildcards, output: os.path.join(
            os.path.dirname(output.pdf), "build"
        ),
        # Generated inputs first, then the sources, then TeX's own tree (empty entry).
        texinputs=lambda wildcards, input: (
            f"{os.path.dirname(input.generated[0])}:{os.path.dirname(input.tex)}:"
        ),
    shell:
        "TEXINPUTS='{params.texinputs}' max_print_line=1000 "
        "latexmk -pdf -g -interaction=nonstopmode -halt-on-error -file-line-error "
        "-outdir={params.build} {input.tex} > {log} 2>&1 "
        "&& cp {params.build}/report.pdf {output.pdf}.tmp "
        "&& mv {output.pdf}.tmp {output.pdf}"
