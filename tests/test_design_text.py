"""The report's paragraph across designs (uavmaneuver.report.design_text): the registered wording of
each pair of designs, known answers for each of its three phrasings and at its edges, and the
paragraph read back against the two tables it is generated from."""

import re

import pandas as pd
import pytest

from uavmaneuver.report.design_text import DESIGNS, LEARNER_PAIRS, designs_sentences, improvement_words

#: The learners are named by their names in the tables (as the report's definitions table names them).
RL, PLOS, LOS = "rl", "enhanced_plos", "enhanced_los"


def test_a_pair_whose_interval_lies_above_one_half_is_worded_x_out_earns_y():
    assert improvement_words("enhanced_plos", "rl", 0.51, 0.9) == f"{PLOS} out-earns {RL} in most pairs of runs"


def test_a_pair_whose_interval_lies_below_one_half_is_worded_y_out_earns_x():
    assert improvement_words("rl", "heuristic", 0.1, 0.49) == f"the heuristic out-earns {RL} in most pairs of runs"
    assert improvement_words("heuristic", "enhanced_los", 0.1, 0.49) == f"{LOS} out-earns the heuristic in most pairs of runs"


def test_a_pair_whose_interval_holds_one_half_is_worded_neither():
    assert improvement_words("enhanced_plos", "enhanced_los", 0.3, 0.7) == "neither is shown to out-earn the other"
    # the edges: a bound on 1/2 is not beyond it
    assert improvement_words("enhanced_plos", "enhanced_los", 0.5, 0.8) == "neither is shown to out-earn the other"
    assert improvement_words("enhanced_plos", "enhanced_los", 0.2, 0.5) == "neither is shown to out-earn the other"


def tables(p=None):
    """An IQM and a probability-of-improvement table of 32 cities x 16 seeds: each design's scores
    and P(X > Y) (the reverse rows 1 - P), the intervals 0.05 either side."""
    scores = {"rl": (0.87, 0.76), "enhanced_plos": (1.06, 0.92), "enhanced_los": (1.07, 0.93), "heuristic": (1.0, 0.87),
              "oracle": (1.15, 1.0)}
    iqm = pd.DataFrame([(d, ref, s[i], s[i] - 0.05, s[i] + 0.05, 32, 16) for d, s in scores.items()
                        for i, ref in enumerate(("heuristic", "oracle"))],
                       columns=["design", "reference", "iqm", "ci_low", "ci_high", "n_cities", "n_seeds"])
    p = {("rl", "heuristic"): 0.28, ("enhanced_plos", "heuristic"): 0.67, ("enhanced_los", "heuristic"): 0.52,
         ("enhanced_plos", "rl"): 0.92, ("enhanced_los", "rl"): 0.93, ("enhanced_plos", "enhanced_los"): 0.48,
         **(p or {})}
    rows = [(x, y, v, v - 0.05, v + 0.05) for (x, y), v in p.items()]
    rows += [(y, x, 1 - v, 1 - v - 0.05, 1 - v + 0.05) for (x, y), v in p.items()]
    return iqm, pd.DataFrame(rows, columns=["design_x", "design_y", "p", "ci_low", "ci_high"])


def test_the_paragraph_gives_each_registered_value_with_its_interval_and_wording():
    text = designs_sentences(*tables())
    assert text.startswith("Over the 32 headline cities with 16 seeds each (")
    assert ("the interquartile mean scores against the heuristic and the oracle are 0.87 [0.82, 0.92] and 0.76 "
            "[0.71, 0.81] for rl, 1.06 [1.01, 1.11] and 0.92 [0.87, 0.97] for enhanced_plos and 1.07 [1.02, 1.12] "
            "and 0.93 [0.88, 0.98] for enhanced_los.") in text
    assert "P(rl > heuristic) = 0.28 [0.23, 0.33]: the heuristic out-earns rl in most pairs of runs" in text
    assert "P(enhanced_plos > heuristic) = 0.67 [0.62, 0.72]: enhanced_plos out-earns the heuristic in most" in text
    assert "P(enhanced_los > heuristic) = 0.52 [0.47, 0.57]: neither is shown to out-earn the other" in text
    assert "P(enhanced_plos > rl) = 0.92 [0.87, 0.97]: enhanced_plos out-earns rl in most pairs of runs" in text
    assert "P(enhanced_los > rl) = 0.93 [0.88, 0.98]: enhanced_los out-earns rl in most pairs of runs" in text
    assert "P(enhanced_plos > enhanced_los) = 0.48 [0.43, 0.53]: neither is shown to out-earn the other." in text
    worded = text.count("in most pairs of runs") + text.count("neither is shown to out-earn the other")
    assert worded == len(DESIGNS) + len(LEARNER_PAIRS)  # each registered pair once, no other
    assert text.count(" = ") == len(DESIGNS) + len(LEARNER_PAIRS)


def test_the_paragraph_follows_the_table_where_a_pair_changes_side():
    text = designs_sentences(*tables({("enhanced_plos", "enhanced_los"): 0.2}))
    assert "P(enhanced_plos > enhanced_los) = 0.2 [0.15, 0.25]: enhanced_los out-earns enhanced_plos in most" in text
    with pytest.raises(ValueError, match="design_x.*enhanced_los"):
        iqm, improvement = tables()
        designs_sentences(iqm, improvement[improvement.design_x != "enhanced_los"])
