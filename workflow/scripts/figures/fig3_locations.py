"""Fig. 3: the learners' UAV positions at chosen slots (one seed), and one learner's cell occupancy."""
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.physics.scenario import Scenario
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
i, out, p = snakemake.input, snakemake.output, snakemake.params
table, occupancy = read_table(i.table), read_table(i.occupancy)
write_table(plotting.locations_drawn(table, occupancy, p.occupancy_policy, p.representative_seed), out.csv)
fig = plotting.fig3_locations(Scenario.load(i.scenario), table, occupancy, p.occupancy_policy,
                              representative_seed=p.representative_seed, n_seeds=p.n_seeds,
                              horizon_slots=p.horizon_slots, occupancy_from_slot=p.occupancy_from_slot)
plotting.save_figure(fig, out.pdf, out.png)
