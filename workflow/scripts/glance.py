"""The README's "Results at a glance": the paper's claims, verdict and effect, one line each."""
from uavmaneuver.artifacts import read_table, write_text
from uavmaneuver.digest import glance_markdown
from uavmaneuver.progress import log_to

log_to(snakemake.log[0])
write_text(snakemake.output[0], glance_markdown(read_table(snakemake.input.claims)))
