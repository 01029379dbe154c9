"""Fig. 4: average throughput against the flight duration N, with the references."""
from uavmaneuver import plotting
from uavmaneuver.artifacts import read_table, write_table
from uavmaneuver.progress import log_to

log_to(snakemake.log[0])
table, out, p = read_table(snakemake.input.table), snakemake.output, snakemake.params
write_table(table, out.csv)
plotting.save_figure(plotting.fig4_duration(table, p.policies, horizon_slots=p.horizon_slots), out.pdf, out.png)
