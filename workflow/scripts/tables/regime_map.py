"""The paper's claims at every built-up share of the regime map, and every city's own effects."""
import pandas as pd

from uavmaneuver.artifacts import load_npz, write_table
from uavmaneuver.ensemble import merge_batches
from uavmaneuver.ensemble_claims import city_effects_table, regime_map_table
from uavmaneuver.progress import log_to
from uavmaneuver.streams import stream

log_to(snakemake.log[0])
p, out = snakemake.params, snakemake.output
levels = {share: merge_batches([load_npz(path)[0] for path in snakemake.input[f"level{i}"]])
          for i, share in enumerate(p.built_share)}
args = (p.durations, p.block_slots, p.claims)
write_table(regime_map_table(levels, *args, stream(p.root_seed, "regime map", "bootstrap"), level="built_share"),
            out.map)
effects = [city_effects_table(s, *args, stream(p.root_seed, "city effects", share, "bootstrap")).assign(family=f)
           for (share, s), f in zip(levels.items(), p.families)]
write_table(pd.concat(effects, ignore_index=True), out.cities)
