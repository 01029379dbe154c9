"""Study: the enhanced learner's throughput over a grid of expert parameters (C, D), each cell paired
with the paper's expert's and the cells of bit-identical runs marked; the horizon and seeds from the
table."""
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
table, out, p = read_table(snakemake.input.table), snakemake.output, snakemake.params
write_table(plotting.mismatch_cells(table, p.paper_C, p.paper_D), out.csv)
fig = plotting.study_mismatch(table, paper_C=p.paper_C, paper_D=p.paper_D, changes=p.changes)
plotting.save_figure(fig, out.pdf, out.png)
