"""Compare this run's multiverse verdicts and counts with the committed ones
(expected/<run>-multiverse.csv, written by `python -m uavmaneuver.report.digest update`)."""
import pandas as pd

from uavmaneuver.analysis.multiverse import compare_robustness
from uavmaneuver.core.artifacts import read_table, write_text
from uavmaneuver.core.progress import log, log_to

log_to(snakemake.log[0])
expected = snakemake.input.expected
status, differences = compare_robustness(read_table(snakemake.input.robustness, dtype={"claim_id": str}),
                                         pd.read_csv(expected, dtype={"claim_id": str}))
report = "\n".join([f"{status}: this run's multiverse against {expected}", *differences]) + "\n"
log.info(report)
print(report, end="")
if status == "different":
    raise SystemExit(report)
write_text(snakemake.output[0], report)
