"""Run every policy, learning set and expert on a batch of generated cities; keep per-city summaries."""
from uavmaneuver.core.artifacts import provenance, save_npz
from uavmaneuver.core.progress import log_to
from uavmaneuver.ensembles.ensemble import run_cities

log_to(snakemake.log[0])
p, w = snakemake.params, snakemake.wildcards
indices, seeds = list(range(int(w.first), int(w.last) + 1)), list(range(p.seeds))
out = run_cities(p.config, w.family, indices, seeds)  # logs a line per city
save_npz(snakemake.output[0], out, provenance(p.config, family=w.family, indices=indices, seeds=seeds))
