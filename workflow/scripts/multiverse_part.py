"""Decide the claims of some multiverse specifications with the one claims engine: rows of
specifications.csv and, beside them, each specification's per-city effects (the favourable
reading's fresh run is named by the joint tables)."""
import pandas as pd

from uavmaneuver.analysis.multiverse import Choices, pick_favourable, specification, unpack
from uavmaneuver.analysis.multiverse_cities import specification_tables
from uavmaneuver.core.artifacts import load_npz, read_table, write_table
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches

log_to(snakemake.log[0])
p, w = snakemake.params, snakemake.wildcards
choices = Choices.parse(p.multiverse)
specs = [specification(design, readings) for design, readings in p.specs]
if w.design == "favourable_fresh":
    favourable = pick_favourable(pd.concat([read_table(path) for path in snakemake.input.joint]))
    specs = [specification("favourable_fresh", r) for _, r in p.joint if specification("joint", r).spec_id == favourable]
loaded = [load_npz(path)[0] for path in snakemake.input.batches]
if w.group in ("headline", "analysis"):  # the headline's own batches: one specification's runs
    merged = merge_batches(loaded)
    by_spec = lambda spec: merged  # noqa: E731
else:
    parts = [unpack(batch) for batch in loaded]
    by_spec = lambda spec: merge_batches([part[spec.spec_id] for part in parts])  # noqa: E731
table, cities = specification_tables(specs, by_spec, choices, p.config,
                                     lambda: stream(p.root_seed, "claims", "ensemble bootstrap"))
write_table(table, snakemake.output.claims)
write_table(cities, snakemake.output.cities)
log.info("%s/%s: %d specifications decided", w.design, w.group, len(specs))
