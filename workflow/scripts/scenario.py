"""Build one scenario: city, grid, user walks and the exact LoS flags of every link."""
import time

from uavmaneuver.core.artifacts import provenance
from uavmaneuver.core.progress import Progress, log, log_to
from uavmaneuver.physics.scenario import build_scenario

log_to(snakemake.log[0])
p, name = snakemake.params, snakemake.wildcards.scenario
t0 = time.perf_counter()
sc = build_scenario(p.section, p.horizon, p.root_seed, name, progress=Progress(f"LoS flags of {name}"))
log.info("scenario %s: %d slots, %d users, %d buildings, LoS fraction %.3f (%.1f s)",
         name, sc.n_slots, sc.n_users, len(sc.buildings), sc.los_fraction(), time.perf_counter() - t0)
sc.save(snakemake.output[0], provenance({"scenario": p.section, "horizon_slots": p.horizon, "root_seed": p.root_seed},
                                         scenario=name))
