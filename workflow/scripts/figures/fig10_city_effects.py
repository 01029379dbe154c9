"""Fig. 10 (ours): each claim's effect city by city over the headline cities, with each city's
interval and verdict and the claim's registered threshold or band."""
from uavmaneuver.analysis.claims import rule_of
from uavmaneuver.core.artifacts import read_table, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.report import plotting

log_to(snakemake.log[0])
p, out = snakemake.params, snakemake.output
effects = read_table(snakemake.input.table, dtype={"claim_id": str})
drawn = plotting.city_effects_drawn(effects, p.headline, lambda claim: rule_of(claim, p.claims))
write_table(drawn, out.csv)
plotting.save_figure(plotting.fig10_city_effects(drawn, horizon_slots=p.horizon_slots), out.pdf, out.png)
