"""Every design's interquartile mean score against the heuristic and the oracle over the headline
cities, with stratified bootstrap intervals (cities, then seeds)."""
from uavmaneuver.analysis.design_comparison import interquartile_mean_table
from uavmaneuver.core.artifacts import load_npz, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches

log_to(snakemake.log[0])
p = snakemake.params
summaries = merge_batches([load_npz(path)[0] for path in snakemake.input.batches])
write_table(interquartile_mean_table(summaries, p.resamples, stream(p.root_seed, "claims", "ensemble bootstrap")),
            snakemake.output[0])
