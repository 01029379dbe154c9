"""Measure the paper's claims (uavmaneuver.steps.claims_step)."""
from uavmaneuver.report_steps import claims_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
p = snakemake.params
claims_step(p.runs, p.sweep, p.durations, p.claims, p.root_seed, p.n_users, dict(snakemake.output.items()))
