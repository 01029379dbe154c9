"""Average throughput per (study value, policy) of a sensitivity study; a point may pool the runs
of several layouts."""
from uavmaneuver.aggregate import study_table
from uavmaneuver.artifacts import load_runs, write_table
from uavmaneuver.progress import log_to

log_to(snakemake.log[0])
p = snakemake.params
parts = [(value, policy, load_runs(paths)) for value, policy, paths in p.groups]
df = study_table(p.study, p.parameter, parts)
if p.expert_cd:  # the mismatch study's points are experts: add their (C, D)
    df["C"], df["D"] = [c for c, _ in p.expert_cd], [d for _, d in p.expert_cd]
write_table(df, snakemake.output[0])
