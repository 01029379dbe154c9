"""The paper's extension in words: the report's sentences on ``maneuvers/designs.csv`` (every
design's regret against its own set's oracle, and how high it flies). Claims M1-M5 themselves
are worded by the verdict list (:func:`uavmaneuver.report.report_verdicts.verdict_list`), as every
claim is. Plain text (no markup), like :mod:`.design_text`.
"""

import numpy as np

from .formatting import format_number, value_ci_text
from .phrases import join_words

__all__ = ["altitude_sentence", "regret_sentence", "scope_sentence"]

#: The learners whose regret the report gives under both sets, in this order (those the table has).
REGRET_DESIGNS = ("rl", "enhanced_plos", "dqn", "enhanced_dqn")


def _row(designs, maneuver_set, design):
    rows = designs[(designs.set == maneuver_set) & (designs.design == design)]
    if len(rows) != 1:
        raise ValueError(f"maneuvers/designs.csv: expected one row of ({maneuver_set}, {design}), found {len(rows)}")
    return rows.iloc[0]


def scope_sentence(designs, levels_m):
    """'On the headline family's first 16 cities x 8 seeds each, ... at 100, 110 and 120 m.'"""
    first = designs.iloc[0]
    levels = join_words([format_number(h) for h in levels_m])
    return (f"On the headline family's first {int(first.n_cities)} cities, {int(first.n_seeds)} seeds each, every "
            f"design flies the paper's five moves at one altitude (four) and the 27 moves of full at {levels} m, "
            "with the same users, buildings and channel draws in both.")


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
    where = f"; the oracle at {format_number(oracle.mean_altitude_m.iloc[0])} m" if len(oracle) else ""
    return (f"With full the designs fly {format_number(low.mean_altitude_m)} m ({low.design}) to "
            f"{format_number(high.mean_altitude_m)} m ({high.design}) high on average{where}.")
