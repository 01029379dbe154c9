"""Average throughput against the flight duration over the headline cities, mean and CI over
cities then seeds, per policy (fig4_ensemble)."""
from uavmaneuver.analysis.aggregate import ensemble_duration_table
from uavmaneuver.core.artifacts import load_npz, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches

log_to(snakemake.log[0])
p = snakemake.params
summaries = merge_batches([load_npz(path)[0] for path in snakemake.input.batches])
table = ensemble_duration_table(summaries, p.policies, p.resamples, stream(p.root_seed, "ensemble duration",
                                                                           "bootstrap"))
write_table(table, snakemake.output[0])
