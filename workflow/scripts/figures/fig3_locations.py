"""Fig. 3: the learners' UAV positions at chosen slots, and one learner's cell occupancy."""
import pandas as pd

from uavmaneuver import plotting
from uavmaneuver.artifacts import write_table
from uavmaneuver.progress import log_to
from uavmaneuver.scenario import Scenario

log_to(snakemake.log[0])
i, out = snakemake.input, snakemake.output
table = pd.read_csv(i.table)
write_table(table, out.csv)
fig = plotting.fig3_locations(Scenario.load(i.scenario), table, pd.read_csv(i.occupancy), snakemake.params.occupancy_policy)
plotting.save_figure(fig, out.pdf, out.png)
