"""Why a claim is refuted or not shown: one or two sentences per claim, generated from the tables.

Each sentence quotes the numbers a reader needs to see the mechanism (the censored convergence
slots, the pairs that refute a claim over several designs, how the cities split, the best static
cell, the experts), from the claims table, its pairs table (every pair a claim is decided on,
with its own interval), the convergence claims' censoring and, where they exist, the late
decline and the multiverse's flips. Descriptions, not claims: no sentence here carries a verdict
of its own. Plain text (the report escapes it for LaTeX); numbers in
:func:`uavmaneuver.report.formatting.format_number`'s form.
"""

import numpy as np

from ..analysis.claims import PARTS
from ..analysis.verdicts import HOLDS, REFUTED, predicate, word
from ..names import DESIGN_WORDS
from .formatting import ci_text, value_ci_text
from .formatting import format_number as num


def _ci(r):
    return value_ci_text(r.value, r.ci_low, r.ci_high)


def _name(label):
    design = str(label).split(" at N=")[0].split(" (")[0]
    return DESIGN_WORDS.get(design, design)


def _capital(text):
    return text[:1].upper() + text[1:]


def _pairs(pairs, claim_id, role=None):
    rows = pairs[pairs.claim_id.astype(str) == str(claim_id)]
    return rows if role is None else rows[rows.role == role]


def convergence(r, survival, censoring, design="rl"):
    """Claims 1-3: how many cities' slots are censored, and the Kaplan-Meier median."""
    s = survival.set_index("policy").loc[design]
    tau = int(s.censoring_slot)
    median = ("is not reached by slot " + f"{tau:,}" if not np.isfinite(s.km_median_slot)
              else f"is slot {int(s.km_median_slot):,}")
    # the claim's item states its censored share already; the design's is said where it differs
    own = getattr(r, "censored_share", None)
    text = (f"{_capital(_name(design))}'s convergence slot is censored in {num(100 * s.censored_share, 2)}% of "
            f"the cities; its Kaplan-Meier median {median}" if own is None or not np.isclose(own, s.censored_share)
            else f"{_capital(_name(design))}'s Kaplan-Meier median {median}")
    reading = [] if censoring is None else censoring[censoring.claim_id.astype(str) == str(r.claim_id)]
    if len(reading):
        text += f", and the censoring-aware reading of this claim is {word(reading.verdict.iloc[0])}"
    return text + "."


def one_quantity(r):
    """A claim of one quantity not shown: why its pooled interval straddles the threshold, from the
    cities (None for one refuted: its interval says it all)."""
    if word(r.verdict) == REFUTED:
        return None
    n = int(r.n_cities)
    held, refuted = (int(round(float(x) * n)) for x in (r.share_of_cities_holding, r.share_of_cities_refuted))
    # the verdict's item gives the cities' counts just before this sentence
    if held and refuted:
        return "The cities disagree: it holds by itself in some and is refuted in others."
    return (f"The cities do not decide it either way: it holds by itself in {held} of the {n} cities and is refuted "
            f"in {refuted}, and its pooled interval, {_ci(r)}, straddles the threshold.")


def parent_of_parts(r, claims):
    """A conjunctive claim: which of its parts decide it."""
    parts = claims[claims.claim_id.astype(str).isin(PARTS[str(r.claim_id)])]
    said = [f"part {p.claim_id} {predicate(p.verdict)}" for p in parts.itertuples(index=False)]
    return f"Its verdict is its parts': {', '.join(said)}."


#: How many refuting pairs a why sentence lists (the worst is the verdict's own; the rest are in
#: the pairs table).
LISTED = 2


def refuting_pairs(r, pairs):
    """A claim over several pairs refuted: which pairs refute it, each with its interval."""
    refuting = _pairs(pairs, r.claim_id)
    refuting = refuting[refuting.role != "context"]
    bad = refuting[refuting.verdict == REFUTED]
    listed = "; ".join(f"{row.pair}: {_ci(row)}" for row in bad.head(LISTED).itertuples())
    more = f"; and {len(bad) - LISTED} more" if len(bad) > LISTED else ""
    return f"{len(bad)} of its {len(refuting)} pairs lie wholly on the wrong side ({listed}{more})."


def claim_4(r, pairs):
    """After convergence the learners rarely keep a majority of users in LoS; whether any flight
    can, the references' shares say (the oracle's above 1/2 says that such flights exist)."""
    learners = _pairs(pairs, "4")
    learners = learners[learners.role != "context"]
    text = ("Over their post-convergence slots the learners keep a majority of users in LoS in a share of "
            + ", ".join(f"{_name(x.pair)} {_ci(x)}" for x in learners.itertuples()))
    context = _pairs(pairs, "4", "context")
    if len(context):
        refs = ", ".join(f"{_name(x.pair)} {_ci(x)}" for x in context.itertuples())
        oracle = context[context.pair.str.startswith("oracle")]
        possible = len(oracle) and word(oracle.verdict.iloc[0]) == HOLDS
        text += (f"; over all their slots the references reach {refs}"
                 + (": flights that keep most users in LoS exist in these cities, and the learners do not find "
                    "them" if possible else ": in these cities even the clairvoyant flight does not keep most "
                    "users in LoS"))
    return text + "."


def claim_5(r, pairs, durations):
    """A part of claim 5 refuted: at which durations each design loses to the heuristic."""
    rows = _pairs(pairs, r.claim_id)
    by_where = {}  # designs below the heuristic at the same durations share one clause
    for design, group in rows.groupby(rows.pair.str.split(" at ").str[0], sort=False):
        bad = [p.split("N=")[1] for p in group[group.verdict == REFUTED].pair]
        horizon = group[group.pair.str.endswith(f"N={max(durations)}")].iloc[0]
        where = ("at every duration" if len(bad) == len(group) else
                 f"over the first {', '.join(f'{int(n):,}' for n in bad)} slots" if bad else "at no duration")
        by_where.setdefault(where, []).append((_name(design), _ci(horizon)))
    out = []
    for where, said in by_where.items():
        one = len(said) == 1
        out.append(f"{' and '.join(d for d, _ in said)} {'is' if one else 'are'} below the heuristic beyond "
                   f"{'its interval' if one else 'their intervals'} {where} (over the horizon: "
                   f"{' and '.join(c for _, c in said)})")
    return _capital("; ".join(out)) + "."


def claim_6(r, pairs, durations, exploration=None):
    """Claim 6's part b: the enhanced designs' lead over rl grows with the flight, not shrinks;
    `exploration` (the exploration probability at the shortest duration's last slot) says how
    much every learner still explores there."""
    rows = _pairs(pairs, "6")
    short, long_ = min(durations), max(durations)
    lead = {n: rows[rows.pair.str.endswith(f"at N={n}")] for n in (short, long_)}
    words = [f"{_name(row.pair)} leads by {_ci(row)} over the first {short:,} slots and by "
             f"{_ci(lead[long_][lead[long_].pair.str.startswith(row.pair.split(' at ')[0])].iloc[0])} over "
             f"the horizon" for row in lead[short].itertuples()]
    text = ("The lead of the enhanced designs over zero-initialised Q-learning grows with the flight rather "
            "than shrinking: " + "; ".join(words) + ".")
    if exploration is not None:
        text += (f" Over the first {short:,} slots every learner still explores with probability at least "
                 f"{num(exploration, 2)}, so a pre-trained table can change little there.")
    return text


def claim_10(r, pairs):
    """Moving does not pay: the best static cell in hindsight beats every learner."""
    rows = _pairs(pairs, "10").sort_values("value")
    best = rows.iloc[-1]
    return (f"The best static cell in hindsight beats every learner: the worst, {_name(rows.iloc[0].pair)}, "
            f"by {num(-rows.iloc[0].value)}, and even the best, {_name(best.pair)}, by {num(-best.value)} "
            f"{ci_text(-best.ci_high, -best.ci_low)} bps/Hz.")


def fairness_f1(r, pairs):
    """F1 fails on one design: which sum-rate designs leave their worst user below the threshold."""
    rows = _pairs(pairs, "F1")
    bad = rows[rows.verdict != HOLDS]
    good = rows[rows.verdict == HOLDS]
    text = ("It fails on " + ", ".join(f"{_name(x.pair)} ({_ci(x)})" for x in bad.itertuples()))
    if len(good):
        text += (f"; every other sum-rate design's worst user is below the threshold, the highest upper bound "
                 f"among them {num(good.ci_high.max())}")
    return text + "."


def decline_clause(decline, design):
    """ "after its peak at slot 3,179 its throughput falls by 1.05 [0.41, 1.68] bps/Hz beyond the
    oracle's", where the decline table's interval of `design` lies above 0 (else "")."""
    rows = decline.set_index("policy")
    if design not in rows.index or not rows.loc[design, "beyond_ci_low"] > 0:
        return ""
    r = rows.loc[design]
    return (f"after its peak at slot {int(r.peak_slot):,} its throughput falls by {num(r.beyond_oracle_bps_hz)} "
            f"{ci_text(r.beyond_ci_low, r.beyond_ci_high)} bps/Hz beyond the oracle's by the end of the flight")


def mechanisms(claims, pairs, survival=None, censoring=None, durations=(), exploration=None, decline=None):
    """{claim id: sentence} for every whole claim (and part) that is refuted or not shown, from the
    claims table, its pairs table and the convergence claims' censoring tables; `exploration` is
    the learners' exploration probability at the end of the shortest duration (claim 6b);
    `decline` (the late decline's table) adds zero-initialised learning's decline to claims 1 and 5a."""
    claims = claims.assign(claim_id=claims.claim_id.astype(str))
    out = {}
    for r in claims.itertuples(index=False):
        verdict, cid = word(r.verdict), r.claim_id
        if verdict == HOLDS:
            continue
        if cid in PARTS:
            out[cid] = parent_of_parts(r, claims)
        elif cid in ("1", "2", "3") and survival is not None:
            out[cid] = convergence(r, survival, censoring, {"1": "rl", "2": "rl", "3": "enhanced_los"}[cid])
            out[cid] += "" if cid == "1" or one_quantity(r) is None else " " + one_quantity(r)
        elif cid == "4":
            out[cid] = claim_4(r, pairs)
        elif cid in ("5a", "5b") and durations:
            out[cid] = claim_5(r, pairs, durations)
        elif cid == "6b" and durations:
            out[cid] = claim_6(r, pairs, durations, exploration)
        elif cid == "10":
            out[cid] = claim_10(r, pairs)
        elif cid == "F1":
            out[cid] = fairness_f1(r, pairs)
        elif verdict == REFUTED and len(_pairs(pairs, cid)) > 1:
            out[cid] = refuting_pairs(r, pairs)
        elif one_quantity(r) is not None:
            out[cid] = one_quantity(r)
        if cid in ("1", "5a") and cid in out and decline is not None and decline_clause(decline, "rl"):
            out[cid] += (f" Its curve does not settle: {decline_clause(decline, 'rl')}." if cid == "1"
                         else " Its curve does not settle after its early peak (claim I).")
    return out


def collapse(convergence_table, policy="heuristic", below=0.5):
    """Where a design's smoothed curve (the convergence table of one city: ``policy``, ``slot``,
    ``throughput_bps_hz_mean``) falls below `below` times its median: (first slot, last slot,
    lowest value, median) of its longest such run, or None where it never does."""
    rows = convergence_table[convergence_table.policy == policy].sort_values("slot")
    values, slots = rows.throughput_bps_hz_mean.to_numpy(float), rows.slot.to_numpy()
    if not len(values):
        return None
    median = float(np.median(values))
    low = values < below * median
    best, start = None, None
    for i, flag in enumerate(np.append(low, False)):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            if best is None or i - start > best[1] - best[0]:
                best = (start, i)
            start = None
    if best is None:
        return None
    a, b = best
    return int(slots[a]), int(slots[b - 1]), float(values[a:b].min()), median


def collapse_sentence(convergence_table, policy="heuristic"):
    """ "The heuristic's smoothed throughput falls to 0.05 bps/Hz between slots 8,510 and 9,990 (its
    median is 10.6)", or "" where it never falls below half its median."""
    found = collapse(convergence_table, policy)
    if found is None:
        return ""
    first, last, lowest, median = found
    return (f"{_capital(_name(policy))}'s smoothed throughput falls to {num(lowest)} bps/Hz between slots "
            f"{first:,} and {last:,} (its median over the flight is {num(median)} bps/Hz).")


def limits(robustness, claim_ids=None):
    """{choice key path: [claim ids]}: every choice whose single change (one at a time) flips a
    claim's pre-registered verdict, from the multiverse's robustness table."""
    rows = robustness.assign(claim_id=robustness.claim_id.astype(str))
    if claim_ids is not None:
        rows = rows[rows.claim_id.isin([str(c) for c in claim_ids])]
    flips = {}
    for r in rows.itertuples(index=False):
        for key in (k for k in str(r.flipped_by).split(";") if k and k != "nan"):
            flips.setdefault(key, []).append(r.claim_id)
    return flips
