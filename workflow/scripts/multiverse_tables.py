"""Gather the multiverse's specification rows into specifications.csv and say, claim by claim, how
robust its verdict is to the readings (robustness.csv, .md, .tex)."""
import pandas as pd

from uavmaneuver.analysis.multiverse import Choices, robustness_table
from uavmaneuver.core.artifacts import read_table, write_table, write_text
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.report.multiverse_render import robustness_latex, robustness_markdown

log_to(snakemake.log[0])
choices = Choices.parse(snakemake.params.multiverse)
table = pd.concat([read_table(path, dtype={"claim_id": str}) for path in snakemake.input.parts], ignore_index=True)
robustness = robustness_table(table, choices)
out = snakemake.output
write_table(table, out.specifications)
write_table(robustness, out.csv)
write_text(out.md, robustness_markdown(robustness))
write_text(out.tex, robustness_latex(robustness))
log.info("multiverse: %d specifications, %d claims", table.spec_id.nunique(), len(robustness))
