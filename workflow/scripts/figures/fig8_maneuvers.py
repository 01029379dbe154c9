"""Fig. 8 (the paper's extension): every design's throughput and regret under the paper's four
moves and under full at several altitudes, and one seed's altitude over the flight."""
import pandas as pd

from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
designs, altitude, out = read_table(snakemake.input.designs), read_table(snakemake.input.altitude), snakemake.output
write_table(pd.concat([designs.assign(panel="designs"), altitude.assign(panel="altitude")], ignore_index=True), out.csv)
fig = plotting.fig8_maneuvers(designs, altitude, horizon_slots=snakemake.params.horizon_slots)
plotting.save_figure(fig, out.pdf, out.png)
