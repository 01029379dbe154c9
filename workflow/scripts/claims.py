"""Decide the paper's claims on the headline family of cities: pooled effect with a CI over
cities and seeds, the shares of cities, where in flight duration a claim holds, and the
convergence claims' censoring."""
from uavmaneuver.analysis.claims import is_part
from uavmaneuver.analysis.ensemble_claims import claims_and_pairs, convergence_tables
from uavmaneuver.analysis.fairness_claims import append_fairness_claims
from uavmaneuver.core.artifacts import load_npz, write_table, write_text
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import merge_batches
from uavmaneuver.report.glance import tally
from uavmaneuver.report.tables import claims_to_latex, claims_to_markdown

log_to(snakemake.log[0])
p, out = snakemake.params, snakemake.output
summaries = merge_batches([load_npz(path)[0] for path in snakemake.input.batches])
rng = stream(p.root_seed, "claims", "ensemble bootstrap")  # the parent of every quantity's stream
df, pairs = claims_and_pairs(summaries, p.durations, p.block_slots, p.claims, rng)
df, pairs = append_fairness_claims(df, pairs, summaries, p.claims, rng)
survival, censoring = convergence_tables(summaries, p.durations, p.block_slots, p.claims, rng)
write_table(df, out.csv)
write_text(out.md, claims_to_markdown(df))
write_text(out.tex, claims_to_latex(df))
write_table(pairs, out.pairs)
write_table(censoring, out.censoring)
write_table(survival, out.survival)
whole = df[~df.claim_id.map(is_part)]  # the parts of a conjunctive claim are not claims of their own
log.info("claims over %d cities: the paper's: %s; ours: %s", int(df.n_cities.max()),
         tally(whole[whole.source == "paper"]), tally(whole[whole.source != "paper"]))
