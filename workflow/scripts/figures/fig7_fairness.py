"""Fig. 7 (ours): the worst user's average rate against the sum rate, and Jain's index, per design."""
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
table, out, p = read_table(snakemake.input.table), snakemake.output, snakemake.params
drawn = table[table.metric.isin(["sum_rate", "worst_user_rate", "jain_index"]) & table.policy.isin(p.policies)]
write_table(drawn, out.csv)
plotting.save_figure(plotting.fig7_fairness(drawn, list(p.policies), horizon_slots=p.horizon_slots), out.pdf, out.png)
