"""The paper's extension in words: the report's sentences on ``maneuvers/designs.csv`` (every
design's regret against its own set's oracle, and how high it flies). Claims M1-M5 themselves
are worded by the verdict list (:func:`uavmaneuver.report.report_verdicts.verdict_list`), as every
claim is. Plain text (no markup), like :mod:`.design_text`.
"""

import numpy as np

from .formatting import format_number, value_ci_text
from .phrases import join_words

__all__ = ["altitude_sentence", "cities_scope", "regret_sentence", "scope_sentence"]

#: The learners whose regret the report gives under both sets, in this order (those the table has):
#: the two the conjecture compares.
REGRET_DESIGNS = ("rl", "dqn")


def _row(designs, maneuver_set, design):
    rows = designs[(designs.set == maneuver_set) & (designs.design == design)]
    if len(rows) != 1:
        raise ValueError(f"maneuvers/designs.csv: expected one row of ({maneuver_set}, {design}), found {len(rows)}")
    return rows.iloc[0]


def cities_scope(designs):
    """'its 16 cities': what each claim's verdict is over (the study's, which the scope sentence names)."""
    return f"its {int(designs.n_cities.iloc[0])} cities"


def scope_sentence(designs, levels_m):
    """'On the headline family's first 16 cities x 8 seeds each, ... at 100, 110 and 120 m.'"""
    first = designs.iloc[0]
    levels = join_words([format_number(h) for h in levels_m])
    return (f"On the headline family's first {int(first.n_cities)} cities, {int(first.n_seeds)} seeds each, every "
            f"design flies the paper's five moves at one altitude (four) and 27 moves at {levels} m (full), "
            "paired per run.")


def regret_sentence(designs, learners=REGRET_DESIGNS):
    """Each learner's regret against the oracle of its own set (bps/Hz, 95% CI over cities, then
    seeds), four then full: how much of what the larger space allows each design captures."""
    parts = []
    for d in [d for d in learners if (designs.design == d).any()]:
        four, full = _row(designs, "four", d), _row(designs, "full", d)
        parts.append(f"{d} {value_ci_text(four.regret, four.regret_ci_low, four.regret_ci_high)} with four and "
                     f"{value_ci_text(full.regret, full.regret_ci_low, full.regret_ci_high)} with full")
    return f"Against the oracle of its own set, the learners fall short by {join_words(parts)} bps/Hz."


def altitude_sentence(designs):
    """How high the designs fly with full on average (over cities, seeds and slots), lowest to highest."""
    full = designs[(designs.set == "full") & np.isfinite(designs.mean_altitude_m)].sort_values("mean_altitude_m")
    if full.empty:
        return ""
    low, high = full.iloc[0], full.iloc[-1]
    oracle = full[full.design == "oracle"]
    between = len(oracle) and "oracle" not in (low.design, high.design)
    metres = lambda h: format_number(h, 4)  # noqa: E731  (the levels are 10 m apart: 0.1 m shows a climb)
    where = f"; the oracle at {metres(oracle.mean_altitude_m.iloc[0])} m" if between else ""
    return (f"With full the designs fly {metres(low.mean_altitude_m)} m ({low.design}) to "
            f"{metres(high.mean_altitude_m)} m ({high.design}) high on average{where}.")
