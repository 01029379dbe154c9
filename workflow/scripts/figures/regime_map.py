"""The regime map: where the paper's claims hold, claim by claim, at each built-up share."""
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
table, out = read_table(snakemake.input.table, dtype={"claim_id": str}), snakemake.output
write_table(table, out.csv)
plotting.save_figure(plotting.regime_map(table, horizon_slots=snakemake.params.horizon_slots), out.pdf, out.png)
