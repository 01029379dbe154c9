"""The report's generated phrases: lists of words, counts, durations, built-up shares, and the
findings quoted from the tables (where the UAVs end up, the regret, the fairness metrics).

A sentence of the report that states a result takes its verdict words, counts and values from
here, so that the prose cannot say "holds" where the claims table says it does not. Claims are
read in table order (:func:`.claim_labels.in_claim_order`), never from a fixed list. Pure
functions (tables in, LaTeX strings out), no Snakemake.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from ..analysis.claims import is_part
from ..analysis.verdicts import HOLDS, NOT_SHOWN, REFUTED, predicate, word
from ..names import DESIGN_WORDS
from .claim_labels import claim_label, in_claim_order
from .formatting import ci_text, format_number
from .render import latex_escape

__all__ = ["agreement_phrase", "count_phrase", "durations_phrase", "fairness_phrase", "join_words",
           "levels_phrase", "locations_phrase", "map_sizes_phrase", "regret_phrase", "verdicts_phrase"]


def join_words(words: Sequence[str], conjunction: str = "and") -> str:
    """ "a", "a and b", "a, b and c"."""
    words = list(words)
    if len(words) <= 1:
        return "".join(words)
    return ", ".join(words[:-1]) + f" {conjunction} " + words[-1]


def count_phrase(share: float, n: int) -> str:
    """ "11 of 32": how many of ``n`` units a share in [0, 1] stands for."""
    return f"{int(round(float(share) * int(n)))} of {int(n)}"


def durations_phrase(holds_at: Any, durations: Sequence[int]) -> str:
    """Where a claim stated across flight durations holds, in words.

    ``holds_at`` is the claims table's cell: "none", "N >= 2,000" (from that duration on) or a
    list "100, 300"; ``durations`` are the durations the table was decided at.
    """
    text = str(holds_at).strip() if isinstance(holds_at, str) else ""
    if not text or text == "none":
        return "at none of the flight durations"
    if text.startswith("N >= "):
        first = int(text[5:].replace(",", ""))
        if durations and first <= min(durations):
            return "at every flight duration"
        return f"from a flight of N = {first:,} slots on"
    held = [int(x.replace(",", "")) for x in text.split(", ")]
    return "only at N = " + join_words([f"{n:,}" for n in held]) + " slots"


def levels_phrase(levels: Iterable[float], all_levels: Sequence[float]) -> str:
    """The built-up shares at which a claim holds, in words."""
    held = sorted(float(a) for a in levels)
    if not held:
        return "at no built-up share"
    if len(held) == len(all_levels):
        return "at every built-up share"
    return ("at built-up share " if len(held) == 1 else "at built-up shares ") + join_words([f"{a:g}" for a in held])


def map_sizes_phrase(regime: pd.DataFrame, seeds_of: Mapping[int, int]) -> str:
    """How many cities and seeds each level of the regime map rests on, e.g. "6 cities with 8
    seeds each at built-up shares 0.1, ... and 32 cities with 16 seeds each at 0.5".

    ``seeds_of`` maps a level's city count to its seeds per city (the headline's cities carry
    the headline's seeds).
    """
    levels = regime.drop_duplicates("built_share").sort_values("built_share")
    parts = []
    for n, group in levels.groupby("n_cities", sort=False):
        shares = join_words([f"{a:g}" for a in group.built_share])
        noun = "share" if len(group) == 1 else "shares"
        parts.append(f"{int(n)} cities with {seeds_of.get(int(n), '?')} seeds each at built-up {noun} {shares}")
    return "; ".join(parts)


def verdicts_phrase(rows: pd.DataFrame, named: bool = True) -> str:
    """Claims by verdict: "claim II holds, claims I, IV, V, VI and VIII are refuted and claims III
    and VII are not shown" (``named``), or "1 holds, 5 are refuted and 2 are not shown"."""
    parts = []
    for w in (HOLDS, REFUTED, NOT_SHOWN):
        ids = [c for c, v in zip(rows.claim_id, rows.verdict) if word(v) == w]
        if not ids:
            continue
        if named:
            parts.append(f"{'claim' if len(ids) == 1 else 'claims'} {join_words([claim_label(c) for c in ids])} "
                         f"{predicate(w, len(ids))}")
        else:
            parts.append(f"{len(ids)} {predicate(w, len(ids))}")
    return join_words(parts) if parts else "none is decided"


def lower_first(text: Any) -> str:
    """`text` with its first letter in lower case, to continue a sentence, unless it starts with
    an acronym ("LoS ...")."""
    text = str(text)
    return text[:1].lower() + text[1:] if text[:2] != text[:2].upper() else text


def locations_phrase(locations: pd.DataFrame, labels: Mapping[str, str]) -> str:
    """Where each learner's UAV is at the last slot Fig. 3 shows: its distance to the nearest
    user (m) and how many users it sees in LoS; `labels` names each policy's UAV."""
    last = int(locations.slot.max())
    at = locations[locations.slot == last]
    users = at[at.who == "user"][["x_m", "y_m"]].to_numpy()
    parts = []
    for r in at[at.who == "uav"].itertuples(index=False):
        nearest = float(np.min(np.hypot(users[:, 0] - r.x_m, users[:, 1] - r.y_m)))
        parts.append(f"the {labels.get(r.policy, r.policy)} UAV is {format_number(nearest, 2)}~m from the nearest "
                     f"user and sees {int(r.los_users)} of {len(users)} users in LoS")
    return f"at slot {last:,}, " + "; ".join(parts[:-1]) + ("; and " if len(parts) > 1 else "") + parts[-1]


def regret_phrase(claims: pd.DataFrame, reference: str, labels: Mapping[str, str]) -> str:
    """The ensemble's pooled regret of each policy against ``reference``, from the claims rows
    whose metric reads "regret of <policy> against <reference>"; empty when there are none."""
    pattern = re.compile(rf"regret of (\S+) against {re.escape(reference)}\b")
    parts = []
    for r in in_claim_order(claims).itertuples(index=False):
        match = pattern.match(str(r.metric))
        if match:
            who = match.group(1)
            parts.append(f"{latex_escape(labels.get(who, who))} {format_number(r.value)} "
                         f"{latex_escape(ci_text(r.ci_low, r.ci_high))}")
    return join_words(parts)


def agreement_phrase(ensemble: pd.DataFrame, illustrative: pd.DataFrame) -> str:
    """On how many of the paper's claims the illustrative city's verdict equals the ensemble's,
    e.g. "6 of the original's 8 claims (all but II and III)"."""
    a = in_claim_order(ensemble)
    b = in_claim_order(illustrative)
    paper = a[(a.source == "paper") & ~a.claim_id.map(is_part)]
    illus = dict(zip(b.claim_id, b.verdict.map(word)))
    differ = [claim_label(c) for c, v in zip(paper.claim_id, paper.verdict) if c in illus and word(v) != illus[c]]
    text = f"{len(paper) - len(differ)} of the original's {len(paper)} claims"
    return text + (f" (all but {join_words(differ)})" if differ else "")


def fairness_phrase(table: pd.DataFrame, metric: str, designs: Sequence[str]) -> str:
    """One metric of the fairness table for `designs` (in this order, those it has), e.g.
    "0.3 [0.27, 0.33] for zero-initialised Q-learning and 0.86 [0.83, 0.89] for the fair enhanced learner"."""
    rows = table[(table.metric == metric) & (table.user == -1)].set_index("policy")
    return join_words([f"{latex_escape(format_number(rows.loc[p, 'value']))} "
                       f"{latex_escape(ci_text(rows.loc[p, 'ci_low'], rows.loc[p, 'ci_high']))} for "
                       f"{DESIGN_WORDS.get(p, latex_escape(p))}" for p in designs if p in rows.index])
