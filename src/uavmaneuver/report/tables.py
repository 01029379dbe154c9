"""Render the claims tables (Markdown and LaTeX) and the pieces every rendering shares: LaTeX
escaping, number formatting, claim suffixes, macro names and the config flattened to key paths.

The report's own wording and tables (:mod:`uavmaneuver.report.report_text`) are built from these. The
functions are pure (strings in, strings out) and know nothing of Snakemake.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from decimal import ROUND_HALF_UP, Decimal
from typing import Any

import numpy as np
import pandas as pd

from ..analysis.claims import is_part, series, sort_key, split_id
from ..analysis.verdicts import word

__all__ = [
    "CLAIM_COLUMNS",
    "claim_suffix",
    "claims_to_latex",
    "claims_to_markdown",
    "flatten_config",
    "format_number",
    "latex_escape",
    "macro_name",
    "to_roman",
    "unit_of",
    "value_text",
]

#: Columns every claims table has (``results/<run>/claims/claims.csv`` has more).
CLAIM_COLUMNS = (
    "claim_id", "claim", "metric", "definition",
    "value", "ci_low", "ci_high", "n_seeds", "holds", "verdict",
)
#: The share-of-cities columns of an ensemble's table, in the order the renderings show them:
#: (header, share, low, high).
CITY_SHARES = (("in its direction", "share_of_cities_in_direction", "direction_ci_low", "direction_ci_high"),
               ("holding", "share_of_cities_holding", "share_ci_low", "share_ci_high"),
               ("refuted", "share_of_cities_refuted", "refuted_ci_low", "refuted_ci_high"))

_LATEX_SPECIALS = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
    "|": r"\textbar{}",
}
# Characters pdflatex's utf8 input does not typeset in text mode; claims and
# metric names written by people use them ("alpha ≥ 0.3").
_UNICODE = {
    "α": r"$\alpha$", "β": r"$\beta$", "γ": r"$\gamma$", "δ": r"$\delta$",
    "ε": r"$\epsilon$", "η": r"$\eta$", "θ": r"$\theta$", "λ": r"$\lambda$",
    "μ": r"$\mu$", "ξ": r"$\xi$", "π": r"$\pi$", "ρ": r"$\rho$",
    "σ": r"$\sigma$", "φ": r"$\varphi$", "Δ": r"$\Delta$", "Σ": r"$\Sigma$",
    "≥": r"$\geq$", "≤": r"$\leq$", "≠": r"$\neq$", "≈": r"$\approx$",
    "×": r"$\times$", "±": r"$\pm$", "·": r"$\cdot$", "−": r"$-$",
    "→": r"$\rightarrow$", "∞": r"$\infty$", "°": r"\textdegree{}",
    "…": r"\ldots{}", "√": r"$\surd$",
}
_LATEX_SPECIALS.update(_UNICODE)
_LATEX_RE = re.compile("|".join(re.escape(c) for c in _LATEX_SPECIALS))

# Key-name suffix -> unit, following the project's "units in names" rule.
_UNIT_SUFFIXES = (
    ("_dbm", "dBm"), ("_dbi", "dBi"), ("_db", "dB"), ("_mps", "m/s"),
    ("_m_s", "m/s"), ("_km", "km"), ("_m", "m"), ("_s", "s"), ("_ms", "ms"),
    ("_hz", "Hz"), ("_mhz", "MHz"), ("_ghz", "GHz"), ("_deg", "deg"),
    ("_rad", "rad"), ("_w", "W"), ("_mw", "mW"), ("_bps_hz", "bps/Hz"),
    ("_slots", "slots"),
)

_DIGIT_WORDS = ("Zero", "One", "Two", "Three", "Four",
                "Five", "Six", "Seven", "Eight", "Nine")


def latex_escape(text: Any, breakable: bool = False) -> str:
    """Escape LaTeX special characters so free text typesets verbatim.

    Claim texts and config keys contain ``_``, ``%``, ``&`` and ``#``, each of
    which would break or silently change the document if passed through raw.

    Parameters
    ----------
    text : Any
        Converted with ``str`` first.
    breakable : bool
        Allow line breaks after underscores and slashes, so that long
        identifiers such as metric names wrap inside narrow columns.

    Returns
    -------
    str
        Text safe to place in LaTeX body text or a table cell.
    """
    out = _LATEX_RE.sub(lambda m: _LATEX_SPECIALS[m.group(0)], str(text))
    if breakable:
        out = out.replace(r"\_", r"\_\allowbreak{}").replace("/", r"/\allowbreak{}")
    return out


def to_roman(number: int) -> str:
    """Upper-case Roman numeral of a positive integer.

    TeX control-word names cannot contain digits, so claim 3 becomes the
    suffix ``III`` in ``\\ClaimValueIII``.

    Parameters
    ----------
    number : int
        At least 1.

    Returns
    -------
    str
    """
    number = int(number)
    if number < 1:
        raise ValueError(f"Roman numerals need a positive integer, got {number}")
    out = []
    for value, letters in ((1000, "M"), (900, "CM"), (500, "D"), (400, "CD"),
                           (100, "C"), (90, "XC"), (50, "L"), (40, "XL"),
                           (10, "X"), (9, "IX"), (5, "V"), (4, "IV"), (1, "I")):
        count, number = divmod(number, value)
        out.append(letters * count)
    return "".join(out)


def claim_suffix(claim_id: Any) -> str:
    """Roman numeral of a claim id, with its series and part letters: ``"5"`` -> ``V``, ``"5a"`` -> ``Va``,
    ``"F2"`` -> ``FII``.

    Used in the report's tables and in macro names (``\\ClaimHoldsVa``), which take letters only.

    Parameters
    ----------
    claim_id : str or int
        A claim number with an optional part letter.

    Returns
    -------
    str
    """
    number, part = split_id(claim_id)
    return series(claim_id) + to_roman(number) + part


def macro_name(*parts: Any) -> str:
    """Build a TeX control-word name (letters only) from words and numbers.

    Words are split on non-letters and capitalised; digits are spelled out,
    because ``\\newcommand`` accepts letters only.

    Parameters
    ----------
    *parts : Any
        Pieces such as ``"cfg"``, ``"scenario.uav_height_m"``.

    Returns
    -------
    str
        For example ``CfgScenarioUavHeightM``.
    """
    words = []
    for part in parts:
        for token in re.findall(r"[A-Za-z]+|[0-9]", str(part)):
            if token.isdigit():
                words.append(_DIGIT_WORDS[int(token)])
            else:
                words.append(token[:1].upper() + token[1:])
    name = "".join(words)
    if not name:
        raise ValueError(f"no letters in macro name parts {parts!r}")
    return name


def format_number(value: Any, digits: int = 3) -> str:
    """Format a number for the text with ``digits`` significant figures.

    Integers print in full; floats are rounded to significant figures and never
    use exponent notation between 1e-4 and 1e6, so that the report reads
    ``0.0123`` rather than ``1.23e-02``. Missing values print as ``n/a``.

    Parameters
    ----------
    value : Any
        int, float, numpy scalar, or anything else (printed with ``str``).
    digits : int
        Significant figures for non-integers.

    Returns
    -------
    str
    """
    if value is None:
        return "n/a"
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        x = float(value)
        if math.isnan(x):
            return "n/a"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        if x == 0:
            return "0"
        if x.is_integer() and abs(x) < 1e15:
            return str(int(x))
        magnitude = math.floor(math.log10(abs(x)))
        if -4 <= magnitude < 6:
            decimals = max(digits - 1 - magnitude, 0)
            # Half away from zero on the shortest decimal repr, as a reader expects.
            quantum = Decimal(1).scaleb(-decimals)
            text = f"{Decimal(repr(x)).quantize(quantum, rounding=ROUND_HALF_UP):f}"
            return text.rstrip("0").rstrip(".") if "." in text else text
        return f"{x:.{digits - 1}e}"
    return str(value)


def _sorted_claims(df: pd.DataFrame) -> pd.DataFrame:
    missing = [c for c in CLAIM_COLUMNS if c not in df.columns]
    if missing:
        raise ValueError(f"claims table lacks columns {missing}")
    out = df.copy()
    out["claim_id"] = out["claim_id"].astype(str)
    if out["claim_id"].duplicated().any():
        raise ValueError("claim_id values must be unique")
    return out.sort_values("claim_id", key=lambda ids: ids.map(sort_key), kind="stable").reset_index(drop=True)


def _ci_text(low: Any, high: Any) -> str:
    return f"[{format_number(low)}, {format_number(high)}]"


def _pools_cities(df: pd.DataFrame) -> bool:
    """True for a table over a city ensemble, which also shows the share of cities holding."""
    return "share_of_cities_holding" in df.columns


def _share_cells(r: Any) -> list[str]:
    """A row's shares of cities, each "0.34 [0.2, 0.52]", in :data:`CITY_SHARES` order."""
    return [f"{format_number(getattr(r, share))} {_ci_text(getattr(r, low), getattr(r, high))}"
            for _, share, low, high in CITY_SHARES]


def _city_counts(r: Any) -> str:
    """A row's cities as counts, "22 / 11 / 3 of 32" (in its direction / holding / refuted)."""
    n = int(r.n_cities)
    counts = " / ".join(str(int(round(float(getattr(r, share)) * n))) for _, share, _, _ in CITY_SHARES)
    return f"{counts} of {n}"


def _censored(r: Any) -> str:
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

    def cell(text: Any) -> str:
        return str(text).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")

    kinds, censored = "kind" in rows.columns, "censored_share" in rows.columns
    head = ["id", "claim", "metric", "value", "95% CI", "seeds", "verdict"] + (["kind"] if kinds else [])
    head += ["censored"] if censored else []
    head += [f"cities {h} (95% CI)" for h, *_ in CITY_SHARES] if cities else []
    lines = ["| " + " | ".join(head) + " |",
             "|---:|---|---|---:|---|---:|---|" + "---|" * (len(head) - 7)]
    for r in rows.itertuples(index=False):
        cells = [r.claim_id, cell(r.claim), cell(r.metric), format_number(r.value), _ci_text(r.ci_low, r.ci_high),
                 format_number(r.n_seeds), word(r.verdict)] + ([r.kind] if kinds else [])
        cells += [_censored(r)] if censored else []
        cells += [f"{c} of {format_number(r.n_cities)}" for c in _share_cells(r)] if cities else []
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    return "\n".join(lines) + "\n"


def claims_to_latex(df: pd.DataFrame, caption: str | None = None,
                    label: str | None = None, ci_level_pct: Any = 95) -> str:
    """Render the claims as a booktabs ``longtable`` for the report.

    A ``longtable`` rather than a floating ``tabular`` so that a growing list
    of claims (regret rows are appended after the paper's own) breaks across
    pages instead of running off one. Wrapping text columns are ragged-right
    and unhyphenated, which keeps each claim searchable in the PDF text.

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
    wrap = r">{\raggedright\arraybackslash\hyphenpenalty=10000\exhyphenpenalty=10000}"
    claim_w, metric_w = ("0.24", "0.20") if cities else ("0.30", "0.26")
    spec = (f"@{{}}r{wrap}p{{{claim_w}\\linewidth}}{wrap}p{{{metric_w}\\linewidth}}"
            f"r{wrap}p{{0.12\\linewidth}}r{wrap}p{{0.08\\linewidth}}"
            + (f"{wrap}p{{0.10\\linewidth}}" if cities else "") + "@{}")
    header = (f"\\# & Claim & Metric & Value & {latex_escape(format_number(ci_level_pct))}\\,\\% CI"
              r" & $n$ & Verdict" + (r" & Cities: its way / holding / refuted" if cities else "") + r" \\")
    out = [r"\begingroup\setlength{\tabcolsep}{4pt}",
           f"\\begin{{longtable}}{{{spec}}}", *_caption_lines(caption, label)]
    out += [r"\toprule", header, r"\midrule", r"\endfirsthead",
            r"\toprule", header, r"\midrule", r"\endhead",
            r"\bottomrule", r"\endlastfoot"]
    for i, r in enumerate(rows.itertuples(index=False)):
        metric = latex_escape(r.metric, breakable=True)
        definition = str(r.definition).strip() if pd.notna(r.definition) else ""
        if definition:
            metric += r" \newline{\footnotesize " + latex_escape(definition, breakable=True) + "}"
        out.append(
            f"{claim_suffix(r.claim_id)} & {latex_escape(r.claim)} & {metric} & "
            f"{latex_escape(format_number(r.value))} & "
            f"{latex_escape(_ci_text(r.ci_low, r.ci_high))} & "
            f"{latex_escape(format_number(r.n_seeds))} & {word(r.verdict)}"
            + (f" & {latex_escape(_city_counts(r))}" if cities else "") + " \\\\"
        )
        if i < len(rows) - 1:
            out.append(r"\addlinespace")
    out += [r"\end{longtable}", r"\endgroup"]
    return "\n".join(out) + "\n"


def flatten_config(config: Mapping[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    """Flatten a nested config into ``(dotted.key.path, value)`` pairs.

    Lists of dictionaries (for example building boxes) become one summary
    value, so the table stays one screen per section whatever the schema.

    Parameters
    ----------
    config : Mapping
        Nested dicts of scalars and lists.
    prefix : str
        Path of ``config`` itself; empty at the top.

    Returns
    -------
    list of (str, Any)
        In the mapping's own order (YAML order), depth first.
    """
    pairs: list[tuple[str, Any]] = []
    for key, value in config.items():
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping):
            if value:
                pairs.extend(flatten_config(value, path))
            else:
                pairs.append((path, "{}"))
        else:
            pairs.append((path, value))
    return pairs


def unit_of(path: str) -> str:
    leaf = path.rsplit(".", 1)[-1].lower()
    for suffix, unit in _UNIT_SUFFIXES:
        if leaf.endswith(suffix) and len(leaf) > len(suffix):
            return unit
    return ""


def value_text(value: Any, max_items: int = 6, max_chars: int = 48) -> str:
    if isinstance(value, str):
        return value if len(value) <= max_chars else value[: max_chars - 3] + "..."
    if isinstance(value, (list, tuple)):
        if any(isinstance(v, (Mapping, list, tuple)) for v in value):
            return f"({len(value)} entries)"
        shown = ", ".join(format_number(v, 4) for v in value[:max_items])
        more = f", ... ({len(value)} items)" if len(value) > max_items else ""
        return f"[{shown}{more}]"
    if value is None:
        return "null"
    return format_number(value, 4)


def _caption_lines(caption: str | None, label: str | None) -> list[str]:
    if caption is None:
        return []
    return [f"\\caption{{{caption}}}" + (f"\\label{{{label}}}" if label else "") + r"\\"]
