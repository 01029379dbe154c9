"""The paper's claims measured on the illustrative (hand-drawn) city alone, by the claims engine
on an ensemble of that one city: value, CI over its seeds, verdict, part by part."""
from uavmaneuver.analysis.claims import is_part
from uavmaneuver.analysis.ensemble_claims import evaluate_city_claims
from uavmaneuver.core.artifacts import load_runs, write_table, write_text
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.report.glance import tally
from uavmaneuver.report.tables import claims_to_latex, claims_to_markdown

log_to(snakemake.log[0])
i, p, out = snakemake.input, snakemake.params, snakemake.output
runs = {policy: load_runs(i[policy]) for policy in p.policies}
sweep = {name: load_runs(i[f"sweep_{name}"]) for name in p.learning_sets}
df = evaluate_city_claims(runs, sweep, p.durations, p.claims, stream(p.root_seed, "claims", "bootstrap"), p.n_users)
write_table(df, out.csv)
write_text(out.md, claims_to_markdown(df))
write_text(out.tex, claims_to_latex(df))
whole = df[~df.claim_id.map(is_part)]
log.info("claims on the illustrative city: %s", tally(whole))
