"""Fig. 4: average throughput against the flight duration N, with the references."""
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
table, out, p = read_table(snakemake.input.table), snakemake.output, snakemake.params
write_table(table, out.csv)
plotting.save_figure(plotting.fig4_duration(table, p.policies, horizon_slots=p.horizon_slots), out.pdf, out.png)
