"""The README's "Results at a glance", from a run's claims table (and, when they exist, its
regime map, censoring-aware readings and the multiverse's robustness digest).

Every word of it comes from those tables: a verdict is one of the three words of
:mod:`uavmaneuver.analysis.verdicts`, a count says what it counts, and a share of cities names its cities.
"""

import numpy as np

from ..analysis.claims import is_part, parent, series
from ..analysis.verdicts import HOLDS, NOT_SHOWN, REFUTED, predicate, word
from .phrases import lower_first
from .render import markdown_table

#: The columns of the paper's claims' table.
HEADER = ("#", "the paper's claim", "verdict", "effect [95% CI]", "cities (95% CI): in its direction; holds; refuted",
          "regime map, by built-up share (cities per level)", "multiverse: k of M joint readings")
#: The columns of our fairness claims' table.
FAIR_HEADER = ("#", "our claim", "verdict", "effect [95% CI]", "cities (95% CI): in its direction; holds; refuted")


def tally(rows):
    """"1 holds (2), 5 are refuted (1, 4, 5, 6, 8) and 2 are not shown (3, 7)": claims by verdict."""
    parts = []
    for w in (HOLDS, REFUTED, NOT_SHOWN):
        ids = [str(c) for c, v in zip(rows.claim_id, rows.verdict) if word(v) == w]
        if ids:
            parts.append(f"{len(ids)} {predicate(w, len(ids))} ({', '.join(ids)})")
    if not parts:
        return "none"
    return ", ".join(parts[:-1]) + (" and " if len(parts) > 1 else "") + parts[-1]


def part_words(part):
    """One part of a conjunctive claim, e.g. "zero-initialised Q-learning beats ... (5a): refuted; its
    comparison holds at no duration"."""
    text = lower_first(str(part.claim).rstrip(".").removesuffix(" at every duration"))
    at = part.holds_at if isinstance(part.holds_at, str) else ""
    out = f"{text} ({part.claim_id}): {word(part.verdict)}"
    if at and word(part.verdict) != HOLDS:
        where = ("no duration" if at == "none" else "N >= " + at[5:] if at.startswith("N >= ")
                 else "N = " + at)
        out += f"; one duration at a time it holds at {where}"
    return out


def verdict_cell(row, parts=(), censoring=None):
    """A claim's verdict for a reader: its word, then each part's for a conjunction, and for a
    convergence claim the share of cities censored and the censoring-aware reading's verdict."""
    text = word(row.verdict)
    if len(parts):
        text += ": " + "; ".join(part_words(p) for p in parts)
    share = getattr(row, "censored_share", np.nan)
    if share == share and share is not None:  # a convergence claim
        text += f" ({share:.0%} of cities censored"
        if censoring is not None and str(row.claim_id) in set(censoring.claim_id.astype(str)):
            reading = censoring[censoring.claim_id.astype(str) == str(row.claim_id)].iloc[0]
            text += f"; censoring-aware reading: {word(reading.verdict)}"
        text += ")"
    return text


def _effect(r):
    """ "0.123 [0.1, 0.15]": a claim's effect and its CI, to three significant figures."""
    return f"{r.value:.3g} [{r.ci_low:.3g}, {r.ci_high:.3g}]"


def cities_cell(r):
    """ "69% [51%, 82%]; 34% [20%, 52%]; 9% [3%, 24%] of 32" (in its direction; holds; refuted)."""
    def share(v, lo, hi):
        return f"{v:.0%} [{lo:.0%}, {hi:.0%}]"
    return (f"{share(r.share_of_cities_in_direction, r.direction_ci_low, r.direction_ci_high)}; "
            f"{share(r.share_of_cities_holding, r.share_ci_low, r.share_ci_high)}; "
            f"{share(r.share_of_cities_refuted, r.refuted_ci_low, r.refuted_ci_high)} of {int(r.n_cities)}")


def map_cell(regime, claim_id):
    """Where on the regime map a claim holds and where it is refuted, each level with its cities:
    "holds at 0.2 (6); refuted at 0.1, 0.3, 0.4, 0.6 (6 each), 0.5 (32)"."""
    rows = regime[regime.claim_id.astype(str) == str(claim_id)]
    parts = []
    for w in (HOLDS, REFUTED):
        at = rows[rows.verdict.map(word) == w].sort_values("built_share")
        if len(at):
            groups = [f"{', '.join(f'{a:g}' for a in g.built_share)} ({int(n)}{' each' if len(g) > 1 else ''})"
                      for n, g in at.groupby("n_cities", sort=False)]
            parts.append(f"{w} at {', '.join(groups)}")
    return "; ".join(parts) or "holds at none, refuted at none"


def robustness_cell(robustness, claim_id):
    """ "23 hold, 30 refuted, 11 not shown of 64; depends on ..." of one claim from the robustness digest."""
    from ..analysis.multiverse import wording

    row = robustness[robustness.claim_id.astype(str) == str(claim_id)]
    if row.empty:
        return "not run"
    r = row.iloc[0]
    flipped = [p for p in str(r.flipped_by).split(";") if p and p != "nan"]
    verdicts = [str(r.holds_preregistered) == "True"]
    # wording() needs every verdict; the digest keeps counts: k of M joint, and whether any
    # one-at-a-time change flips the pre-registered verdict
    verdicts += [True] * int(r.joint_holding) + [False] * (int(r.joint_total) - int(r.joint_holding))
    verdicts += [not verdicts[0]] if flipped else []
    return (f"{int(r.joint_holding)} hold, {int(r.joint_refuted)} refuted, {int(r.joint_not_shown)} not shown of "
            f"{int(r.joint_total)}; {wording(verdicts, flipped)}")


def glance_markdown(claims, regime=None, robustness=None, censoring=None, maneuvers=None):
    """The glance: a tally of the paper's claims by verdict, then one line per claim (verdict part
    by part, effect with its CI, the shares of cities, and where the regime map and the multiverse
    have run, their verdicts), then our fairness claims, then (where the ``maneuvers`` target has
    run: its claims table `maneuvers`) our claims on the paper's extension."""
    from .digest import digest

    rows = digest(claims)
    paper = rows[(rows.source == "paper") & ~rows.claim_id.map(is_part)]
    parts = rows[rows.claim_id.map(is_part)]
    n_cities = int(paper.n_cities.max())
    body = []
    for r in paper.itertuples(index=False):
        verdict = verdict_cell(r, list(parts[parts.claim_id.map(parent) == r.claim_id].itertuples(index=False)),
                               censoring)
        body.append([r.claim_id, r.claim, verdict, _effect(r), cities_cell(r),
                     map_cell(regime, r.claim_id) if regime is not None else "not run",
                     robustness_cell(robustness, r.claim_id) if robustness is not None else "not run"])
    lines = [f"Of the paper's {len(paper)} claims, over {n_cities} cities: {tally(paper)}.", "",
             *markdown_table(HEADER, body, align="rllllll")]
    extension = maneuver_lines(digest(maneuvers)) if maneuvers is not None else []
    return "\n".join(lines + fairness_lines(rows) + extension) + "\n"


def fairness_lines(rows):
    """Our fairness claims (the F series, pre-registered in docs/preregistration.md) as a second table,
    with the same verdict, effect and cities columns; none when the table has no F rows."""
    fair = rows[rows.claim_id.map(series) == "F"]
    if fair.empty:
        return []
    body = [[r.claim_id, r.claim, word(r.verdict), _effect(r), cities_cell(r)] for r in fair.itertuples(index=False)]
    return ["", "Our fairness claims on every user's rate (the paper's future work; thresholds fixed before the "
            f"first run), on the same cities: {tally(fair)}.", "", *markdown_table(FAIR_HEADER, body, align="rllll")]


def maneuver_lines(rows):
    """Our claims on the paper's extension (M1-M5, docs/preregistration.md) as a third table, with
    the verdict, effect and cities columns, and the cities and seeds they were decided on; a row
    true by construction is marked a sanity check and left out of the findings' tally."""
    body = [[r.claim_id, r.claim, word(r.verdict) + (" (a sanity check)" if r.kind == "sanity" else ""), _effect(r),
             cities_cell(r)] for r in rows.itertuples(index=False)]
    scope = f"{int(rows.n_cities.max())} cities \u00d7 {int(rows.n_seeds.max())} seeds each"
    sanity, findings = rows[rows.kind == "sanity"], rows[rows.kind != "sanity"]
    checks = f"sanity checks: {tally(sanity)}; " if len(sanity) else ""
    return ["", "Our claims on the paper's extension (27 moves at several altitudes, a Q-network; `snakemake -j2 "
            f"maneuvers`; registered before its first run), on the headline family's first {scope}: {checks}"
            f"findings: {tally(findings)}.", "", *markdown_table(FAIR_HEADER, body, align="rllll")]
