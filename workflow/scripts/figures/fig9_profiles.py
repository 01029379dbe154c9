"""Fig. 9 (ours): every design's performance profile against the heuristic and the oracle over the
headline cities, with pointwise 95% bands."""
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
table, out = read_table(snakemake.input.table), snakemake.output
write_table(table, out.csv)
fig = plotting.fig9_profiles(table, list(dict.fromkeys(table.design)), list(dict.fromkeys(table.reference)),
                             horizon_slots=snakemake.params.horizon_slots)
plotting.save_figure(fig, out.pdf, out.png)
