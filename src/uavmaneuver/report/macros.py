"""The report's TeX macros: one set per claims row (its text, value, interval, verdict, parts),
the totals by verdict, and writing any macros as ``\\newcommand`` lines.

``paper/report.tex`` quotes a claim only through these macros, so its text changes with the
claims table and cannot contradict it. Pure functions (tables in, strings out), no Snakemake;
``workflow/scripts/paper_inputs.py`` calls them.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import Any

import pandas as pd

from ..analysis.claims import is_part, split_id
from ..analysis.verdicts import HOLDS, NOT_SHOWN, REFUTED, parse_flag, predicate, word
from .claim_labels import claim_label, claim_suffix, in_claim_order
from .formatting import format_number
from .phrases import count_phrase, durations_phrase, lower_first, verdicts_phrase
from .render import latex_escape

__all__ = ["claim_macros", "macros_to_latex"]

#: Macros: name -> (number of arguments, LaTeX body).
Macros = dict[str, tuple[int, str]]


def _share_pct(value: Any) -> str:
    """A share in [0, 1] as a percentage for the text ("34.4")."""
    return format_number(100 * float(value))


def _row_macros(r: Any, over_cities: bool, durations: Sequence[int]) -> Macros:
    """The macros of one claims row, named ``Claim<Field><suffix>``."""
    s, flag = claim_suffix(r.claim_id), parse_flag(r.holds)
    out: Macros = {f"ClaimText{s}": (0, latex_escape(r.claim)),
                   f"ClaimMetric{s}": (0, latex_escape(r.metric, breakable=True)),
                   f"ClaimValue{s}": (0, latex_escape(format_number(r.value))),
                   f"ClaimCIlow{s}": (0, latex_escape(format_number(r.ci_low))),
                   f"ClaimCIhigh{s}": (0, latex_escape(format_number(r.ci_high))),
                   f"ClaimNSeeds{s}": (0, latex_escape(format_number(r.n_seeds))),
                   f"ClaimHolds{s}": (0, predicate(r.verdict)),
                   f"ClaimVerdict{s}": (0, word(r.verdict)),
                   f"ClaimIfHolds{s}": (2, "#1" if flag else "#2")}
    if over_cities:
        out.update({f"ClaimCities{s}": (0, count_phrase(r.share_of_cities_holding, r.n_cities)),
                    f"ClaimNCities{s}": (0, format_number(r.n_cities)),
                    f"ClaimShare{s}": (0, _share_pct(r.share_of_cities_holding)),
                    f"ClaimShareLow{s}": (0, _share_pct(r.share_ci_low)),
                    f"ClaimShareHigh{s}": (0, _share_pct(r.share_ci_high))})
    holds_at = getattr(r, "holds_at", None)
    if isinstance(holds_at, str) and holds_at:
        out[f"ClaimHoldsAt{s}"] = (0, durations_phrase(holds_at, durations))
    return out


def _total_macros(rows: pd.DataFrame) -> Macros:
    """How many whole claims there are and how many have each verdict; with a ``source`` column,
    the paper's and ours apart (ours split into findings and sanity checks)."""
    whole_rows = rows[~rows.claim_id.map(is_part)]  # parts are not claims of their own
    out: Macros = {"NClaims": (0, str(len(whole_rows)))}
    for w, name in ((HOLDS, "Hold"), (REFUTED, "Refuted"), (NOT_SHOWN, "NotShown")):
        out[f"NClaims{name}"] = (0, str(sum(word(v) == w for v in whole_rows.verdict)))
    if "source" not in rows.columns:
        return out
    paper = rows[rows.source == "paper"]
    whole = whole_rows[whole_rows.source == "paper"]
    items = "".join(f"\\claimverdict{{{claim_suffix(c)}}}{{{claim_label(c)}}}" for c in paper.claim_id)
    ours = whole_rows[whole_rows.source != "paper"]
    kinds = ours.kind if "kind" in ours.columns else pd.Series("finding", index=ours.index)
    findings, sanity = ours[kinds != "sanity"], ours[kinds == "sanity"]
    out.update({"NPaperClaims": (0, str(len(whole))),
                "NPaperClaimsHold": (0, str(sum(word(v) == HOLDS for v in whole.verdict))),
                "PaperClaimsHoldPhrase": (0, verdicts_phrase(whole)),
                "PaperClaimItems": (0, items),
                "NOurClaims": (0, str(len(ours))),
                "NOurFindings": (0, str(len(findings))),
                "OurFindingsPhrase": (0, verdicts_phrase(findings, named=False)),
                "NOurSanity": (0, str(len(sanity))),
                "OurSanityPhrase": (0, verdicts_phrase(sanity, named=False))})
    return out


def claim_macros(claims: pd.DataFrame, prefix: str = "", durations: Sequence[int] = ()) -> Macros:
    """Macros for every claim row, keyed ``<prefix>Claim<Field><suffix>``, plus the totals.

    Verdict words come from :func:`uavmaneuver.analysis.verdicts.word` and
    :func:`~uavmaneuver.analysis.verdicts.predicate`, counts of cities from
    :func:`.phrases.count_phrase` and the durations of claims stated across them from
    :func:`.phrases.durations_phrase`. A parent row ("5") gets ``ClaimParts`` naming each of its
    part rows ("5a", "5b") with its own verdict.

    Parameters
    ----------
    claims : pandas.DataFrame
        A claims table (``results/<run>/claims/claims.csv``).
    prefix : str
        Put before every name (``"Illus"`` for the illustrative city's table).
    durations : sequence of int
        The flight durations (slots) the table was decided at.

    Returns
    -------
    dict
        Macro name -> (number of arguments, LaTeX body).
    """
    rows = in_claim_order(claims)
    over_cities = "share_of_cities_holding" in rows.columns
    out: Macros = {}
    for r in rows.itertuples(index=False):
        out.update(_row_macros(r, over_cities, durations))
    for parent, part_rows in _parts(rows).items():
        out[f"ClaimParts{claim_suffix(parent)}"] = (0, _parts_sentence(part_rows, over_cities, durations))
    out.update(_total_macros(rows))
    return {prefix + name: value for name, value in out.items()}


def _parts(rows: pd.DataFrame) -> dict[str, list[Any]]:
    """The part rows ("5a", "5b") of each conjunctive claim, keyed by the claim's number ("5"), in table order."""
    parts: dict[str, list[Any]] = {}
    for r in rows.itertuples(index=False):
        number, part = split_id(r.claim_id)
        if part:
            parts.setdefault(str(number), []).append(r)
    return parts


def _parts_sentence(part_rows: list[Any], over_cities: bool, durations: Sequence[int]) -> str:
    """One sentence per part: its wording and verdict, where along the durations it holds when it
    does not hold as stated, and over a city ensemble on how many cities it holds by itself."""
    sentences = []
    for r in part_rows:
        text = f"Part {claim_label(r.claim_id)}, {latex_escape(lower_first(r.claim)).rstrip('.')}, {predicate(r.verdict)}"
        holds_at = getattr(r, "holds_at", None)
        if parse_flag(r.holds) is not True and isinstance(holds_at, str) and holds_at and holds_at != "none":
            text += f" as stated, but holds {durations_phrase(holds_at, durations)}"
        if over_cities:
            text += f" (by itself on {count_phrase(r.share_of_cities_holding, r.n_cities)} cities)"
        sentences.append(text + ".")
    return " ".join(sentences)


def macros_to_latex(macros: Mapping[str, Any]) -> str:
    """``\\newcommand`` lines; a value is a (nargs, body) pair or a number/string to format."""
    lines = ["% Generated from the claims tables, the aggregates and the config; do not edit."]
    for name, value in macros.items():
        if not re.fullmatch(r"[A-Za-z]+", name):
            raise ValueError(f"TeX macro names must be letters only: {name!r}")
        nargs, body = value if isinstance(value, tuple) else (0, _macro_body(value))
        lines.append(f"\\newcommand{{\\{name}}}{f'[{nargs}]' if nargs else ''}{{{body}}}")
    return "\n".join(lines) + "\n"


def _macro_body(value: Any) -> str:
    """A macro's body: a string as it is (LaTeX already), a number formatted and escaped."""
    if isinstance(value, str):
        return value
    return latex_escape(format_number(value))
