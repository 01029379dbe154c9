"""Run every policy, learning set and expert on a batch of generated cities; keep per-city summaries."""
from uavmaneuver.artifacts import provenance, save_npz
from uavmaneuver.ensemble import run_cities
from uavmaneuver.progress import log_to

log_to(snakemake.log[0])
p, w = snakemake.params, snakemake.wildcards
indices = list(range(int(w.first), int(w.last) + 1))
out = run_cities(p.config, w.family, indices, list(range(p.seeds)))  # logs a line per city
save_npz(snakemake.output[0], out, provenance({**p.config, "family": w.family, "cities": indices,
                                               "seeds": p.seeds}))
