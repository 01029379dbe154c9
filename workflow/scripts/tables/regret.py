"""Per-seed regret of every policy against the oracle and the best static cell (fig6)."""
from uavmaneuver.analysis.aggregate import regret_table
from uavmaneuver.core.artifacts import load_runs, write_table
from uavmaneuver.core.progress import log_to

log_to(snakemake.log[0])
runs = {policy: load_runs(snakemake.input[policy]) for policy in snakemake.params.policies}
write_table(regret_table(runs), snakemake.output[0])
