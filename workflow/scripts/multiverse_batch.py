"""Run a group of multiverse specifications on a chunk of cities, sharing each city's build (and
the runs of the headline's batch of these cities, where their inputs agree); the favourable
reading's fresh run picks its specification from the joint tables first."""
import pandas as pd

from uavmaneuver.analysis.multiverse import pack, pick_favourable
from uavmaneuver.core.artifacts import load_npz, provenance, read_table, save_npz
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.ensembles.ensemble import run_specs
from uavmaneuver.ensembles.specification import CitySpec

log_to(snakemake.log[0])
p, w = snakemake.params, snakemake.wildcards
readings = dict(p.specs)
if "joint" in snakemake.input.keys():
    favourable = pick_favourable(pd.concat([read_table(path) for path in snakemake.input.joint]))
    log.info("favourable joint specification: %s", favourable)
    readings = {favourable: readings[favourable]}
specs = {sid: CitySpec.from_config(p.config, p.family, r) for sid, r in readings.items()}
indices = list(range(int(w.first), int(w.last) + 1))
headline = snakemake.input.get("headline", [])
headline = [headline] if isinstance(headline, str) else headline
finished = [(CitySpec.from_config(p.config, p.family), load_npz(path)[0]) for path in headline]
out = run_specs(specs, indices, list(range(p.seeds)), finished=finished)  # logs a line per city and specification
save_npz(snakemake.output[0], pack(out), provenance(p.config, family=p.family, indices=indices,
                                                    seeds=list(range(p.seeds)), specifications=readings))
