"""Compare this run's headline numbers with the committed ones (expected/<run>.csv)."""
from pathlib import Path

import pandas as pd

from uavmaneuver.core.artifacts import read_table, write_text
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.report.digest import compare

log_to(snakemake.log[0])
p = snakemake.params
if not Path(p.expected).is_file():
    raise SystemExit(f"{p.expected} does not exist: only runs whose numbers are committed can be checked")
status, differences = compare(read_table(snakemake.input.claims), pd.read_csv(p.expected), p.tolerance)
report = "\n".join([f"{status}: this run against {p.expected} (tolerance {p.tolerance} CI half-widths)",
                    *differences]) + "\n"
log.info(report)
if status == "different":  # the failure shows the report; otherwise the `check` rule prints the file
    raise SystemExit(report)
write_text(snakemake.output[0], report)
