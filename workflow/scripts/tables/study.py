"""Average throughput per (study value, policy) of a sensitivity study, with each row's paired
difference against its reference (the heuristic at the same value, or the paper's expert's cell)
and the runs that are bit-identical; a point may pool the runs of several layouts."""
from uavmaneuver import names
from uavmaneuver.analysis.aggregate import study_table
from uavmaneuver.core.artifacts import load_runs, write_table
from uavmaneuver.core.progress import log_to

log_to(snakemake.log[0])
p = snakemake.params
parts = [(value, policy, load_runs(paths)) for value, policy, paths in p.groups]
causal = [policy for _, policy, _ in p.groups if policy not in names.CLAIRVOYANT]
df = study_table(p.study, p.parameter, parts, versus_policy=p.versus_policy, versus_value=p.versus_value,
                 causal=causal)
if p.expert_cd:  # the mismatch study's points are experts: add their (C, D)
    df["C"], df["D"] = [c for c, _ in p.expert_cd], [d for _, d in p.expert_cd]
write_table(df, snakemake.output[0])
