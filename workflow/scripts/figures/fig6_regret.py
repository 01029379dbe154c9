"""Regret of every policy against the oracle and the best static cell (ours)."""
import pandas as pd

from uavmaneuver import plotting
from uavmaneuver.artifacts import write_table
from uavmaneuver.progress import log_to

log_to(snakemake.log[0])
table, out = pd.read_csv(snakemake.input.table), snakemake.output
write_table(table, out.csv)
plotting.save_figure(plotting.fig6_regret(table), out.pdf, out.png)
