"""Decide claims M1-M5 of the paper's extension and tabulate every design under both maneuver
sets, from the study's batches: results/<run>/maneuvers/."""
from uavmaneuver.analysis.maneuver_claims import altitude_table, design_table, maneuver_claims_table
from uavmaneuver.analysis.multiverse_jobs import unpack
from uavmaneuver.core.artifacts import load_npz, write_table, write_text
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches
from uavmaneuver.ensembles.maneuvers import SETS
from uavmaneuver.report.glance import tally
from uavmaneuver.report.tables import claims_to_markdown

log_to(snakemake.log[0])
p, out = snakemake.params, snakemake.output
chunks = [unpack(load_npz(path)[0]) for path in snakemake.input.batches]
batches = {name: merge_batches([chunk[name] for chunk in chunks]) for name in SETS}
rng = stream(p.root_seed, "claims", "ensemble bootstrap")  # the claims table's parent: one interval per quantity
claims = maneuver_claims_table(batches["four"], batches["full"], p.durations, p.block_slots, p.claims, rng)
write_table(claims, out.claims)
write_text(out.md, claims_to_markdown(claims))
write_table(design_table(batches, rng, p.claims["bootstrap_resamples"]), out.designs)
write_table(altitude_table(batches["full"], p.block_slots), out.altitude)
log.info("claims M1-M5 over %d cities x %d seeds: %s", int(claims.n_cities.max()), int(claims.n_seeds.max()),
         tally(claims))
