"""Fly a chunk of the extension's cities under both maneuver sets (the paper's four, and full at
several altitude levels), every design of the city ensemble and the Q-networks; keep per-city summaries."""
from uavmaneuver.analysis.multiverse_jobs import pack
from uavmaneuver.core.artifacts import provenance, save_npz
from uavmaneuver.core.progress import log_to
from uavmaneuver.ensembles.ensemble import run_specs
from uavmaneuver.ensembles.maneuvers import maneuver_specs

log_to(snakemake.log[0])
p, w = snakemake.params, snakemake.wildcards
specs = maneuver_specs(p.config)
indices, seeds = list(range(int(w.first), int(w.last) + 1)), list(range(p.config["maneuvers"]["seeds"]))
out = run_specs(specs, indices, seeds)  # logs a line per city and set
save_npz(snakemake.output[0], pack(out), provenance(p.config, indices=indices, seeds=seeds))
