"""The one table renderer and the one LaTeX escaper of the package.

Every Markdown and LaTeX table the project writes (the claims tables, the report's definitions,
setup and robustness tables, the multiverse's tables, the README's glance) is laid out here, so
that a table's syntax, its cell escaping and its rules are written once. Pandas' own renderers
are not used because the tables must keep the exact bytes the pipeline has always written
(``Styler.to_latex`` spaces and rules its output differently). Pure functions, strings in and
strings out.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from typing import Any

__all__ = ["LATEX_SPECIALS", "WRAP", "latex_escape", "latex_longtable", "latex_tabular", "markdown_escape",
           "markdown_table"]

#: Every character LaTeX treats specially in text mode, and what it becomes.
LATEX_SPECIALS = {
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
#: Characters pdflatex's utf8 input does not typeset in text mode; claims and metric names written
#: by people use them ("alpha ≥ 0.3").
UNICODE_SPECIALS = {
    "α": r"$\alpha$", "β": r"$\beta$", "γ": r"$\gamma$", "δ": r"$\delta$",
    "ε": r"$\epsilon$", "η": r"$\eta$", "θ": r"$\theta$", "λ": r"$\lambda$",
    "μ": r"$\mu$", "ξ": r"$\xi$", "π": r"$\pi$", "ρ": r"$\rho$",
    "σ": r"$\sigma$", "φ": r"$\varphi$", "Δ": r"$\Delta$", "Σ": r"$\Sigma$",
    "≥": r"$\geq$", "≤": r"$\leq$", "≠": r"$\neq$", "≈": r"$\approx$",
    "×": r"$\times$", "±": r"$\pm$", "·": r"$\cdot$", "−": r"$-$",
    "→": r"$\rightarrow$", "∞": r"$\infty$", "°": r"\textdegree{}",
    "…": r"\ldots{}", "√": r"$\surd$",
}
#: The column-type prefix of a wrapping text column: ragged right, never hyphenated, so that each
#: word of a cell stays searchable in the PDF's text.
WRAP = r">{\raggedright\arraybackslash\hyphenpenalty=10000\exhyphenpenalty=10000}"

_ESCAPES = {**LATEX_SPECIALS, **UNICODE_SPECIALS}
_LATEX_RE = re.compile("|".join(re.escape(c) for c in _ESCAPES))


def latex_escape(text: Any, breakable: bool = False) -> str:
    """Escape LaTeX special characters so free text typesets verbatim.

    Claim texts and config keys contain ``_``, ``%``, ``&`` and ``#``, each of which would break
    or silently change the document if passed through raw. One pass over the text, so an escape
    is never escaped again.

    Parameters
    ----------
    text : Any
        Converted with ``str`` first.
    breakable : bool
        Allow line breaks after underscores and slashes, so that long identifiers such as metric
        names wrap inside narrow columns.

    Returns
    -------
    str
        Text safe to place in LaTeX body text or a table cell.
    """
    out = _LATEX_RE.sub(lambda m: _ESCAPES[m.group(0)], str(text))
    if breakable:
        out = out.replace(r"\_", r"\_\allowbreak{}").replace("/", r"/\allowbreak{}")
    return out


def markdown_escape(text: Any) -> str:
    """A Markdown table cell: backslashes and pipes escaped and newlines flattened, so that free
    text (a claim, a metric) can neither split a row nor end it."""
    return str(text).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def markdown_table(header: Sequence[Any], rows: Iterable[Sequence[Any]], align: str | None = None) -> list[str]:
    """A GitHub-flavoured Markdown table as lines (no trailing newline).

    Parameters
    ----------
    header : sequence
        Column titles.
    rows : iterable of sequences
        Cells, each converted with ``str`` and :func:`markdown_escape`; as many as ``header``.
    align : str, optional
        One letter per column, ``"r"`` (right) or ``"l"`` (left, the default for every column).

    Returns
    -------
    list of str
        Header, separator and one line per row.
    """
    align = align or "l" * len(header)
    if len(align) != len(header) or set(align) - {"l", "r"}:
        raise ValueError(f"align needs one of 'l', 'r' per column ({len(header)}), got {align!r}")

    def line(cells):
        """One row, every cell escaped; a row of the wrong width is an error, not a shifted column."""
        cells = [markdown_escape(c) for c in cells]
        if len(cells) != len(header):
            raise ValueError(f"a row has {len(cells)} cells, the header {len(header)}: {cells}")
        return "| " + " | ".join(cells) + " |"

    separator = "|" + "|".join("---:" if a == "r" else "---" for a in align) + "|"
    return [line(header), separator, *(line(r) for r in rows)]


def _latex_rows(rows: Iterable[Sequence[Any] | str]) -> list[str]:
    """Body lines: a sequence of cells becomes ``a & b \\\\``; a string (a rule such as
    ``\\midrule`` or ``\\addlinespace``) is written as it is. Cells are not escaped here: a cell
    is LaTeX already (callers escape their free text with :func:`latex_escape`)."""
    return [r if isinstance(r, str) else " & ".join(str(c) for c in r) + r" \\" for r in rows]


def latex_longtable(spec: str, header: Sequence[str], rows: Iterable[Sequence[Any] | str],
                    caption: str | None = None, label: str | None = None, colsep_pt: int = 3) -> str:
    """A booktabs ``longtable`` whose header repeats on every page, in a group that sets the column
    separation.

    A ``longtable`` rather than a floating ``tabular`` so that a growing list of rows breaks
    across pages instead of running off one.

    Parameters
    ----------
    spec : str
        The column specification, e.g. ``"@{}lp{0.5\\linewidth}@{}"``.
    header : sequence of str
        Column titles (LaTeX).
    rows : iterable
        Rows of LaTeX cells, or rule lines (see :func:`_latex_rows`).
    caption : str, optional
        Caption text (LaTeX, inserted as is); no caption line without it.
    label : str, optional
        ``\\label`` key, written after the caption.
    colsep_pt : int
        ``\\tabcolsep`` in points.

    Returns
    -------
    str
        The environment, newline-terminated; needs ``booktabs``, ``longtable`` and ``array``.
    """
    head = " & ".join(header) + r" \\"
    out = [f"\\begingroup\\setlength{{\\tabcolsep}}{{{colsep_pt}pt}}", f"\\begin{{longtable}}{{{spec}}}"]
    if caption is not None:
        out.append(f"\\caption{{{caption}}}" + (f"\\label{{{label}}}" if label else "") + r"\\")
    out += [r"\toprule", head, r"\midrule", r"\endfirsthead",
            r"\toprule", head, r"\midrule", r"\endhead", r"\bottomrule", r"\endlastfoot"]
    out += _latex_rows(rows)
    out += [r"\end{longtable}", r"\endgroup"]
    return "\n".join(out) + "\n"


def latex_tabular(spec: str, header: Sequence[str], rows: Iterable[Sequence[Any] | str]) -> str:
    """A booktabs ``tabular`` (one page, no float): spec, header and rows as :func:`latex_longtable`.

    Returns
    -------
    str
        The environment, newline-terminated.
    """
    out = [f"\\begin{{tabular}}{{{spec}}}", r"\toprule", " & ".join(header) + r" \\", r"\midrule"]
    out += _latex_rows(rows)
    out += [r"\bottomrule", r"\end{tabular}"]
    return "\n".join(out) + "\n"


def latex_float(spec: str, header: Sequence[str], rows: Iterable[Sequence[Any] | str], caption: str,
                label: str | None = None, colsep_pt: int = 3) -> str:
    """A :func:`latex_tabular` in a ``table`` float in footnote size, with its caption: for a table
    known to fit one page (one row per claim), which then packs with the figures around it where a
    ``longtable`` would start a new page.

    Returns
    -------
    str
        The environment, newline-terminated.
    """
    head = [r"\begin{table}[tbp]", f"\\footnotesize\\setlength{{\\tabcolsep}}{{{colsep_pt}pt}}",
            f"\\caption{{{caption}}}" + (f"\\label{{{label}}}" if label else "")]
    return "\n".join(head) + "\n" + latex_tabular(spec, header, rows) + "\\end{table}\n"

