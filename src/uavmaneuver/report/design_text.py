"""Every design against every other, in words: the report's paragraph on the interquartile means
and the probabilities of improvement over the headline cities, read from
``aggregates/interquartile_mean.csv`` and ``aggregates/probability_of_improvement.csv``.

What it says and how a pair is worded were registered before the first run
(docs/preregistration.md, registration 6): for each of rl, enhanced_plos and enhanced_los its IQM
score against the heuristic and the oracle and P(design > heuristic), then three pairs of
learners; a pair is worded by where its interval lies against 1/2 (:func:`improvement_words`).
Plain text (no markup), like :mod:`.decline_text`.
"""

from ..names import DESIGN_WORDS, LEARNERS
from .formatting import value_ci_text
from .phrases import join_words

__all__ = ["DESIGNS", "LEARNER_PAIRS", "designs_sentences", "improvement_words"]

#: The designs whose scores the paragraph gives, each with P(design > heuristic), in this order.
DESIGNS = ("rl", "enhanced_plos", "enhanced_los")
#: The pairs of learners (X, Y) whose P(X > Y) it gives, in this order.
LEARNER_PAIRS = (("enhanced_plos", "rl"), ("enhanced_los", "rl"), ("enhanced_plos", "enhanced_los"))
#: The interval of P(X > Y) is compared with this: X out-earns Y in more than half of the pairs of runs.
EVEN = 0.5


def _words(design):
    """How the paragraph names a design: a learner by its name in the tables (as the report's
    definitions table does: the paragraph has to fit the report's pages), another design by its
    words (:data:`~uavmaneuver.names.DESIGN_WORDS`: "the heuristic")."""
    return design if design in LEARNERS else DESIGN_WORDS.get(design, design)


def improvement_words(x, y, low, high):
    """The registered wording of P(X > Y) with interval [low, high]: "X out-earns Y in most pairs
    of runs" when ``low > 0.5``, "Y out-earns X in most pairs of runs" when ``high < 0.5``, else
    "neither is shown to out-earn the other" (designs named as :func:`_words` names them)."""
    if low > EVEN:
        return f"{_words(x)} out-earns {_words(y)} in most pairs of runs"
    if high < EVEN:
        return f"{_words(y)} out-earns {_words(x)} in most pairs of runs"
    return "neither is shown to out-earn the other"


def _row(table, **where):
    rows = table
    for column, value in where.items():
        rows = rows[rows[column] == value]
    if len(rows) != 1:
        raise ValueError(f"expected one row of {where} in the table, found {len(rows)}")
    return rows.iloc[0]


def _pair(improvement, x, y):
    """'P(x > y) = p [low, high]: <its wording>', the designs inside P named as the tables name them."""
    r = _row(improvement, design_x=x, design_y=y)
    return f"P({x} > {y}) = {value_ci_text(r.p, r.ci_low, r.ci_high)}: {improvement_words(x, y, r.ci_low, r.ci_high)}"


def designs_sentences(iqm, improvement, designs=DESIGNS, pairs=LEARNER_PAIRS):
    """The report's paragraph across designs: its scope, each of `designs`' interquartile mean
    score against the heuristic and the oracle, then P(design > heuristic) for each of them and
    each pair of `pairs`, every value with its 95% interval and every P with its wording.

    Parameters
    ----------
    iqm : DataFrame, ``aggregates/interquartile_mean.csv``
        ``design, reference, iqm, ci_low, ci_high, n_cities, n_seeds``.
    improvement : DataFrame, ``aggregates/probability_of_improvement.csv``
        ``design_x, design_y, p, ci_low, ci_high``.
    designs : sequence of str
    pairs : sequence of (str, str)

    Returns
    -------
    str
    """
    first = iqm.iloc[0]
    scores = []
    for d in designs:
        heuristic, oracle = _row(iqm, design=d, reference="heuristic"), _row(iqm, design=d, reference="oracle")
        scores.append(f"{value_ci_text(heuristic.iqm, heuristic.ci_low, heuristic.ci_high)} and "
                      f"{value_ci_text(oracle.iqm, oracle.ci_low, oracle.ci_high)} for {d}")
    pairs = [(d, "heuristic") for d in designs] + list(pairs)
    return (f"Over the {int(first.n_cities)} headline cities with {int(first.n_seeds)} seeds each (score: a run's "
            "throughput over the reference's in the same run; P(X > Y): the chance that a run of X out-earns one of "
            "Y in its city, ties half, averaged over cities; 95% intervals), the interquartile mean scores against the heuristic and the oracle are "
            f"{join_words(scores)}. {'; '.join(_pair(improvement, x, y) for x, y in pairs)}.")
