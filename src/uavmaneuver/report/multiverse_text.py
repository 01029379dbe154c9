"""The report's wording of the multiverse: its choices in words, the robustness table of the
original's claims, and the sentences that group the claims by how their verdicts survive other
readings of the paper's open choices.

Every count comes from the multiverse's robustness and specification tables, every verdict word
from :func:`uavmaneuver.analysis.verdicts.word`. Pure functions (tables in, LaTeX out), no
Snakemake.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import pandas as pd

from ..analysis.claims import is_part
from ..analysis.verdicts import HOLDS, word
from .claim_labels import claim_label, in_claim_order
from .phrases import join_words
from .render import WRAP, latex_escape, latex_float

__all__ = ["CHOICE_WORDS", "choices_phrase", "favourable_phrase", "ours_robustness_phrase", 
           "robustness_table_latex"]

#: How the report's prose names the multiverse's choices (a key path without words here is printed as it is).
CHOICE_WORDS = {"learning.epsilon_decay_per_slot": "the exploration decay",
                "learning.offgrid_penalty": "the out-of-grid penalty",
                "channel.los.rician_k_db": "the LoS Rician factor",
                "channel.shadowing_spread": "whether the shadowing spread is a variance or a standard deviation",
                "scenario.users.speed_m_per_slot": "how slow the users walk",
                "pretrain.budget_episodes": "how long pre-training runs",
                "claims.convergence_tolerance": "the convergence tolerance",
                "figures.moving_average_slots": "the smoothing window",
                "claims.final_window_slots": "the final window"}


def _key(path: str) -> str:
    """A config key path as typewriter text that may break at underscores and slashes."""
    return f"\\texttt{{{latex_escape(path, breakable=True)}}}"


def choices_phrase(keys: Iterable[str]) -> str:
    """The multiverse's choices in words, e.g. "the exploration decay and the LoS Rician factor"."""
    return join_words([CHOICE_WORDS.get(k, _key(k)) for k in keys])


def _robustness_rows(robustness: pd.DataFrame, claims: pd.DataFrame, paper: bool = True) -> pd.DataFrame:
    """The robustness rows of the original's claims (parts included), or with ``paper=False`` of our
    own whole claims, in claims-table order."""
    rows = in_claim_order(claims)
    rows = rows[rows.source == "paper"] if paper else rows[(rows.source != "paper") & ~rows.claim_id.map(is_part)]
    table = robustness.assign(claim_id=robustness.claim_id.astype(str)).set_index("claim_id")
    return table.loc[[c for c in rows.claim_id if c in table.index]].reset_index()


def _agreeing(text: str, n: int) -> str:
    """`text`, a robustness wording of one claim ("fails under ..."), for `n` claims ("fail under ...")."""
    return text if n == 1 else re.sub(r"^(fail|depend|hold)s\b", r"\1", text)


def _keys_text(flipped: Any) -> str:
    """The robustness table's ``flipped_by`` cell (key paths joined by ";") as typewriter keys, "none" when empty."""
    keys = [k for k in str(flipped).split(";") if k and k != "nan"]
    return ", ".join(_key(k) for k in keys) if keys else "none"


def robustness_table_latex(robustness: pd.DataFrame, claims: pd.DataFrame, caption: str, label: str) -> str:
    """The multiverse's verdicts of the original's claims: pre-registered verdict, how many joint
    readings it holds in (with the CI of that share), the choices whose single change flips it,
    the favourable reading's verdict on fresh cities and the pre-registered wording."""
    rows = _robustness_rows(robustness, claims)
    spec = (f"@{{}}l l {WRAP}p{{0.15\\linewidth}}{WRAP}p{{0.33\\linewidth}} l "
            f"{WRAP}p{{0.24\\linewidth}}@{{}}")
    header = [r"\#", "Pre-reg.", r"Joint: holds in [95\,\% CI of share]", "Flipped by (one at a time)",
              "Fresh cities", "Robustness"]
    body = []
    for r in rows.itertuples(index=False):
        share = latex_escape(f"[{r.joint_share_ci_low:.2f}, {r.joint_share_ci_high:.2f}]")
        body.append([claim_label(r.claim_id), word(r.verdict_preregistered),
                     f"{int(r.joint_holding)} of {int(r.joint_total)} {share}", _keys_text(r.flipped_by),
                     word(r.verdict_favourable_fresh), latex_escape(str(r.wording).replace("`", ""), breakable=True)])
    return latex_float(spec, header, body, caption, label)  # one row per claim and part: one page at most


def _reading_text(value: Any) -> str:
    """One choice's reading as LaTeX: ``null`` for no value."""
    return "null" if value is None or (isinstance(value, float) and np.isnan(value)) else latex_escape(str(value))


def favourable_phrase(specifications: pd.DataFrame, robustness: pd.DataFrame, claims: pd.DataFrame,
                      keys: Sequence[str]) -> str:
    """The favourable reading: where it differs from the pre-registered one, and how many of the
    original's whole claims hold under it in the joint search and on the fresh cities (the honest
    count, free of the search's selection)."""
    from ..analysis.multiverse import same_reading

    rows = _robustness_rows(robustness, claims)
    whole = [c for c in rows.claim_id if not is_part(c)]
    spec_id = str(rows.favourable_spec_id.iloc[0])
    t = specifications.assign(claim_id=specifications.claim_id.astype(str))
    mine, pre = t[t.spec_id == spec_id], t[t.design == "preregistered"]
    differs = [f"{_key(k)} = {_reading_text(mine[k].iloc[0])} (pre-registered {_reading_text(pre[k].iloc[0])})"
               for k in keys if not same_reading(mine[k].iloc[0], pre[k].iloc[0])]
    joint, fresh = (mine[(mine.design == d) & mine.claim_id.isin(whole)] for d in ("joint", "favourable_fresh"))

    def held(part):
        """How many of `part`'s claims hold."""
        return sum(word(v) == HOLDS for v in part.verdict)

    n_fresh = int(fresh.n_cities.iloc[0]) if len(fresh) else 0
    return (f"it differs from the pre-registered reading in {join_words(differs) if differs else 'no choice'}; "
            f"under it {held(joint)} of the original's {len(whole)} claims hold on the joint design's cities "
            f"and {held(fresh)} on {n_fresh} fresh cities")


def ours_robustness_phrase(robustness: pd.DataFrame, claims: pd.DataFrame) -> str:
    """How our own numbered checks fare in the multiverse: how many hold, fail or depend."""
    words = [str(w) for w in _robustness_rows(robustness, claims, paper=False).wording]

    def counted(head, said):
        """How many of the wordings begin with `head`, and `said` agreeing with that number."""
        n = sum(w.startswith(head) for w in words)
        return f"{n} {_agreeing(said, n)}"

    return (f"of our {len(words)} numbered checks, {counted('holds under every', 'holds under every reading')}, "
            f"{counted('fails under every', 'fails under every reading')} and "
            f"{counted('depends', 'depends on the choices')}")
