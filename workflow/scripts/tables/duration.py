"""Average throughput over the first N slots, per policy and flight duration N (fig4)."""
from uavmaneuver.analysis.aggregate import duration_table
from uavmaneuver.core.artifacts import load_runs, write_table
from uavmaneuver.core.progress import log_to

log_to(snakemake.log[0])
p = snakemake.params
runs = {policy: load_runs(snakemake.input[policy]) for policy in p.policies}
write_table(duration_table(runs, p.durations), snakemake.output[0])
