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
from ..analysis.multiverse_inference import ALPHA, RESIDUAL
from ..analysis.multiverse_robustness import PAPER_CLAIMS
from ..analysis.verdicts import HOLDS, word
from .claim_labels import claim_label, in_claim_order
from .multiverse_render import n_tested, p_text
from .phrases import join_words
from .render import WRAP, latex_escape, latex_float

__all__ = ["CHOICE_WORDS", "choices_phrase", "favourable_phrase", "null_test_phrase", "ours_robustness_phrase",
           "robustness_table_latex", "sensitivity_phrase"]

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


def robustness_table_latex(robustness: pd.DataFrame, claims: pd.DataFrame, caption: str, label: str) -> str:
    """The multiverse's verdicts of the original's claims: pre-registered verdict, how many joint
    readings it holds in (with the CI of that share), how many by the t rule and the joint null
    test's p-value, the favourable reading's verdict on fresh cities and the pre-registered
    wording, which names the choices whose single change flips the verdict (robustness.csv's
    ``flipped_by``)."""
    rows = _robustness_rows(robustness, claims)
    spec = f"@{{}}l l {WRAP}p{{0.16\\linewidth}} l l {WRAP}p{{0.42\\linewidth}}@{{}}"
    header = [r"\#", "Pre-reg.", r"Joint: holds in [95\,\% CI of share]", r"t rule; null $p$", "Fresh cities",
              "Robustness (the choices that flip it one at a time)"]
    body = []
    for r in rows.itertuples(index=False):
        share = latex_escape(f"[{r.joint_share_ci_low:.2f}, {r.joint_share_ci_high:.2f}]")
        tested = "--" if np.isnan(float(r.joint_null_p)) else f"{int(r.joint_holding_t)}; {p_text(r.joint_null_p)}"
        body.append([claim_label(r.claim_id), word(r.verdict_preregistered),
                     f"{int(r.joint_holding)} of {int(r.joint_total)} {share}", tested,
                     word(r.verdict_favourable_fresh),
                     latex_escape(str(r.wording).replace("`", ""), breakable=True)])
    return latex_float(spec, header, body, caption, label)  # one row per claim and part: one page at most


def null_test_phrase(robustness: pd.DataFrame, claims: pd.DataFrame) -> str:
    """The joint null test in its registered words for the original's claims and parts: those that
    hold in more joint readings than if they had no effect (p below 0.05), then the others, how
    many claims were tested and that the p-values are not adjusted for that number."""
    rows = _robustness_rows(robustness, claims)
    rows = rows[rows.joint_null_p.notna()]
    more = [claim_label(c) for c, p in zip(rows.claim_id, rows.joint_null_p) if p < ALPHA]
    fewer = len(rows) - len(more)

    each = f"for each of {_claims_text(more)}" if len(more) > 1 else f"for {_claims_text(more)}" if more else ""
    said = [f"{each}, more joint readings hold than if it had no effect"] if more else []
    others = "the original's other claims and parts" if more else "the original's claims and parts"
    said += [f"for {'each of ' if fewer > 1 else ''}{others}, no more joint readings hold than if it had no "
             "effect"] if fewer else []
    return (f"{'; '.join(said)} (at $p<{ALPHA:g}$; {n_tested(robustness)} claims tested, every row of the "
            "robustness table, $p$ not adjusted for that number)")


def _claims_text(labels: Sequence[str]) -> str:
    """ "claim~II", "claims~II and VI"."""
    return f"claim~{labels[0]}" if len(labels) == 1 else f"claims~{join_words(labels)}"


def sensitivity_phrase(sensitivity: pd.DataFrame, claims: pd.DataFrame) -> str:
    """Which choice moves each of the original's whole claims across the joint readings, in the
    registered words: *moved mainly by* the choice with the largest share when it is at least 0.5
    (the claims one choice moves mainly named together), otherwise its two largest choices with
    their shares. A claim whose shares all print as 0.00 (the joint readings confound the
    choices) or whose effect does not vary is said so, not given two arbitrary choices."""
    t = sensitivity.assign(claim_id=sensitivity.claim_id.astype(str))
    t = t[t.choice != RESIDUAL]
    mainly, most, confounded, fixed = {}, [], [], []
    for claim in in_claim_order(claims).claim_id:
        shares = t[t.claim_id == claim].set_index("choice").variance_share
        if claim not in PAPER_CLAIMS or shares.empty:
            continue
        name = claim_label(claim)
        if shares.isna().all():
            fixed.append(name)
            continue
        top = shares.sort_values(ascending=False, kind="stable").iloc[:2]
        words = [CHOICE_WORDS.get(k, _key(k)) for k in top.index]
        if round(float(top.iloc[0]), 2) == 0:
            confounded.append(name)
        elif top.iloc[0] >= 0.5:
            mainly.setdefault(words[0], []).append((name, top.iloc[0]))
        else:
            verb = "is moved " if not most else ""  # the first says it; the others share it
            most.append(f"claim~{name} {verb}most by {join_words(words)} ({', '.join(f'{v:.2f}' for v in top)})")
    said = []
    for choice, named in mainly.items():
        labels, values = zip(*named)
        verb = "is" if len(labels) == 1 else "are"
        said.append(f"{_claims_text(labels)} {verb} moved mainly by {choice} "
                    f"({join_words([f'{v:.2f}' for v in values])})")
    said += most
    if confounded:
        said.append(f"for {_claims_text(confounded)} no single choice explains a share of the effect beyond the "
                    "others (every share 0.00: the joint readings confound them)")
    if fixed:
        said.append(f"the effect of {_claims_text(fixed)} does not vary across the joint readings")
    return "; ".join(said)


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
