"""The report's generated wording: verdict phrases, claim macros, compact tables, study findings.

A sentence of the report that states a result takes its verdict words, counts and values from
here, so that the prose cannot say "holds" where the claims table says it does not. Claim ids are
string labels ("5", "5a", ...): every function iterates over the rows a table has, in
:func:`claim_order`, never over a fixed list. Pure functions (tables in, strings out), no
Snakemake; ``workflow/scripts/paper_inputs.py`` calls them.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from uavmaneuver import tables
from uavmaneuver.claims import is_part, series, sort_key, split_id
from uavmaneuver.names import DESIGN_WORDS
from uavmaneuver.study_findings import study_finding  # noqa: F401  (re-exported: the report's studies)
from uavmaneuver.tables import format_number, latex_escape
from uavmaneuver.verdicts import HOLDS, NOT_SHOWN, REFUTED, parse_flag, predicate, word

__all__ = [
    "claim_macros",
    "claim_order",
    "claim_suffix",
    "definitions_table_latex",
    "count_phrase",
    "definition_groups",
    "durations_phrase",
    "join_words",
    "levels_phrase",
    "locations_phrase",
    "macros_to_latex",
    "map_sizes_phrase",
    "params_table_latex",
    "study_finding",
    "verdict_word",
    "agreement_phrase",
    "regret_phrase",
]

#: The claims engine's id helpers, re-exported for the report: sort key (a claim before its parts)
#: and macro suffix ("5a" -> "Va").
claim_order = sort_key
claim_suffix = tables.claim_suffix


def claim_label(claim_id: Any) -> str:
    """How the prose names a claim: "V" for 5, "V(a)" for 5a, "FII" for F2."""
    number, part = split_id(claim_id)
    return series(claim_id) + tables.to_roman(number) + (f"({part})" if part else "")


def _rows(claims: pd.DataFrame) -> pd.DataFrame:
    out = claims.copy()
    out["claim_id"] = out["claim_id"].astype(str)
    if out["claim_id"].duplicated().any():
        raise ValueError("claim_id values must be unique")
    return out.iloc[sorted(range(len(out)), key=lambda i: claim_order(out.claim_id.iloc[i]))].reset_index(drop=True)


def verdict_word(verdict: Any) -> str:
    """A ``verdict`` cell as a sentence's predicate: "holds", "is refuted", "is not shown" (or "is
    undecided" for an empty cell); :func:`uavmaneuver.verdicts.predicate`."""
    return predicate(verdict)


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
        word = "share" if len(group) == 1 else "shares"
        parts.append(f"{int(n)} cities with {seeds_of.get(int(n), '?')} seeds each at built-up {word} {shares}")
    return "; ".join(parts)


def _share_pct(value: Any) -> str:
    return format_number(100 * float(value))


def claim_macros(claims: pd.DataFrame, prefix: str = "", durations: Sequence[int] = ()) -> dict[str, tuple[int, str]]:
    """Macros for every claim row, keyed ``<prefix>Claim<Field><suffix>``, plus the totals.

    Verdict words come from :func:`verdict_word`, counts of cities from :func:`count_phrase`
    and the durations of claims stated across them from :func:`durations_phrase`. A parent row
    ("5") gets ``ClaimParts`` naming each of its part rows ("5a", "5b") with its own verdict.

    Returns
    -------
    dict
        Macro name -> (number of arguments, LaTeX body).
    """
    rows = _rows(claims)
    out: dict[str, tuple[int, str]] = {}
    over_cities = "share_of_cities_holding" in rows.columns

    def define(name: str, body: str, nargs: int = 0) -> None:
        out[prefix + name] = (nargs, body)

    for r in rows.itertuples(index=False):
        s, flag = claim_suffix(r.claim_id), parse_flag(r.holds)
        define(f"ClaimText{s}", latex_escape(r.claim))
        define(f"ClaimMetric{s}", latex_escape(r.metric, breakable=True))
        define(f"ClaimValue{s}", latex_escape(format_number(r.value)))
        define(f"ClaimCIlow{s}", latex_escape(format_number(r.ci_low)))
        define(f"ClaimCIhigh{s}", latex_escape(format_number(r.ci_high)))
        define(f"ClaimNSeeds{s}", latex_escape(format_number(r.n_seeds)))
        define(f"ClaimHolds{s}", verdict_word(r.verdict))
        define(f"ClaimVerdict{s}", word(r.verdict))
        define(f"ClaimIfHolds{s}", "#1" if flag else "#2", nargs=2)
        if over_cities:
            define(f"ClaimCities{s}", count_phrase(r.share_of_cities_holding, r.n_cities))
            define(f"ClaimNCities{s}", format_number(r.n_cities))
            define(f"ClaimShare{s}", _share_pct(r.share_of_cities_holding))
            define(f"ClaimShareLow{s}", _share_pct(r.share_ci_low))
            define(f"ClaimShareHigh{s}", _share_pct(r.share_ci_high))
        holds_at = getattr(r, "holds_at", None)
        if isinstance(holds_at, str) and holds_at:
            define(f"ClaimHoldsAt{s}", durations_phrase(holds_at, durations))
    for parent, part_rows in _parts(rows).items():
        define(f"ClaimParts{claim_suffix(parent)}", _parts_sentence(part_rows, over_cities, durations))
    whole_rows = rows[~rows.claim_id.map(is_part)]  # parts are not claims of their own
    define("NClaims", str(len(whole_rows)))
    for w, name in ((HOLDS, "Hold"), (REFUTED, "Refuted"), (NOT_SHOWN, "NotShown")):
        define(f"NClaims{name}", str(sum(word(v) == w for v in whole_rows.verdict)))
    if "source" in rows.columns:
        paper = rows[rows.source == "paper"]
        whole = whole_rows[whole_rows.source == "paper"]
        define("NPaperClaims", str(len(whole)))
        define("NPaperClaimsHold", str(sum(word(v) == HOLDS for v in whole.verdict)))
        define("PaperClaimsHoldPhrase", verdicts_phrase(whole))
        items = "".join(f"\\claimverdict{{{claim_suffix(c)}}}{{{claim_label(c)}}}" for c in paper.claim_id)
        define("PaperClaimItems", items)
        ours = whole_rows[whole_rows.source != "paper"]
        kinds = ours.kind if "kind" in ours.columns else pd.Series("finding", index=ours.index)
        findings, sanity = ours[kinds != "sanity"], ours[kinds == "sanity"]
        define("NOurClaims", str(len(ours)))
        define("NOurFindings", str(len(findings)))
        define("OurFindingsPhrase", verdicts_phrase(findings, named=False))
        define("NOurSanity", str(len(sanity)))
        define("OurSanityPhrase", verdicts_phrase(sanity, named=False))
    return out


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


def _parts(rows: pd.DataFrame) -> dict[str, list[Any]]:
    parts: dict[str, list[Any]] = {}
    for r in rows.itertuples(index=False):
        number, part = split_id(r.claim_id)
        if part:
            parts.setdefault(str(number), []).append(r)
    return parts


def _parts_sentence(part_rows: list[Any], over_cities: bool, durations: Sequence[int]) -> str:
    sentences = []
    for r in part_rows:
        text = f"Part {claim_label(r.claim_id)}, {latex_escape(_lower_first(r.claim)).rstrip('.')}, {verdict_word(r.verdict)}"
        holds_at = getattr(r, "holds_at", None)
        if parse_flag(r.holds) is not True and isinstance(holds_at, str) and holds_at and holds_at != "none":
            text += f" as stated, but holds {durations_phrase(holds_at, durations)}"
        if over_cities:
            text += f" (by itself on {count_phrase(r.share_of_cities_holding, r.n_cities)} cities)"
        sentences.append(text + ".")
    return " ".join(sentences)


def _lower_first(text: Any) -> str:
    text = str(text)
    return text[:1].lower() + text[1:] if text[:2] != text[:2].upper() else text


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
    if isinstance(value, str):
        return value
    return latex_escape(format_number(value))


# ----------------------------------------------------------------------------- definitions once

def _split_outside_parentheses(text: str) -> list[str]:
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += (ch == "(") - (ch == ")")
        if ch == ";" and depth == 0:
            parts.append(text[start:i].strip())
            start = i + 1
    parts.append(text[start:].strip())
    return [p for p in parts if p]


_CI_HEADS = ("pooled:", "per city:")


def _measure_and_methods(definition: Any) -> tuple[str, tuple[str, ...]]:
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
    for r in _rows(claims).itertuples(index=False):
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


# ----------------------------------------------------------------------------- tables

_WRAP = r">{\raggedright\arraybackslash\hyphenpenalty=10000\exhyphenpenalty=10000}"


def _longtable(spec: str, header: str, caption: str, label: str) -> list[str]:
    return [r"\begingroup\setlength{\tabcolsep}{3pt}", f"\\begin{{longtable}}{{{spec}}}",
            f"\\caption{{{caption}}}\\label{{{label}}}\\\\",
            r"\toprule", header, r"\midrule", r"\endfirsthead",
            r"\toprule", header, r"\midrule", r"\endhead", r"\bottomrule", r"\endlastfoot"]


def _ci(r: Any) -> str:
    return latex_escape(f"[{format_number(r.ci_low)}, {format_number(r.ci_high)}]")


def definitions_table_latex(claims: pd.DataFrame, names: Iterable[str], caption: str, label: str) -> str:
    """Each measure of the claims table and each CI method once: a key per group of rows whose
    measures differ only by the policies they name (:func:`definition_groups`), with the claims
    it defines, then the CI methods. The verdicts themselves are the report's verdict list's."""
    rows = _rows(claims)
    groups, methods, _ = definition_groups(rows, names)
    spec = f"@{{}}l{_WRAP}p{{0.1\\linewidth}}{_WRAP}p{{0.82\\linewidth}}@{{}}"
    out = _longtable(spec, r"Key & Claims & Definition \\", caption, label)
    for i, (ids, measure) in enumerate(groups):
        out.append(f"D{i + 1} & {_id_span(ids, list(rows.claim_id))} & {latex_escape(measure, breakable=True)} \\\\")
    out.append(r"\midrule")
    for m in methods:
        head, rest = m.split(":", 1)
        out.append(f"CI & {latex_escape(head)} & {latex_escape(rest.strip(), breakable=True)} \\\\")
    out += [r"\end{longtable}", r"\endgroup"]
    return "\n".join(out) + "\n"


def params_table_latex(config: Mapping[str, Any], caption: str, label: str, skip: Iterable[str] = ()) -> str:
    """The run's configuration, one row per section: its path and its settings as
    ``key = value unit`` separated by semicolons, so that long key paths wrap and the table stays
    short whatever the schema. A section of one setting joins the row of its nearest enclosing
    section, its key path written from there (``alpha0.1.alpha = 0.1`` in ``learning_sweep``)."""
    skip = tuple(skip)
    grouped: dict[str, list[tuple[str, str]]] = {}
    for path, value in tables.flatten_config(config):
        if any(path == s or path.startswith(s + ".") for s in skip):
            continue
        section, _, key = path.rpartition(".")
        unit = tables.unit_of(path)
        text = tables.value_text(value, max_items=12)
        grouped.setdefault(section or "(top level)", []).append((key, latex_escape(text) + (f"~{unit}" if unit else "")))
    for section in sorted(grouped, key=lambda s: -s.count(".")):  # deepest first: folds nest
        enclosing = [a for a in grouped if a != section and section.startswith(a + ".")]
        if len(grouped[section]) == 1 and enclosing:
            into = max(enclosing, key=len)
            (key, text), = grouped.pop(section)
            grouped[into].append((f"{section[len(into) + 1:]}.{key}", text))
    grouped = {section: [f"\\texttt{{{latex_escape(key, breakable=True)}}} = {text}" for key, text in settings]
               for section, settings in grouped.items()}
    spec = f"@{{}}{_WRAP}p{{0.22\\linewidth}}{_WRAP}p{{0.76\\linewidth}}@{{}}"
    out = _longtable(spec, r"Section & Settings \\", caption, label)
    dot = r".\allowbreak{}"
    for section, settings in grouped.items():
        path = latex_escape(section, breakable=True).replace(".", dot)
        out.append(f"\\texttt{{{path}}} & " + "; ".join(settings) + r" \\")
    out += [r"\end{longtable}", r"\endgroup"]
    return "\n".join(out) + "\n"


# ----------------------------------------------------------------------------- findings

def locations_phrase(locations: pd.DataFrame, labels: Mapping[str, str]) -> str:
    """Where each learner's UAV is at the last slot Fig. 3 shows: its distance to the nearest
    user and how many users it sees in LoS."""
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
    for r in _rows(claims).itertuples(index=False):
        match = pattern.match(str(r.metric))
        if match:
            who = match.group(1)
            parts.append(f"{latex_escape(labels.get(who, who))} {format_number(r.value)} "
                         f"{latex_escape(f'[{format_number(r.ci_low)}, {format_number(r.ci_high)}]')}")
    return join_words(parts)


def agreement_phrase(ensemble: pd.DataFrame, illustrative: pd.DataFrame) -> str:
    """On how many of the paper's claims the illustrative city's verdict equals the ensemble's,
    e.g. "6 of the original's 8 claims (all but II and III)"."""
    a = _rows(ensemble)
    b = _rows(illustrative)
    paper = a[(a.source == "paper") & ~a.claim_id.map(is_part)]
    illus = dict(zip(b.claim_id, b.verdict.map(word)))
    differ = [claim_label(c) for c, v in zip(paper.claim_id, paper.verdict) if c in illus and word(v) != illus[c]]
    text = f"{len(paper) - len(differ)} of the original's {len(paper)} claims"
    return text + (f" (all but {join_words(differ)})" if differ else "")


# ----------------------------------------------------------------------------- every user's rate

def fairness_phrase(table: pd.DataFrame, metric: str, designs: Sequence[str]) -> str:
    """One metric of the fairness table for `designs` (in this order, those it has), e.g.
    "0.3 [0.27, 0.33] for zero-initialised Q-learning and 0.86 [0.83, 0.89] for the fair enhanced learner"."""
    rows = table[(table.metric == metric) & (table.user == -1)].set_index("policy")
    return join_words([f"{latex_escape(format_number(rows.loc[p, 'value']))} {_ci(rows.loc[p])} for "
                       f"{DESIGN_WORDS.get(p, latex_escape(p))}" for p in designs if p in rows.index])


# ----------------------------------------------------------------------------- the multiverse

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


def choices_phrase(keys: Iterable[str]) -> str:
    """The multiverse's choices in words, e.g. "the exploration decay and the LoS Rician factor"."""
    return join_words([CHOICE_WORDS.get(k, f"\\texttt{{{latex_escape(k, breakable=True)}}}") for k in keys])


def _robustness_rows(robustness: pd.DataFrame, claims: pd.DataFrame, paper: bool = True) -> pd.DataFrame:
    """The robustness rows of the original's claims (parts included), or with ``paper=False`` of our
    own whole claims, in claims-table order."""
    rows = _rows(claims)
    rows = rows[rows.source == "paper"] if paper else rows[(rows.source != "paper") & ~rows.claim_id.map(is_part)]
    table = robustness.assign(claim_id=robustness.claim_id.astype(str)).set_index("claim_id")
    return table.loc[[c for c in rows.claim_id if c in table.index]].reset_index()


def _agreeing(text: str, n: int) -> str:
    """`text`, a robustness wording of one claim ("fails under ..."), for `n` claims ("fail under ...")."""
    return text if n == 1 else re.sub(r"^(fail|depend|hold)s\b", r"\1", text)


def _keys_text(flipped: Any) -> str:
    keys = [k for k in str(flipped).split(";") if k and k != "nan"]
    return ", ".join(f"\\texttt{{{latex_escape(k, breakable=True)}}}" for k in keys) if keys else "none"


def robustness_table_latex(robustness: pd.DataFrame, claims: pd.DataFrame, caption: str, label: str) -> str:
    """The multiverse's verdicts of the original's claims: pre-registered verdict, how many joint
    readings it holds in (with the CI of that share), the choices whose single change flips it,
    the favourable reading's verdict on fresh cities and the pre-registered wording."""
    rows = _robustness_rows(robustness, claims)
    spec = (f"@{{}}l l {_WRAP}p{{0.15\\linewidth}}{_WRAP}p{{0.33\\linewidth}} l "
            f"{_WRAP}p{{0.24\\linewidth}}@{{}}")
    header = (r"\# & Pre-reg. & Joint: holds in [95\,\% CI of share] & Flipped by (one at a time) & "
              r"Fresh cities & Robustness \\")
    # a float of one page at most (one row per claim and part), so that it packs with the figures
    out = [r"\begin{table}[tbp]", r"\footnotesize\setlength{\tabcolsep}{3pt}",
           f"\\caption{{{caption}}}\\label{{{label}}}", f"\\begin{{tabular}}{{{spec}}}", r"\toprule", header,
           r"\midrule"]
    for r in rows.itertuples(index=False):
        share = latex_escape(f"[{r.joint_share_ci_low:.2f}, {r.joint_share_ci_high:.2f}]")
        wording = latex_escape(str(r.wording).replace("`", ""), breakable=True)
        out.append(f"{claim_label(r.claim_id)} & {word(r.verdict_preregistered)} & "
                   f"{int(r.joint_holding)} of {int(r.joint_total)} {share} & {_keys_text(r.flipped_by)} & "
                   f"{word(r.verdict_favourable_fresh)} & {wording} \\\\")
    out += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
    return "\n".join(out) + "\n"


def favourable_phrase(specifications: pd.DataFrame, robustness: pd.DataFrame, claims: pd.DataFrame,
                      keys: Sequence[str]) -> str:
    """The favourable reading: where it differs from the pre-registered one, and how many of the
    original's whole claims hold under it in the joint search and on the fresh cities (the honest
    count, free of the search's selection)."""
    from .multiverse import same_reading

    rows = _robustness_rows(robustness, claims)
    whole = [c for c in rows.claim_id if not is_part(c)]
    spec_id = str(rows.favourable_spec_id.iloc[0])
    t = specifications.assign(claim_id=specifications.claim_id.astype(str))
    mine, pre = t[t.spec_id == spec_id], t[t.design == "preregistered"]

    def text(value):
        return "null" if value is None or (isinstance(value, float) and np.isnan(value)) else latex_escape(str(value))

    differs = [f"\\texttt{{{latex_escape(k, breakable=True)}}} = {text(mine[k].iloc[0])} "
               f"(pre-registered {text(pre[k].iloc[0])})"
               for k in keys if not same_reading(mine[k].iloc[0], pre[k].iloc[0])]
    joint, fresh = (mine[(mine.design == d) & mine.claim_id.isin(whole)] for d in ("joint", "favourable_fresh"))
    held = lambda part: sum(word(v) == HOLDS for v in part.verdict)  # noqa: E731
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
