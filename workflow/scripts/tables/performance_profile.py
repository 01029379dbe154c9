"""Every design's performance profile against the heuristic and the oracle over the headline
cities, with pointwise stratified bootstrap bands (fig9_profiles)."""
from uavmaneuver.analysis.design_comparison import performance_profile_table
from uavmaneuver.core.artifacts import load_npz, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches

log_to(snakemake.log[0])
p = snakemake.params
summaries = merge_batches([load_npz(path)[0] for path in snakemake.input.batches])
write_table(performance_profile_table(summaries, p.resamples, stream(p.root_seed, "claims", "ensemble bootstrap"),
                                      p.points), snakemake.output[0])
