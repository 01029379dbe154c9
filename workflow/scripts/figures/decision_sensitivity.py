"""The multiverse's decision sensitivity: each choice's share of the variance of each of the
paper's claims across the joint readings, the residual last, every share in its cell."""
from uavmaneuver.analysis.multiverse import PAPER_CLAIMS
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting
from uavmaneuver.report.claim_labels import claim_label

log_to(snakemake.log[0])
p, out = snakemake.params, snakemake.output
joint = p.multiverse["joint"]
table = read_table(snakemake.input.sensitivity, dtype={"claim_id": str})
drawn = table[table.claim_id.isin(PAPER_CLAIMS)]
write_table(drawn, out.csv)
labels = {c: f"claim {claim_label(c)}" for c in PAPER_CLAIMS}  # as the report's prose names them
figure = plotting.decision_sensitivity(drawn, labels, joint["samples"], joint["cities"], joint["seeds"],
                                      horizon_slots=p.horizon_slots)
plotting.save_figure(figure, out.pdf, out.png)
