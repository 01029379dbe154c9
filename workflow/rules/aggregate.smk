# Tidy tables from the runs: one rule for the main-scenario tables, one for the studies.


rule aggregate:
    input:
        unpack(aggregate_inputs),
    output:
        "results/aggregates/{table}.csv",
    wildcard_constraints:
        table="|".join(TABLES),
    params:
        runs=lambda w: TABLES[w.table]["runs"](),
        options=lambda w: TABLES[w.table]["params"],
    log:
        "logs/aggregate/{table}.log",
    script:
        "../scripts/aggregate.py"


rule aggregate_study:
    input:
        runs=lambda w: [f for _, _, files in study_groups(w.study) for f in files],
        code=report_code("aggregate", "runs"),
    output:
        "results/aggregates/study_{study}.csv",
    wildcard_constraints:
        study="|".join(STUDY_PARAMETERS),
    params:
        groups=lambda w: study_groups(w.study),
        parameter=lambda w: STUDY_PARAMETERS[w.study],
        values_cd=lambda w: [(C, D) for C in STUDIES["mismatch"]["C"] for D in STUDIES["mismatch"]["D"]],
    log:
        "logs/aggregate/study_{study}.log",
    script:
        "../scripts/aggregate_study.py"
