"""Fig. 1: the city, the grid, the users' walks, the UAV's start and each user's LoS cells."""
from uavmaneuver.analysis.aggregate import setup_table
from uavmaneuver.core.artifacts import write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.physics.scenario import Scenario
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
sc, p, out = Scenario.load(snakemake.input.scenario).first_level(), snakemake.params, snakemake.output  # the city at H
write_table(setup_table(sc, p.los_slot), out.csv)
fig = plotting.fig1_setup(sc, p.los_slot, horizon_slots=p.horizon_slots, n_seeds=p.n_seeds)
plotting.save_figure(fig, out.pdf, out.png)
