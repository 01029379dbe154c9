"""The paper's claims at every built-up share of the regime map, and every city's own effects.

The headline's level pools as the claims table does (its rows are the claims table's); every
other level, of few cities, with the t interval of its city means."""
import pandas as pd

from uavmaneuver.analysis.ensemble_claims import city_effects_table, regime_map_table
from uavmaneuver.core.artifacts import load_npz, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches

log_to(snakemake.log[0])
p, out = snakemake.params, snakemake.output
levels = {share: merge_batches([load_npz(path)[0] for path in snakemake.input[f"level{i}"]])
          for i, share in enumerate(p.built_share)}
methods = {share: "nested" if family == p.headline else "t" for share, family in zip(p.built_share, p.families)}
rng = stream(p.root_seed, "claims", "ensemble bootstrap")  # the claims table's: one interval per quantity
args = (p.durations, p.block_slots, p.claims, rng)
write_table(regime_map_table(levels, *args, level="built_share", methods=methods), out.map)
effects = [city_effects_table(s, *args).assign(family=f) for s, f in zip(levels.values(), p.families)]
write_table(pd.concat(effects, ignore_index=True), out.cities)
