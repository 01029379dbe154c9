"""The multiverse's robustness table, favourable pick, wording and digest against known answers.

Three choices (two simulation ones, one analysis-only one) and a choice whose pre-registered
reading is the null one; one specification per non-pre-registered reading, four joint ones and one
favourable one on fresh cities. Each claim's verdicts are set by hand, so what the table must say
(which choice flips it, in how many joint readings it holds, its wording) can be read off them.
"""

import io
import math

import pandas as pd
import pytest

from uavmaneuver.analysis.multiverse import (
    DIGEST_COLUMNS,
    Choices,
    compare_robustness,
    pick_favourable,
    robustness_digest,
    robustness_table,
)
from uavmaneuver.report.glance import robustness_cell
from uavmaneuver.report.multiverse_render import robustness_markdown

CHOICES = Choices.parse({"choices": {"a.x": [1, 2, 3], "a.y": ["p", "q"], "pretrain.budget_episodes": [None, 20]},
                         "analysis": {"claims.convergence_tolerance": [0.05, 0.02]}, "joint": {}, "favourable": {}})
BASE = {"a.x": 1, "a.y": "p", "pretrain.budget_episodes": None, "claims.convergence_tolerance": 0.05}
ONE_AT_A_TIME = [{"a.x": 2}, {"a.x": 3}, {"a.y": "q"}, {"pretrain.budget_episodes": 20},
                 {"claims.convergence_tolerance": 0.02}]
JOINT = [{"a.x": 2, "a.y": "q"}, {"a.x": 3, "a.y": "p", "pretrain.budget_episodes": 20},
         {"a.x": 1, "a.y": "q", "claims.convergence_tolerance": 0.02}, {"a.x": 2, "a.y": "p"}]
#: claim -> (pre-registered, one at a time in ONE_AT_A_TIME order, joint in JOINT order, fresh)
VERDICTS = {
    "1": (True, [False, True, True, True, True], [True, True, False, True], True),  # a.x = 2 flips it
    "2": (True, [True] * 5, [True, True, True, False], False),  # no single change flips it; a joint one does
    "3": (False, [False] * 5, [False, True, False, False], False),
    "4": (False, [False, False, False, False, True], [False] * 4, True),  # the analysis choice flips it
    "5": (True, [True] * 5, [True] * 4, True),
    "6": (False, [False] * 5, [False] * 4, False),
}


def specifications():
    rows = []

    def add(design, spec, changes, verdicts):
        for claim, holds in verdicts.items():
            rows.append({"spec_id": spec, "design": design, **{**BASE, **changes}, "claim_id": claim,
                         "holds": holds, "verdict": "holds" if holds else "refuted", "share_of_cities_holding": 0.5})

    add("preregistered", "spec-pre", {}, {c: v[0] for c, v in VERDICTS.items()})
    for i, changes in enumerate(ONE_AT_A_TIME):
        add("one_at_a_time", f"spec-o{i}", changes, {c: v[1][i] for c, v in VERDICTS.items()})
    for i, changes in enumerate(JOINT):
        add("joint", f"spec-j{i}", changes, {c: v[2][i] for c, v in VERDICTS.items()})
    add("favourable_fresh", "spec-j1", JOINT[1], {c: v[3] for c, v in VERDICTS.items()})
    return pd.DataFrame(rows)


@pytest.fixture(scope="module")
def robustness():
    return robustness_table(specifications(), CHOICES).set_index("claim_id")


def test_flipped_by_names_each_choice_one_of_whose_readings_flips_the_verdict(robustness):
    assert robustness.flipped_by.to_dict() == {"1": "a.x", "2": "", "3": "", "4": "claims.convergence_tolerance",
                                               "5": "", "6": ""}


def test_flipped_by_is_read_alike_from_the_csv(robustness):
    buffer = io.StringIO()
    specifications().to_csv(buffer, index=False)
    back = pd.read_csv(io.StringIO(buffer.getvalue()), dtype={"claim_id": str})  # None -> NaN, ints may be floats
    assert robustness_table(back, CHOICES).set_index("claim_id").flipped_by.equals(robustness.flipped_by)


def wilson(k, n, z=1.959963984540054):
    """The Wilson score interval of k successes in n at 95%, from its textbook formula."""
    p, shrink = k / n, 1 + z * z / n
    centre, half = (p + z * z / (2 * n)) / shrink, z / shrink * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (0.0 if k == 0 else centre - half), (1.0 if k == n else centre + half)


def test_joint_counts_are_each_claims_joint_readings_with_a_wilson_interval(robustness):
    expected = {c: sum(v[2]) for c, v in VERDICTS.items()}
    assert robustness.joint_holding.to_dict() == expected and (robustness.joint_total == len(JOINT)).all()
    for claim, k in expected.items():
        low, high = wilson(k, len(JOINT))
        assert (robustness.joint_share_ci_low[claim], robustness.joint_share_ci_high[claim]) == pytest.approx(
            (low, high), abs=1e-12), claim


def test_the_favourable_reading_is_reported_by_its_fresh_cities_verdict(robustness):
    assert (robustness.favourable_spec_id == "spec-j1").all()
    assert robustness.holds_favourable_fresh.to_dict() == {c: v[3] for c, v in VERDICTS.items()}
    assert robustness.holds_preregistered.to_dict() == {c: v[0] for c, v in VERDICTS.items()}


def test_wording_reads_every_verdict_pre_registered_one_at_a_time_and_joint(robustness):
    assert robustness.wording.to_dict() == {
        "1": "depends on `a.x`",
        "2": "depends on combinations of choices",  # every single change keeps it; a joint reading does not
        "3": "depends on combinations of choices",  # fails as registered and one at a time, holds in a joint one
        "4": "depends on `claims.convergence_tolerance`",
        "5": "holds under every reading",
        "6": "fails under every reading",
    }
    text = robustness_markdown(robustness.reset_index())
    assert "- Claim 1 depends on `a.x`." in text and "| 4 | refuted | 0 of 4" in text


def test_the_glance_words_say_a_verdict_depends_on_a_choice_that_flips_it():
    digest = robustness_digest(robustness_table(specifications(), CHOICES))
    # claim 1 as a digest row, but holding in every joint reading: the flip alone makes it depend
    row = digest[digest.claim_id == "1"].assign(joint_holding=4, claim_id="7")
    assert robustness_cell(pd.concat([digest, row]), "7").endswith(" of 4; depends on `a.x`")
    assert robustness_cell(digest, "5") == "4 hold, 0 refuted, 0 not shown of 4; holds under every reading"


def test_the_multiverse_check_compares_every_digest_column():
    expected = robustness_table(specifications(), CHOICES)
    assert compare_robustness(expected.copy(), expected) == ("identical", [])
    for column, value in (("flipped_by", "a.y"), ("joint_holding", 0), ("holds_favourable_fresh", False),
                          ("favourable_spec_id", "spec-j0"), ("holds_preregistered", False), ("joint_refuted", 3),
                          ("joint_not_shown", 2), ("verdict_preregistered", "not shown"),
                          ("verdict_favourable_fresh", "not shown")):
        fresh = expected.copy()
        fresh.loc[fresh.claim_id == "1", column] = value
        status, lines = compare_robustness(fresh, expected)
        assert status == "different" and len(lines) == 1 and lines[0].startswith(f"claim 1: {column} "), column
    assert set(DIGEST_COLUMNS) >= {"flipped_by", "joint_holding", "joint_total", "holds_favourable_fresh"}


# -- the favourable pick --------------------------------------------------------------------------


def joint_rows(spec, holding, shares, ours=()):
    """Joint rows of claims 1-8 (the first `holding` hold, with `shares`), and our claims `ours` holding."""
    ids = [str(i) for i in range(1, 9)]
    rows = [{"spec_id": spec, "design": "joint", "claim_id": c, "holds": i < holding,
             "share_of_cities_holding": shares[i] if i < len(shares) else 0.0} for i, c in enumerate(ids)]
    rows += [{"spec_id": spec, "design": "joint", "claim_id": c, "holds": True, "share_of_cities_holding": 1.0}
             for c in ours]
    return pd.DataFrame(rows)


def test_the_favourable_pick_counts_the_papers_claims_only():
    most = joint_rows("spec-b", 3, [0.2] * 3)
    ours = joint_rows("spec-a", 2, [0.2] * 2, ours=("9", "10", "F1"))  # 5 holding rows, only 2 of the paper's
    assert pick_favourable(pd.concat([ours, most])) == "spec-b"


def test_a_tie_in_claims_goes_to_the_larger_sum_of_shares():
    spread = joint_rows("spec-b", 3, [0.5, 0.5, 0.5])  # sum 1.5, largest 0.5
    peaked = joint_rows("spec-a", 3, [0.9, 0.1, 0.1])  # sum 1.1, largest 0.9
    assert pick_favourable(pd.concat([peaked, spread])) == "spec-b"


def test_a_full_tie_goes_to_the_first_spec_id():
    assert pick_favourable(pd.concat([joint_rows("spec-z", 2, [0.3] * 2), joint_rows("spec-m", 2, [0.3] * 2)])) \
        == "spec-m"


def test_the_markdown_counts_joint_readings_refuted_apart_from_those_not_shown():
    specs = specifications()
    specs.loc[(specs.spec_id == "spec-j0") & (specs.claim_id == "3"), "verdict"] = "not shown"
    table = robustness_table(specs, CHOICES)
    three = table.set_index("claim_id").loc["3"]
    assert (three.joint_holding, three.joint_refuted, three.joint_not_shown) == (1, 2, 1)
    line = next(x for x in robustness_markdown(table).splitlines() if x.startswith("| 3 |"))
    assert line.startswith("| 3 | refuted | 1 of 4 [") and line.endswith("] | 2 of 4 | none | refuted (`spec-j1`) |")
