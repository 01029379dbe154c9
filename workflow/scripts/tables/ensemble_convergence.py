"""Moving-average throughput against the slot over the headline cities, mean and CI over cities
then seeds, per policy (fig2_ensemble)."""
from uavmaneuver.analysis.aggregate import ensemble_convergence_table
from uavmaneuver.core.artifacts import load_npz, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches

log_to(snakemake.log[0])
p = snakemake.params
summaries = merge_batches([load_npz(path)[0] for path in snakemake.input.batches])
table = ensemble_convergence_table(summaries, p.policies, p.window, p.stride, p.block_slots, p.resamples,
                                   stream(p.root_seed, "ensemble convergence", "bootstrap"))
write_table(table, snakemake.output[0])
