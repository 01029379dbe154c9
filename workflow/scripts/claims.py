"""Decide the paper's claims on the headline family of cities: pooled effect with a CI over
cities and seeds, the share of cities holding, and where in flight duration a claim holds."""
from uavmaneuver.artifacts import load_npz, write_table, write_text
from uavmaneuver.claims import is_part
from uavmaneuver.ensemble import merge_batches
from uavmaneuver.ensemble_claims import evaluate_ensemble_claims
from uavmaneuver.fairness import append_fairness_claims
from uavmaneuver.progress import log, log_to
from uavmaneuver.streams import stream
from uavmaneuver.tables import claims_to_latex, claims_to_markdown

log_to(snakemake.log[0])
p, out = snakemake.params, snakemake.output
summaries = merge_batches([load_npz(path)[0] for path in snakemake.input.batches])
df = evaluate_ensemble_claims(summaries, p.durations, p.block_slots, p.claims,
                              stream(p.root_seed, "claims", "ensemble bootstrap"))
df = append_fairness_claims(df, summaries, p.claims, stream(p.root_seed, "claims", "fairness bootstrap"))
write_table(df, out.csv)
write_text(out.md, claims_to_markdown(df))
write_text(out.tex, claims_to_latex(df))
whole = df[~df.claim_id.map(is_part)]  # the parts of a conjunctive claim are not claims of their own
log.info("claims over %d cities: %d of %d hold (paper's: %d of %d)", int(df.n_cities.max()), int(whole.holds.sum()),
         len(whole), int(whole[whole.source == "paper"].holds.sum()), int((whole.source == "paper").sum()))
