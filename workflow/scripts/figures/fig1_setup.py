"""Fig. 1: the city, the grid, the users' walks, the UAV's start and each user's LoS cells."""
from uavmaneuver import plotting
from uavmaneuver.aggregate import setup_table
from uavmaneuver.artifacts import write_table
from uavmaneuver.progress import log_to
from uavmaneuver.scenario import Scenario

log_to(snakemake.log[0])
sc, slot, out = Scenario.load(snakemake.input.scenario), snakemake.params.los_slot, snakemake.output
write_table(setup_table(sc, slot), out.csv)
plotting.save_figure(plotting.fig1_setup(sc, slot), out.pdf, out.png)
