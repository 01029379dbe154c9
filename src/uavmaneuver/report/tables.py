"""The claims tables (``results/<run>/claims/claims.md`` and ``.tex``), rendered by :mod:`.render`.

One row per claim in table order (:func:`.claim_labels.in_claim_order`), its verdict in the
words of :func:`uavmaneuver.analysis.verdicts.word`; a city ensemble's table also shows the
share of cities in which each claim points its way, holds and is refuted. Pure functions (tables
in, strings out), no Snakemake; ``workflow/scripts/claims.py`` calls them.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from ..analysis.verdicts import REFUTED, word
from .claim_labels import claim_suffix, in_claim_order
from .formatting import ci_text, format_number
from .render import WRAP, latex_escape, latex_longtable, markdown_table

__all__ = ["CITY_SHARES", "CLAIM_COLUMNS", "claims_to_latex", "claims_to_markdown"]

#: Columns every claims table has (``results/<run>/claims/claims.csv`` has more).
CLAIM_COLUMNS = (
    "claim_id", "claim", "metric", "definition",
    "value", "ci_low", "ci_high", "n_seeds", "holds", "verdict",
)
#: The share-of-cities columns of an ensemble's table, in the order the renderings show them:
#: (header, share, low, high).
CITY_SHARES = (("in its direction", "share_of_cities_in_direction", "direction_ci_low", "direction_ci_high"),
               ("holding", "share_of_cities_holding", "share_ci_low", "share_ci_high"),
               (REFUTED, "share_of_cities_refuted", "refuted_ci_low", "refuted_ci_high"))



def _sorted_claims(df: pd.DataFrame) -> pd.DataFrame:
    """`df` in claim order, after checking it has every column of :data:`CLAIM_COLUMNS`."""
    missing = [c for c in CLAIM_COLUMNS if c not in df.columns]
    if missing:
        raise ValueError(f"claims table lacks columns {missing}")
    return in_claim_order(df)


def _pools_cities(df: pd.DataFrame) -> bool:
    """True for a table over a city ensemble, which also shows the share of cities holding."""
    return "share_of_cities_holding" in df.columns


def _share_cells(r: Any) -> list[str]:
    """A row's shares of cities, each "0.34 [0.2, 0.52]", in :data:`CITY_SHARES` order."""
    return [f"{format_number(getattr(r, share))} {ci_text(getattr(r, low), getattr(r, high))}"
            for _, share, low, high in CITY_SHARES]


def _city_counts(r: Any) -> str:
    """A row's cities as counts, "22 / 11 / 3 of 32" (in its direction / holding / refuted)."""
    n = int(r.n_cities)
    counts = " / ".join(str(int(round(float(getattr(r, share)) * n))) for _, share, _, _ in CITY_SHARES)
    return f"{counts} of {n}"


def _censored(r: Any) -> str:
    """A row's share of censored cities (convergence claims), empty for the other claims."""
    value = getattr(r, "censored_share", np.nan)
    return "" if pd.isna(value) else format_number(value)


def claims_to_markdown(df: pd.DataFrame) -> str:
    """Render the claims as a GitHub-flavoured Markdown table.

    One row per claim, sorted by ``claim_id`` (a claim before its parts); pipes in free text are escaped
    so a claim cannot split a row.

    Parameters
    ----------
    df : pandas.DataFrame
        Columns :data:`CLAIM_COLUMNS`; ``kind`` and ``censored_share`` are shown when present; a
        city ensemble's table (with ``n_cities`` and the :data:`CITY_SHARES` columns) also shows
        the share of cities in which the claim's effect points its way, holds and is refuted,
        each with its CI.

    Returns
    -------
    str
        Header, separator and one line per claim, newline-terminated.
    """
    rows = _sorted_claims(df)
    cities = _pools_cities(rows)
    kinds, censored = "kind" in rows.columns, "censored_share" in rows.columns
    head = ["id", "claim", "metric", "value", "95% CI", "seeds", "verdict"] + (["kind"] if kinds else [])
    head += ["censored"] if censored else []
    head += [f"cities {h} (95% CI)" for h, *_ in CITY_SHARES] if cities else []
    body = []
    for r in rows.itertuples(index=False):
        cells = [r.claim_id, r.claim, r.metric, format_number(r.value), ci_text(r.ci_low, r.ci_high),
                 format_number(r.n_seeds), word(r.verdict)] + ([r.kind] if kinds else [])
        cells += [_censored(r)] if censored else []
        cells += [f"{c} of {format_number(r.n_cities)}" for c in _share_cells(r)] if cities else []
        body.append(cells)
    return "\n".join(markdown_table(head, body, align="rllrlrl" + "l" * (len(head) - 7))) + "\n"


def _latex_row(r: Any, cities: bool) -> list[str]:
    """One claim's cells in the LaTeX table: its metric with its definition beneath, in small type."""
    metric = latex_escape(r.metric, breakable=True)
    definition = str(r.definition).strip() if pd.notna(r.definition) else ""
    if definition:
        metric += r" \newline{\footnotesize " + latex_escape(definition, breakable=True) + "}"
    cells = [claim_suffix(r.claim_id), latex_escape(r.claim), metric, latex_escape(format_number(r.value)),
             latex_escape(ci_text(r.ci_low, r.ci_high)), latex_escape(format_number(r.n_seeds)), word(r.verdict)]
    return cells + ([latex_escape(_city_counts(r))] if cities else [])


def claims_to_latex(df: pd.DataFrame, caption: str | None = None,
                    label: str | None = None, ci_level_pct: Any = 95) -> str:
    """Render the claims as a booktabs ``longtable`` for the report.

    A ``longtable`` so that a growing list of claims breaks across pages instead of running off
    one. Wrapping text columns are ragged-right and unhyphenated, which keeps each claim
    searchable in the PDF text.

    Parameters
    ----------
    df : pandas.DataFrame
        Columns :data:`CLAIM_COLUMNS`; a city ensemble's table (see :func:`claims_to_markdown`)
        gets a last column with the share of cities holding, and narrower text columns.
    caption : str, optional
        LaTeX caption text (inserted as is, not escaped).
    label : str, optional
        ``\\label`` key for the table.
    ci_level_pct : number
        Confidence level of ``ci_low``/``ci_high``, for the column header.

    Returns
    -------
    str
        A complete ``longtable`` environment; needs ``booktabs``, ``longtable``
        and ``array`` in the preamble.
    """
    rows = _sorted_claims(df)
    cities = _pools_cities(rows)
    claim_w, metric_w = ("0.24", "0.20") if cities else ("0.30", "0.26")
    spec = (f"@{{}}r{WRAP}p{{{claim_w}\\linewidth}}{WRAP}p{{{metric_w}\\linewidth}}"
            f"r{WRAP}p{{0.12\\linewidth}}r{WRAP}p{{0.08\\linewidth}}"
            + (f"{WRAP}p{{0.10\\linewidth}}" if cities else "") + "@{}")
    header = [r"\#", "Claim", "Metric", "Value", f"{latex_escape(format_number(ci_level_pct))}\\,\\% CI", "$n$",
              "Verdict"] + (["Cities: its way / holding / refuted"] if cities else [])
    body: list[Any] = []
    for i, r in enumerate(rows.itertuples(index=False)):
        body += [r"\addlinespace"] if i else []
        body.append(_latex_row(r, cities))
    return latex_longtable(spec, header, body, caption, label, colsep_pt=4)
