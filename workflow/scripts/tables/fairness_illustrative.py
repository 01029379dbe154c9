"""Every design's fairness on the illustrative city: each user's average rate, the worst user's,
Jain's index, the regrets for both objectives, with t-based CIs over seeds."""
from uavmaneuver.analysis.fairness import illustrative_table
from uavmaneuver.core.artifacts import load_runs, write_table
from uavmaneuver.core.progress import log_to

log_to(snakemake.log[0])
runs = {policy: load_runs(snakemake.input[policy]) for policy in snakemake.params.policies}
write_table(illustrative_table(runs), snakemake.output[0])
