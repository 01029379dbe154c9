"""Every design's fairness over the headline city ensemble: each user's average rate, the worst
user's, Jain's index, the regrets for both objectives, with nested CIs over cities and seeds."""
from uavmaneuver.analysis.fairness import fairness_table
from uavmaneuver.core.artifacts import load_npz, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches

log_to(snakemake.log[0])
p = snakemake.params
summaries = merge_batches([load_npz(path)[0] for path in snakemake.input.batches])
write_table(fairness_table(summaries, p.policies, p.resamples, stream(p.root_seed, "claims", "ensemble bootstrap")),
            snakemake.output[0])
