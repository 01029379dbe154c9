"""The multiverse's specification curve: per claim, the joint specifications' effects sorted with
their CIs and coloured by verdict, above an indicator panel of each specification's readings."""
from uavmaneuver import plotting
from uavmaneuver.artifacts import read_table, write_table
from uavmaneuver.multiverse import Choices, curve_table
from uavmaneuver.progress import log_to

log_to(snakemake.log[0])
p, out = snakemake.params, snakemake.output
choices, joint = Choices.parse(p.multiverse), p.multiverse["joint"]
table = curve_table(read_table(snakemake.input.specifications, dtype={"claim_id": str}), choices)
write_table(table, out.csv)
figure = plotting.specification_curve(table, choices, n_cities=joint["cities"], n_seeds=joint["seeds"],
                                      horizon_slots=p.horizon_slots)
plotting.save_figure(figure, out.pdf, out.png)
