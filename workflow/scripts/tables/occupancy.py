"""Share of seed-slots one learner's UAV spends over each cell after convergence (fig3)."""
from uavmaneuver.analysis.aggregate import occupancy_table
from uavmaneuver.core.artifacts import load_runs, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.physics.scenario import Scenario

log_to(snakemake.log[0])
table = occupancy_table(Scenario.load(snakemake.input.scenario), load_runs(snakemake.input.runs),
                        snakemake.params.from_slot)
write_table(table, snakemake.output[0])
