"""The multiverse's specification curve: per claim, the joint specifications' effects sorted with
their CIs, each coloured by the verdict of the interval it draws against the threshold drawn, the
pre-registered specification's effect marked, above an indicator panel of each specification's
readings."""
from uavmaneuver.analysis.claims import rule_of
from uavmaneuver.analysis.multiverse import Choices, curve_table
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
p, out, i = snakemake.params, snakemake.output, snakemake.input
choices, joint = Choices.parse(p.multiverse), p.multiverse["joint"]
specifications = read_table(i.specifications, dtype={"claim_id": str})
table = plotting.specification_rows(curve_table(specifications, choices), specifications,
                                    lambda claim: rule_of(claim, p.claims))
write_table(table, out.csv)
figure = plotting.specification_curve(table, choices, n_cities=joint["cities"], n_seeds=joint["seeds"],
                                      horizon_slots=p.horizon_slots)
plotting.save_figure(figure, out.pdf, out.png)
