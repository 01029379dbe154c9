"""Study: throughput per policy against the number of users K, over each learner's paired gain on the
heuristic; the horizon and seeds from the table, what else the study changes from the config."""
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
table, out, p = read_table(snakemake.input.table), snakemake.output, snakemake.params
write_table(table, out.csv)
plotting.save_figure(plotting.study_users(table, changes=p.changes), out.pdf, out.png)
