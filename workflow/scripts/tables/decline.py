"""Each design's peak, final level and late decline over the headline cities, with nested CIs."""
from uavmaneuver.analysis.decline import decline_table
from uavmaneuver.core.artifacts import load_npz, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches

log_to(snakemake.log[0])
p = snakemake.params
summaries = merge_batches([load_npz(path)[0] for path in snakemake.input.batches])
table = decline_table(summaries, [str(policy) for policy in summaries["policies"]], p.window, p.final_window,
                      p.block_slots, p.resamples, stream(p.root_seed, "decline", "bootstrap"))
write_table(table, snakemake.output[0])
