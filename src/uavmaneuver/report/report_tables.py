"""The report's two reference tables: each claim's measure and interval method once
(``definitions_table_latex``) and the run's setup, one row per config section
(``params_table_latex``), rendered by :mod:`.render`.

The verdicts themselves are stated in the report's verdict list (:mod:`.report_verdicts`), not
here. Pure functions (tables and config in, LaTeX out), no Snakemake.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import pandas as pd

from ..analysis.claims import series, split_id
from .claim_labels import claim_label, in_claim_order
from .formatting import flatten_config, unit_of, value_text
from .render import WRAP, latex_escape, latex_longtable

__all__ = ["definition_groups", "definitions_table_latex", "params_table_latex"]

_CI_HEADS = ("pooled:", "per city:")


def _split_outside_parentheses(text: str) -> list[str]:
    """`text` split at the semicolons not inside parentheses, pieces stripped, empty ones dropped."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += (ch == "(") - (ch == ")")
        if ch == ";" and depth == 0:
            parts.append(text[start:i].strip())
            start = i + 1
    parts.append(text[start:].strip())
    return [p for p in parts if p]


def _measure_and_methods(definition: Any) -> tuple[str, tuple[str, ...]]:
    """A definition cell split into its measure and its CI methods (the pieces starting :data:`_CI_HEADS`)."""
    text = str(definition).strip() if isinstance(definition, str) else ""
    pieces = _split_outside_parentheses(text)
    methods = tuple(p for p in pieces if p.startswith(_CI_HEADS))
    measure = "; ".join(p for p in pieces if not p.startswith(_CI_HEADS))
    return measure, methods


def definition_groups(claims: pd.DataFrame, names: Iterable[str]) -> tuple[list[tuple[list[str], str]], list[str], dict[str, str]]:
    """Each measure and each CI method once.

    A row's definition is split (outside parentheses) at ";" into its measure and its CI methods
    (the parts starting "pooled:" or "per city:"). Rows whose measures differ only by the
    policy names in them share one definition, written with the first row's names.

    Parameters
    ----------
    claims : pandas.DataFrame
        With ``claim_id`` and ``definition``.
    names : iterable of str
        Policy names that may differ between rows of one shared definition.

    Returns
    -------
    groups : list of (claim ids, measure)
    methods : list of str
        The distinct CI methods, in order of first use.
    key_of : dict
        claim id -> the label of its definition ("D1", ...).
    """
    pattern = re.compile(r"\b(" + "|".join(sorted(map(re.escape, names), key=len, reverse=True)) + r")\b") if names else None
    groups: dict[str, tuple[list[str], str]] = {}
    methods: list[str] = []
    for r in in_claim_order(claims).itertuples(index=False):
        measure, row_methods = _measure_and_methods(r.definition)
        for m in row_methods:
            if m not in methods:
                methods.append(m)
        shape = pattern.sub("<policy>", measure) if pattern else measure
        groups.setdefault(shape, ([], measure))[0].append(r.claim_id)
    ordered = list(groups.values())
    key_of = {cid: f"D{i + 1}" for i, (ids, _) in enumerate(ordered) for cid in ids}
    return ordered, methods, key_of


def _id_span(ids: Sequence[str], order: Sequence[str]) -> str:
    """The rows of one definition: runs of adjacent rows with consecutive numbers as "XI--XXV"."""
    position = {c: i for i, c in enumerate(order)}
    runs: list[list[str]] = []
    for c in ids:
        last = runs[-1][-1] if runs else None
        if (last is not None and position[c] == position[last] + 1 and series(c) == series(last)
                and split_id(c)[0] - split_id(last)[0] <= 1):
            runs[-1].append(c)
        else:
            runs.append([c])
    return ", ".join(claim_label(r[0]) if len(r) == 1 else
                     (f"{claim_label(r[0])}, {claim_label(r[1])}" if len(r) == 2 else
                      f"{claim_label(r[0])}--{claim_label(r[-1])}") for r in runs)


def definitions_table_latex(claims: pd.DataFrame, names: Iterable[str], caption: str, label: str) -> str:
    """Each measure of the claims table and each CI method once: a key per group of rows whose
    measures differ only by the policies they name (:func:`definition_groups`), with the claims
    it defines, then the CI methods. The verdicts themselves are the report's verdict list's."""
    rows = in_claim_order(claims)
    groups, methods, _ = definition_groups(rows, names)
    spec = f"@{{}}l{WRAP}p{{0.1\\linewidth}}{WRAP}p{{0.82\\linewidth}}@{{}}"
    body: list[Any] = [[f"D{i + 1}", _id_span(ids, list(rows.claim_id)), latex_escape(measure, breakable=True)]
                       for i, (ids, measure) in enumerate(groups)]
    body.append(r"\midrule")
    for m in methods:
        head, rest = m.split(":", 1)
        body.append(["CI", latex_escape(head), latex_escape(rest.strip(), breakable=True)])
    return latex_longtable(spec, ["Key", "Claims", "Definition"], body, caption, label)


def params_table_latex(config: Mapping[str, Any], caption: str, label: str, skip: Iterable[str] = ()) -> str:
    """The run's configuration, one row per section: its path and its settings as
    ``key = value unit`` separated by semicolons, so that long key paths wrap and the table stays
    short whatever the schema. A section of one setting joins the row of its nearest enclosing
    section, its key path written from there (``alpha0.1.alpha = 0.1`` in ``learning_sweep``)."""
    skip = tuple(skip)
    grouped: dict[str, list[tuple[str, str]]] = {}
    for path, value in flatten_config(config):
        if any(path == s or path.startswith(s + ".") for s in skip):
            continue
        section, _, key = path.rpartition(".")
        unit = unit_of(path)
        text = latex_escape(value_text(value, max_items=12)) + (f"~{unit}" if unit else "")
        grouped.setdefault(section or "(top level)", []).append((key, text))
    for section in sorted(grouped, key=lambda s: -s.count(".")):  # deepest first: folds nest
        enclosing = [a for a in grouped if a != section and section.startswith(a + ".")]
        if len(grouped[section]) == 1 and enclosing:
            into = max(enclosing, key=len)
            (key, text), = grouped.pop(section)
            grouped[into].append((f"{section[len(into) + 1:]}.{key}", text))
    spec = f"@{{}}{WRAP}p{{0.22\\linewidth}}{WRAP}p{{0.76\\linewidth}}@{{}}"
    dot = r".\allowbreak{}"
    body = [[f"\\texttt{{{latex_escape(section, breakable=True).replace('.', dot)}}}",
             "; ".join(f"\\texttt{{{latex_escape(key, breakable=True)}}} = {text}" for key, text in settings)]
            for section, settings in grouped.items()]
    return latex_longtable(spec, ["Section", "Settings"], body, caption, label)
