"""The report's verdicts, each stated once: one item per claim, with everything the tables say of it.

An item gives the claim's verdict over the headline ensemble with its effect and interval, the
cities in its direction, holding and refuted, its censoring (convergence claims), its verdict on
the illustrative city, on the regime map's levels and in the multiverse, and, for a claim that
is refuted or not shown, why (:mod:`uavmaneuver.report.why`). Every other part of the report refers to
these items rather than restating a verdict. LaTeX out, tables in; no Snakemake.
"""


from ..analysis.claims import PARTS, is_part, parent
from ..analysis.verdicts import HOLDS, REFUTED, predicate, word
from .claim_labels import claim_label
from .formatting import format_number, value_ci_text
from .phrases import durations_phrase, join_words, lower_first
from .render import latex_escape


def _ci(r):
    return latex_escape(value_ci_text(r.value, r.ci_low, r.ci_high))


def _count(share, n):
    return int(round(float(share) * int(n)))


def cities_sentence(r):
    """ "City by city, 16 of 32 point its way; it holds in 11 and is refuted in 13." """
    n = int(r.n_cities)
    return (f"City by city, {_count(r.share_of_cities_in_direction, n)} of {n} point its way; it holds in "
            f"{_count(r.share_of_cities_holding, n)} and is refuted in {_count(r.share_of_cities_refuted, n)}.")


def map_sentence(regime, claim_id):
    """Where on the regime map the claim holds and where it is refuted, the levels grouped by their
    number of cities: "is refuted at built-up shares 0.1, 0.2 (6 cities each) and 0.5 (32 cities)"."""
    rows = regime[regime.claim_id.astype(str) == str(claim_id)].sort_values("built_share")
    parts = []
    for w in (HOLDS, REFUTED):
        at = rows[rows.verdict.map(word) == w]
        if len(at):
            by_n = {}
            for a, n in zip(at.built_share, at.n_cities):
                by_n.setdefault(int(n), []).append(f"{a:g}")
            levels = join_words([f"{', '.join(shares)} ({n} {'cities each' if len(shares) > 1 else 'cities'})"
                                 for n, shares in by_n.items()])
            parts.append(f"{predicate(w)} at built-up share{'s' if len(at) > 1 else ''} {levels}")
    rest = len(rows) - sum(rows.verdict.map(word).isin([HOLDS, REFUTED]))
    text = "; ".join(parts) if parts else "is neither shown nor refuted at any built-up share"
    if parts and rest:
        text += f", and is not shown at the other {rest}"
    return f"On the regime map it {text}."


def multiverse_sentence(robustness, claim_id):
    """In how many joint readings it holds and is refuted, and the pre-registered wording."""
    row = robustness[robustness.claim_id.astype(str) == str(claim_id)]
    if row.empty:
        return ""
    r = row.iloc[0]
    wording = latex_escape(str(r.wording).replace("`", ""), breakable=True)
    return (f"Of the multiverse's {int(r.joint_total)} joint readings it holds in {int(r.joint_holding)}, is refuted "
            f"in {int(r.joint_refuted)} and not shown in {int(r.joint_not_shown)} ({wording}).")


def claim_item(r, parts=(), illustrative=None, regime=None, robustness=None, why=None, durations=(),
               scope="the headline cities"):
    """One ``\\item`` of the verdict list, for claims-table row `r` and its part rows; `scope` names
    the cities it was decided on."""
    why = why or {}
    text = [f"\\item[Claim~{claim_label(r.claim_id)}.] \\emph{{{latex_escape(r.claim)}}} It "
            f"\\textbf{{{predicate(r.verdict)}}} over {scope}: the {latex_escape(r.metric, breakable=True)} "
            f"is {_ci(r)}.", cities_sentence(r)]
    censored = getattr(r, "censored_share", float("nan"))
    if censored == censored and censored is not None:
        text.append(f"Its convergence slot is censored in {latex_escape(format_number(100 * censored, 2))}\\,\\% "
                    "of the cities.")
    for p in parts:
        at = p.holds_at if isinstance(p.holds_at, str) and p.holds_at else ""
        said = f"Part~{claim_label(p.claim_id)}, {latex_escape(lower_first(p.claim)).rstrip('.')}, "
        said += f"{predicate(p.verdict)} ({_ci(p)})"
        if at and word(p.verdict) != HOLDS:
            said += f"; one duration at a time its comparison holds {durations_phrase(at, durations)}"
        text.append(said + ".")
        if str(p.claim_id) in why:
            text.append(latex_escape(why[str(p.claim_id)]))
    if illustrative is not None and str(r.claim_id) in set(illustrative.claim_id.astype(str)):
        local = illustrative[illustrative.claim_id.astype(str) == str(r.claim_id)].iloc[0]
        text.append(f"On the illustrative city alone it {predicate(local.verdict)} ({_ci(local)}).")
    if regime is not None and str(r.claim_id) in set(regime.claim_id.astype(str)):
        text.append(map_sentence(regime, r.claim_id))
    if robustness is not None:
        text.append(multiverse_sentence(robustness, r.claim_id))
    if str(r.claim_id) in why and not parts:
        text.append("Why: " + latex_escape(why[str(r.claim_id)]))
    return " ".join(t for t in text if t)


def verdict_list(claims, source="paper", kinds=None, **context):
    """The description list of the claims of `source` (and, for ours, of `kinds`), parts inside
    their claim's item; `context` as :func:`claim_item` (``illustrative``, ``regime``,
    ``robustness``, ``why``, ``durations``, ``scope``)."""
    rows = claims.assign(claim_id=claims.claim_id.astype(str))
    rows = rows[rows.source == source]
    if kinds is not None:
        rows = rows[rows.kind.isin(kinds)]
    whole = rows[~rows.claim_id.map(is_part)]
    items = []
    for r in whole.itertuples(index=False):
        parts = list(rows[rows.claim_id.map(parent) == r.claim_id].itertuples(index=False)) if r.claim_id in PARTS else []
        items.append(claim_item(r, [p for p in parts if p.claim_id != r.claim_id], **context))
    return "\\begin{description}\\setlength{\\itemsep}{0pt}\n" + "\n".join(items) + "\n\\end{description}\n"


def verdict_paragraph(claims, scope):
    """Claims without parts in one paragraph (where a list would not fit the report's pages), each
    as the verdict list words it: its text, its verdict in bold, its metric and value with the CI,
    and in how many cities it holds and is refuted. `scope` names the cities ("its 16 cities")."""
    sentences = []
    for r in claims.assign(claim_id=claims.claim_id.astype(str)).itertuples(index=False):
        n = int(r.n_cities)
        sentences.append(
            f"Claim~{claim_label(r.claim_id)}{' (a sanity check)' if r.kind == 'sanity' else ''}, "
            f"\\emph{{{latex_escape(lower_first(r.claim)).rstrip('.')}}}, "
            f"\\textbf{{{predicate(r.verdict)}}} over {scope}: the {latex_escape(r.metric, breakable=True)} is "
            f"{_ci(r)} (it holds in {_count(r.share_of_cities_holding, n)} of {n} cities and is refuted in "
            f"{_count(r.share_of_cities_refuted, n)}).")
    return " ".join(sentences) + "\n"


def sanity_sentence(claims):
    """Our sanity checks in one sentence: how many, and how many hold (they are true by construction)."""
    rows = claims[(claims.source != "paper") & (claims.kind == "sanity")]
    held = sum(word(v) == HOLDS for v in rows.verdict)
    labels = join_words([claim_label(c) for c in rows.claim_id.astype(str)])
    return (f"Our {len(rows)} sanity checks (claims {labels}: the clairvoyant oracle beats every design, which holds "
            f"by construction in expectation) are not findings; {held} of them hold over the headline cities.")



def limits_sentence(robustness):
    """Every choice whose single change flips a claim's registered verdict, in words: "how slow
    the users walk flips claims II, III, VI(a) and VII; the LoS Rician factor flips claim VII"."""
    from .multiverse_text import choices_phrase
    from .why import limits

    flips = limits(robustness)
    if not flips:
        return "no single change of reading flips any claim's verdict"
    return "; ".join(f"{choices_phrase([key])} flips {'claim' if len(ids) == 1 else 'claims'} "
                     f"{join_words([claim_label(c) for c in ids])}" for key, ids in flips.items())


def verdict_inputs(claims, pairs, survival, censoring, illustrative, regime, robustness, durations, exploration,
                   decline=None):
    """(paper's verdict list, our findings' list, macros): the report's verdicts, each stated once,
    with why each refuted or not-shown claim comes out so, from the tables."""
    from .why import mechanisms

    because = mechanisms(claims, pairs, survival, censoring, durations, exploration, decline)
    context = dict(illustrative=illustrative, regime=regime, robustness=robustness, why=because, durations=durations)
    macros = {"SanityPhrase": latex_escape(sanity_sentence(claims))}
    if robustness is not None:
        macros["LimitsPhrase"] = limits_sentence(robustness)
    return (verdict_list(claims, "paper", **context), verdict_list(claims, "ours", ["finding"], **context), macros)
