# The paper's claims, measured: results/claims/claims.{csv,md,tex}.

CLAIMS_OUTPUTS = [f"results/claims/claims.{ext}" for ext in ("csv", "md", "tex")]
CLAIM_POLICIES = ["rl", "enhanced_plos", "enhanced_los", "heuristic", "oracle", "static_best", "random"]


rule claims:
    input:
        runs=[f for files in main_runs(CLAIM_POLICIES).values() for f in files],
        sweep=[f for s in config["learning_sweep"] for f in run_files(MAIN, "enhanced_plos", s)],
        code=report_code("claims", "tables", "runs"),
    output:
        csv=report("results/claims/claims.csv", caption="../report/claims.rst", category="Claims"),
        md="results/claims/claims.md",
        tex="results/claims/claims.tex",
    params:
        runs=main_runs(CLAIM_POLICIES),
        sweep={s: run_files(MAIN, "enhanced_plos", s) for s in config["learning_sweep"]},
        durations=FIG["durations"],
        claims={**config["claims"], "moving_average_slots": FIG["moving_average_slots"]},
        root_seed=config["root_seed"],
        n_users=lambda w: conf.n_users(config),
    log:
        "logs/claims/claims.log",
    script:
        "../scripts/claims.py"
