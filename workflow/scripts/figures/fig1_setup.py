"""Fig. 1: the city, the grid, the users' walks, the UAV's start and each user's LoS cells."""
from uavmaneuver import plotting
from uavmaneuver.aggregate import setup_table
from uavmaneuver.artifacts import write_table
from uavmaneuver.progress import log_to
from uavmaneuver.scenario import Scenario

log_to(snakemake.log[0])
sc, p, out = Scenario.load(snakemake.input.scenario), snakemake.params, snakemake.output
write_table(setup_table(sc, p.los_slot), out.csv)
fig = plotting.fig1_setup(sc, p.los_slot, horizon_slots=p.horizon_slots, n_seeds=p.n_seeds)
plotting.save_figure(fig, out.pdf, out.png)
