"""Fig. 5: the showcase learner's throughput under each learning-parameter set."""
import pandas as pd

from uavmaneuver import plotting
from uavmaneuver.artifacts import write_table
from uavmaneuver.progress import log_to

log_to(snakemake.log[0])
table, out = pd.read_csv(snakemake.input.table), snakemake.output
write_table(table, out.csv)
plotting.save_figure(plotting.fig5_learning(table), out.pdf, out.png)
