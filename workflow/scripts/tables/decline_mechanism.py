"""The registered test of the late decline's explanation: each variant's decline on the test cities
(the headline's own runs, then the variants' batches) and the verdict of every prediction."""
from uavmaneuver.analysis.decline import PREREGISTERED, city_subset, mechanism_tables
from uavmaneuver.analysis.multiverse import unpack
from uavmaneuver.core.artifacts import load_npz, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches

log_to(snakemake.log[0])
p = snakemake.params
headline = merge_batches([load_npz(path)[0] for path in snakemake.input.headline])
test, selection = city_subset(headline, range(p.cities)), city_subset(headline, range(p.cities, len(headline["cities"])))
parts = [unpack(load_npz(path)[0]) for path in snakemake.input.variants]
variants = {PREREGISTERED: test, **{name: merge_batches([part[name] for part in parts]) for name in p.variants}}
mechanism, predictions = mechanism_tables(variants, selection, p.policies, p.window, p.final_window, p.block_slots,
                                          p.bound, p.resamples, stream(p.root_seed, "decline mechanism", "bootstrap"))
write_table(mechanism, snakemake.output.mechanism)
write_table(predictions, snakemake.output.predictions)
