"""The regime map: where the paper's claims hold across built-up shares and measured city properties."""
import pandas as pd

from uavmaneuver import plotting
from uavmaneuver.artifacts import write_table
from uavmaneuver.progress import log_to

log_to(snakemake.log[0])
table, out = pd.read_csv(snakemake.input.table), snakemake.output
write_table(table, out.csv)
fig = plotting.regime_map(table, pd.read_csv(snakemake.input.cities), horizon_slots=snakemake.params.horizon_slots)
plotting.save_figure(fig, out.pdf, out.png)
