"""Moving-average throughput against the slot, mean and CI over seeds, per policy (fig2)."""
from uavmaneuver.analysis.aggregate import convergence_table
from uavmaneuver.core.artifacts import load_runs, write_table
from uavmaneuver.core.progress import log_to

log_to(snakemake.log[0])
p = snakemake.params
runs = {policy: load_runs(snakemake.input[policy]) for policy in p.policies}
write_table(convergence_table(runs, p.window, p.stride), snakemake.output[0])
