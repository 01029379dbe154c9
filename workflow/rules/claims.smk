# The paper's claims, measured over the city ensemble (claims.*) and on the illustrative city
# (illustrative.*): results/<run>/claims/.

CLAIMS_OUTPUTS = (
    [
        results(f"claims/{table}.{ext}")
        for table in ("claims", "illustrative")
        for ext in ("csv", "md", "tex")
    ]
    + [
        results(f"claims/{table}.csv")
        for table in ("pairs", "censoring", "convergence_survival")
    ]
    + [results("claims/glance.md")]
)


rule claims:
    input:
        batches=city_batches(CITIES["headline"]),
    output:
        csv=report(
            results("claims/claims.csv"),
            caption="../report/claims.rst",
            category="Claims",
        ),
        md=results("claims/claims.md"),
        tex=results("claims/claims.tex"),
        pairs=results("claims/pairs.csv"),
        censoring=results("claims/censoring.csv"),
        survival=results("claims/convergence_survival.csv"),
    log:
        logs("claims/claims.log"),
    localrule: True
    params:
        code=code("claims.py"),
        durations=FIG["durations"],
        block_slots=CITIES["block_slots"],
        claims={**config["claims"], "moving_average_slots": FIG["moving_average_slots"]},
        root_seed=config["root_seed"],
    script:
        "../scripts/claims.py"


rule claims_illustrative:
    input:
        **main_runs(ALL_POLICIES),
        **{
            f"sweep_{s}": run_files(MAIN, names.SHOWCASE_LEARNER, s)
            for s in LEARNING_SETS
        },
    output:
        csv=results("claims/illustrative.csv"),
        md=results("claims/illustrative.md"),
        tex=results("claims/illustrative.tex"),
    log:
        logs("claims/illustrative.log"),
    localrule: True
    params:
        code=code("claims_illustrative.py"),
        policies=ALL_POLICIES,
        learning_sets=LEARNING_SETS,
        durations=FIG["durations"],
        claims={**config["claims"], "moving_average_slots": FIG["moving_average_slots"]},
        root_seed=config["root_seed"],
        n_users=conf.n_users(config),
    script:
        "../scripts/claims_illustrative.py"


rule glance:
    input:
        claims=results("claims/claims.csv"),
        censoring=results("claims/censoring.csv"),
    output:
        results("claims/glance.md"),
    log:
        logs("claims/glance.log"),
    localrule: True
    params:
        code=code("glance.py"),
    script:
        "../scripts/glance.py"


rule check_numbers:
    input:
        claims=results("claims/claims.csv"),
    output:
        results("check.txt"),
    log:
        logs("check.log"),
    localrule: True
    params:
        code=code("check.py"),
        expected=f"expected/{RUN}.csv",
        tolerance=0.5,
    script:
        "../scripts/check.py"


# The verdict on the terminal each time it is asked for, also when check.txt is up to date (a rule
# without output always runs).
rule check:
    input:
        results("check.txt"),
    log:
        logs("check_verdict.log"),
    localrule: True
    shell:
        "tee {log} < {input}"
