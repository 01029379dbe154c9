"""The three verdicts: known answers for every kind of claim (threshold, band, several pairs,
conjunction), and the one vocabulary every table and sentence writes them in."""

import math

import numpy as np
import pytest

from uavmaneuver.analysis import verdicts as v


@pytest.mark.parametrize("low, high, expected", [
    (0.1, 0.5, v.HOLDS),  # wholly above 0
    (-0.5, -0.1, v.REFUTED),  # wholly below
    (-0.5, 0.0, v.REFUTED),  # at most 0: "effect > 0" is not where the interval lies
    (0.0, 0.5, v.NOT_SHOWN),  # touches 0 from above: not strictly above
    (-0.2, 0.3, v.NOT_SHOWN),
])
def test_a_claim_above_a_threshold_holds_is_refuted_or_is_not_shown(low, high, expected):
    holds, refuted = v.holds_beyond(low, high, 0.0), v.refuted_beyond(low, high, 0.0)
    assert v.verdict(holds, refuted) == expected


@pytest.mark.parametrize("low, high, expected", [
    (0.2, 0.4, v.HOLDS),  # wholly below 0.5
    (0.5, 0.7, v.REFUTED),  # at least 0.5
    (0.4, 0.5, v.NOT_SHOWN),  # touches 0.5: not strictly below
    (0.4, 0.6, v.NOT_SHOWN),
])
def test_a_claim_below_a_threshold_is_decided_by_the_mirror_rule(low, high, expected):
    holds, refuted = v.holds_beyond(low, high, 0.5, "below"), v.refuted_beyond(low, high, 0.5, "below")
    assert v.verdict(holds, refuted) == expected


@pytest.mark.parametrize("low, high, expected", [
    (2500, 5000, v.HOLDS),
    (2000, 6000, v.HOLDS),  # the band is closed
    (9000, 9700, v.REFUTED),  # wholly above the band
    (100, 1900, v.REFUTED),  # wholly below it
    (5000, 7000, v.NOT_SHOWN),  # overlaps its edge
    (1000, 8000, v.NOT_SHOWN),  # contains the band
    (6000, 6500, v.NOT_SHOWN),  # touches the upper edge: not wholly outside
])
def test_a_band_claim_is_refuted_only_by_an_interval_wholly_outside_it(low, high, expected):
    band = (2000, 6000)
    assert v.verdict(v.inside(low, high, band), v.outside(low, high, band)) == expected


def test_every_is_refuted_by_one_refuted_member_and_holds_only_when_all_hold():
    assert v.every([v.HOLDS, v.HOLDS]) == v.HOLDS
    assert v.every([v.HOLDS, v.REFUTED]) == v.REFUTED
    assert v.every([v.NOT_SHOWN, v.REFUTED]) == v.REFUTED
    assert v.every([v.HOLDS, v.NOT_SHOWN]) == v.NOT_SHOWN
    table = np.array([[v.HOLDS, v.HOLDS, v.NOT_SHOWN], [v.HOLDS, v.REFUTED, v.NOT_SHOWN]])  # (parts, cities)
    assert list(v.every(table, axis=0)) == [v.HOLDS, v.REFUTED, v.NOT_SHOWN]


def test_the_registered_verdict_wins_where_both_tests_pass():
    assert v.verdict(True, True) == v.HOLDS


def test_elementwise_verdicts_keep_their_shape():
    out = v.verdict(np.array([True, False, False]), np.array([False, True, False]))
    assert list(out) == [v.HOLDS, v.REFUTED, v.NOT_SHOWN]


def test_the_deciding_pair_is_the_one_reaching_furthest_to_the_wrong_side():
    mean, low, high = np.array([1.0, 0.5, 2.0]), np.array([0.2, 0.4, -0.1]), np.array([1.8, 0.6, 4.1])
    assert v.deciding(mean, low, high, "above") == 2  # lowest lower bound, not lowest mean (1)
    assert v.deciding(mean, low, high, "below") == 2  # highest upper bound


def test_the_direction_is_the_point_estimate_on_the_claims_side():
    assert list(v.in_direction([0.1, -0.1, 0.0], 0.0)) == [True, False, False]
    assert list(v.in_direction([0.4, 0.6], 0.5, "below")) == [True, False]


def test_one_vocabulary_with_one_empty_case():
    assert [v.word(w) for w in v.VERDICTS] == list(v.VERDICTS)
    assert v.word(None) == v.word(math.nan) == v.word("") == v.word("nan") == v.UNDECIDED
    with pytest.raises(ValueError, match="not a verdict"):
        v.word("does not hold")
    with pytest.raises(ValueError, match="not a verdict"):
        v.word(True)
    assert v.predicate(v.REFUTED) == "is refuted" and v.predicate(v.REFUTED, 3) == "are refuted"
    assert v.counts([v.HOLDS, v.REFUTED, v.REFUTED, None]) == {v.HOLDS: 1, v.REFUTED: 2, v.NOT_SHOWN: 0}


def test_flags_are_parsed_from_what_a_csv_round_trip_leaves():
    assert [v.parse_flag(x) for x in (True, "True", "false", 1, 0.0, None, math.nan, "maybe")] == [
        True, True, False, True, False, None, None, None]


def test_an_unknown_side_is_an_error():
    with pytest.raises(ValueError, match="side must be one of"):
        v.holds_beyond(0, 1, 0, "sideways")


# -- the registered verdicts are kept ----------------------------------------------------------------

REPO = __import__("pathlib").Path(__file__).resolve().parents[1]
#: Flags of the committed tables that the redrawn bootstrap (one interval per quantity, config/README.md)
#: moved: none (the multiverse's joint specifications, of 8 cities, are another matter: the note says).
REDRAWN = set()


@__import__("pytest").mark.parametrize("run", ["paper", "test"])
def test_every_committed_holds_flag_is_the_one_registered_before_the_three_verdicts(run):
    import pandas as pd

    before = pd.read_csv(REPO / "tests" / "data" / "holds_before_three_verdicts.csv")
    before = before[before.run == run].set_index("claim")
    now = pd.read_csv(REPO / "expected" / f"{run}.csv").set_index("claim")
    common = [c for c in before.index if c in now.index]
    # every claim kept its row but the regret rows that repeated claim 10's pairs with the sign flipped
    dropped = [c for c in before.index if c not in now.index]
    assert all(c.startswith("Beyond the paper: static_best does better than enhanced") or
               c == "Beyond the paper: static_best does better than rl." for c in dropped), dropped
    changed = {(run, c) for c in common if str(before.holds[c]) != str(now.holds[c])}
    assert changed == {k for k in REDRAWN if k[0] == run}
    # and every verdict word agrees with its flag: "holds" exactly where the registered rule says so
    assert ((now.verdict == "holds") == now.holds.astype(str).eq("True")).all()
