"""Gather the multiverse's specification rows into specifications.csv and say, claim by claim, how
robust its verdict is to the readings (robustness.csv, .md, .tex: with the joint null test from the
joint specifications' city effects) and which choice moves each claim (decision_sensitivity.csv)."""
import pandas as pd

from uavmaneuver.analysis.multiverse import Choices, robustness_table
from uavmaneuver.analysis.multiverse_inference import decision_sensitivity, with_null_test
from uavmaneuver.core.artifacts import read_table, write_table, write_text
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.report.multiverse_render import robustness_latex, robustness_markdown

log_to(snakemake.log[0])
p, out = snakemake.params, snakemake.output
choices = Choices.parse(p.multiverse)
table = pd.concat([read_table(path, dtype={"claim_id": str}) for path in snakemake.input.parts], ignore_index=True)
cities = pd.concat([read_table(path, dtype={"claim_id": str}) for path in snakemake.input.cities], ignore_index=True)
robustness = with_null_test(robustness_table(table, choices), cities, p.claims, p.root_seed)
write_table(table, out.specifications)
write_table(robustness, out.csv)
write_text(out.md, robustness_markdown(robustness))
write_text(out.tex, robustness_latex(robustness))
write_table(decision_sensitivity(table, choices), out.sensitivity)
log.info("multiverse: %d specifications, %d claims", table.spec_id.nunique(), len(robustness))
