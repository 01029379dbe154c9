"""The README's "Results at a glance": the paper's claims, verdict and effect, one line each."""
from uavmaneuver.core.artifacts import read_table, write_text
from uavmaneuver.core.progress import log_to
from uavmaneuver.report.glance import glance_markdown

log_to(snakemake.log[0])
i = snakemake.input
claims, censoring = (read_table(path, dtype={"claim_id": str}) for path in (i.claims, i.censoring))
write_text(snakemake.output[0], glance_markdown(claims, censoring=censoring))
