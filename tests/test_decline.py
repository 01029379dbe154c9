"""The late decline: peak, slot, final level and decline against known answers, the decline beyond
the oracle's, the held-out slots, the verdict rule, the registered mechanism test and its words."""

import numpy as np
import pandas as pd
import pytest

from uavmaneuver.analysis.decline import (
    COLUMNS,
    MECHANISM_COLUMNS,
    PREDICTION_COLUMNS,
    city_subset,
    decline_table,
    drops,
    heldout_points,
    mechanism_tables,
    peak_point,
)
from uavmaneuver.report.decline_text import decline_sentences

BLOCK = 10  # slots per block
WINDOW, FINAL = 2 * BLOCK, 3 * BLOCK  # moving average over 2 blocks, final window 3 blocks
#: A tent: the partial first point (20) is no peak; the full-window moving average is
#: [20, 10, 1, 3, 6, 11, 12, 8, 5.5, 5, 5], so the peak is 12 at point 6 (slot 69), the final level 5.
TENT = np.array([20, 0, 2, 4, 8, 14, 10, 6, 5, 5, 5], dtype=float)


def batch(curves, n_seeds=3):
    """Summaries of `curves` {policy: (B, P) or (P,)}: every seed of a city the same curve, city c
    shifted by c bps/Hz (so cities differ in level, not in shape)."""
    out = {}
    for policy, curve in curves.items():
        curve = np.atleast_2d(np.asarray(curve, dtype=float))
        cities = np.arange(4)[:, None] if curve.shape[0] == 1 else np.zeros((curve.shape[0], 1))
        per_city = np.broadcast_to(curve, (max(4, curve.shape[0]), curve.shape[1])) + cities
        out[f"blocks__{policy}"] = np.repeat(per_city[:, None, :], n_seeds, axis=1)  # (B, S, P)
    out["cities"] = np.arange(len(next(iter(out.values()))))
    return out


def table(summaries, policies, rng_seed=0):
    return decline_table(summaries, policies, WINDOW, FINAL, BLOCK, 200, np.random.default_rng(rng_seed)).set_index(
        "policy")


def test_a_curve_with_a_known_peak_slot_and_final_level():
    t = table(batch({"tent": TENT, "oracle": np.ones(11)}), ["tent", "oracle"])
    assert list(t.reset_index().columns) == list(COLUMNS)
    r = t.loc["tent"]
    assert r.peak_slot == 69  # the last slot of block 6, not the partial first point
    assert r.peak_bps_hz == pytest.approx(12 + 1.5) and r.final_bps_hz == pytest.approx(5 + 1.5)  # city shifts 0..3
    assert (r.decline_bps_hz, r.ci_low, r.ci_high) == pytest.approx((7, 7, 7))  # every city and seed drops by 7
    assert (r.beyond_oracle_bps_hz, r.beyond_ci_low, r.beyond_ci_high) == pytest.approx((7, 7, 7))  # a flat oracle
    assert (r.n_cities, r.n_seeds) == (4, 3)


def test_a_design_that_does_not_decline():
    rising = np.arange(11, dtype=float)
    t = table(batch({"flat": np.full(11, 4.0), "rising": rising, "oracle": np.ones(11)}), ["flat", "rising"])
    assert (t.loc["flat", ["decline_bps_hz", "ci_low", "ci_high"]] == 0).all()
    assert t.loc["rising", "peak_slot"] == 109  # its last slot: it peaks at the end
    # the moving average's last point (9.5) against the final window's mean (9): no fall, only the lag
    assert t.loc["rising", "decline_bps_hz"] == pytest.approx(0.5)


def test_the_decline_beyond_the_oracle_is_zero_for_a_design_equal_to_the_oracle():
    rng = np.random.default_rng(3)
    noisy = 10 + rng.normal(size=(4, 3, 11)) - 0.3 * np.arange(11)  # differs by city and seed, and falls
    summaries = {"blocks__copy": noisy, "blocks__oracle": noisy.copy(), "cities": np.arange(4)}
    t = table(summaries, ["copy", "oracle"])
    for policy in ("copy", "oracle"):
        r = t.loc[policy]
        assert r.decline_bps_hz > 0.5 and r.ci_low < r.ci_high  # the design does decline...
        assert (r.beyond_oracle_bps_hz, r.beyond_ci_low, r.beyond_ci_high) == (0, 0, 0)  # ...exactly as the oracle
        assert (r.heldout_beyond_bps_hz, r.heldout_ci_low, r.heldout_ci_high) == (0, 0, 0)


def test_the_oracles_change_over_the_same_span_is_subtracted():
    # the oracle falls by 2 after slot 69, and peaks (11) earlier, where it would drop by 8
    walking = np.array([5, 5, 11, 11, 5, 5, 5, 4, 3, 3, 3], dtype=float)
    t = table(batch({"tent": TENT, "oracle": walking}), ["tent", "oracle"])
    assert t.loc["oracle", "peak_slot"] == 39 and t.loc["oracle", "decline_bps_hz"] == pytest.approx(8)
    assert t.loc["tent", "decline_bps_hz"] == pytest.approx(7)
    assert t.loc["tent", "beyond_oracle_bps_hz"] == pytest.approx(7 - 2)


def test_heldout_slots_come_from_the_other_half_of_the_cities():
    early, late = np.zeros(11), np.zeros(11)
    early[3], late[8] = 10.0, 10.0  # with a 1-block window the curves are the blocks themselves
    ma = np.repeat(np.stack([early, early, late, late])[:, None, :], 2, axis=1)  # (4 cities, 2 seeds, 11)
    assert peak_point(ma[:2], 1) == 3 and peak_point(ma[2:], 1) == 8
    np.testing.assert_array_equal(heldout_points(ma, 1), [8, 8, 3, 3])
    # each city measured at the other half's peak: 0 - mean of its last 3 blocks (10 / 3 for the late ones)
    np.testing.assert_allclose(drops(ma, ma, heldout_points(ma, 1), 3), [[0, 0], [0, 0], [-10 / 3] * 2, [-10 / 3] * 2])
    with pytest.raises(ValueError, match="at least 2 cities"):
        heldout_points(ma[:1], 1)


def test_heldout_decline_of_cities_that_peak_at_different_slots():
    """Two halves peaking at different slots: the fixed-slot decline of the pooled peak is large,
    the held-out one, each half measured where the other peaks, is what each half keeps."""
    early = np.array([0, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0], dtype=float)
    late = np.array([0, 0, 0, 0, 0, 0, 0, 11, 0, 0, 0], dtype=float)
    summaries = {"blocks__x": np.repeat(np.stack([early, early, late, late])[:, None, :], 2, axis=1),
                 "blocks__oracle": np.zeros((4, 2, 11)), "cities": np.arange(4)}
    t = decline_table(summaries, ["x"], BLOCK, FINAL, BLOCK, 100, np.random.default_rng(0)).set_index("policy")
    assert t.loc["x", "peak_slot"] == 79 and t.loc["x", "decline_bps_hz"] == pytest.approx(5.5)
    assert t.loc["x", "heldout_beyond_bps_hz"] == pytest.approx(0.0)  # each half is at 0 where the other peaks


def test_one_city_has_no_heldout_columns():
    summaries = {k: v[:1] for k, v in batch({"tent": TENT, "oracle": np.ones(11)}).items()}
    t = table(summaries, ["tent"])
    assert t.loc["tent", "decline_bps_hz"] == pytest.approx(7) and np.isnan(t.loc["tent", "heldout_beyond_bps_hz"])


def test_windows_must_be_whole_blocks():
    with pytest.raises(ValueError, match=r"claims\.final_window_slots \(25 slots\) must be a positive multiple"):
        decline_table(batch({"oracle": np.ones(11)}), ["oracle"], WINDOW, 25, BLOCK, 10, np.random.default_rng(0))


def shifted(curve, after, by):
    """`curve` lowered by `by` from point `after` on."""
    out = np.array(curve, dtype=float)
    out[after:] -= by
    return out


#: A learner that peaks at point 4 of the selection cities' curves, and at point 7 of the test cities'.
SELECTED = np.array([1, 1, 1, 5, 9, 5, 1, 1, 1, 1, 1], dtype=float)


def test_test_cities_keep_their_own_peak_but_are_measured_from_the_selected_slot():
    test_curve = np.array([1, 1, 1, 1, 1, 1, 3, 5, 3, 3, 3], dtype=float)  # 2-block moving average peaks at point 7
    flat = np.ones(11)
    variants = {name: batch({"rl": test_curve, "enhanced_plos": test_curve, "heuristic": flat, "oracle": flat})
                for name in ("preregistered", "users_still", "exploration_floor")}
    selection = batch({"rl": SELECTED, "enhanced_plos": SELECTED, "heuristic": flat, "oracle": flat})
    mechanism, predictions = mechanism_tables(variants, selection, ["rl", "enhanced_plos", "heuristic", "oracle"],
                                              WINDOW, FINAL, BLOCK, 0.1, 100, np.random.default_rng(0))
    assert list(mechanism.columns) == list(MECHANISM_COLUMNS) and list(predictions.columns) == list(PREDICTION_COLUMNS)
    r = mechanism.set_index(["variant", "policy"]).loc[("preregistered", "rl")]
    assert (r.peak_slot, r.from_slot) == (79, 49)  # own peak at point 7; the selected slot is point 4
    # from point 4 (moving average (1 + 1) / 2 = 1) to the final level 3: a rise of 2, so a drop of -2
    assert r.drop_beyond_bps_hz == pytest.approx(-2) and r.decline_bps_hz == pytest.approx(4 - 3)


@pytest.fixture
def registered():
    """Variants with known drops from the selected slot (point 4, slot 49) beyond a flat oracle:
    2 as registered, 0 with users still, 1 with the floor; the heuristic drops 1 everywhere."""
    flat = np.ones(11)
    tent = np.array([9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9], dtype=float)

    def curves(drop):
        return {"rl": shifted(tent, 5, drop), "enhanced_plos": shifted(tent, 5, drop), "heuristic": shifted(tent, 5, 1),
                "oracle": flat}

    variants = {"preregistered": batch(curves(2)), "users_still": batch(curves(0)), "exploration_floor": batch(curves(1))}
    selection = batch({"rl": SELECTED, "enhanced_plos": SELECTED, "heuristic": SELECTED, "oracle": flat})
    return variants, selection


def run_registered(variants, selection):
    return mechanism_tables(variants, selection, ["rl", "enhanced_plos", "heuristic", "oracle"], WINDOW, FINAL, BLOCK,
                            0.1, 100, np.random.default_rng(0))


def test_predictions_hold_when_the_walk_explains_the_decline(registered):
    mechanism, predictions = run_registered(*registered)
    drop = mechanism.set_index(["variant", "policy"])["drop_beyond_bps_hz"]
    assert drop[("preregistered", "rl")] == pytest.approx(2) and drop[("users_still", "rl")] == pytest.approx(0)
    assert drop[("exploration_floor", "enhanced_plos")] == pytest.approx(1)
    assert drop[("preregistered", "oracle")] == 0
    p = predictions.set_index(["prediction", "policy"])
    assert p["value_bps_hz"].to_dict() == pytest.approx({(w, lr): v for w, v in (("W1", 0), ("W2", 2), ("E1", 1))
                                                        for lr in ("rl", "enhanced_plos")})
    assert set(p["verdict"]) == {"holds"} and len(p) == 6
    assert (p["n_cities"] == 4).all() and (p["n_seeds"] == 3).all()
    assert p.loc[("W1", "rl"), "threshold_bps_hz"] == 0.1 and "0.1 bps/Hz" in p.loc[("W1", "rl"), "statement"]


def test_predictions_are_refuted_when_standing_still_declines_more(registered):
    variants, selection = registered
    flat = np.ones(11)
    worse = {p: shifted(np.full(11, 9.0), 5, 3) for p in ("rl", "enhanced_plos", "heuristic")}
    variants = {**variants, "users_still": batch({**worse, "oracle": flat}),
                "exploration_floor": batch({**worse, "oracle": flat})}
    verdicts = run_registered(variants, selection)[1].set_index(["prediction", "policy"])["verdict"]
    assert set(verdicts) == {"refuted"}, verdicts  # W1: 3 >= 0.1; W2 and E1: 2 - 3 < 0


def test_noise_around_no_change_is_not_shown(registered):
    variants, selection = registered
    rng = np.random.default_rng(5)
    noisy = {k: (v + rng.normal(0, 1, v.shape) if k.startswith("blocks__") and k != "blocks__oracle" else v)
             for k, v in variants["preregistered"].items()}
    variants = {"preregistered": noisy, "users_still": variants["preregistered"],
                "exploration_floor": variants["preregistered"]}
    verdicts = run_registered(variants, selection)[1].set_index(["prediction", "policy"])["verdict"]
    assert verdicts[("W1", "rl")] == "refuted"  # users still here is the registered curve: 2 >= 0.1
    assert verdicts[("W2", "rl")] == "not shown" and verdicts[("E1", "enhanced_plos")] == "not shown"


def test_the_registered_test_needs_its_variants_and_designs(registered):
    variants, selection = registered
    with pytest.raises(ValueError, match=r"missing \['exploration_floor'\]"):
        run_registered({k: v for k, v in variants.items() if k != "exploration_floor"}, selection)
    with pytest.raises(ValueError, match=r"missing \['oracle'\]"):
        mechanism_tables(variants, selection, ["rl", "enhanced_plos"], WINDOW, FINAL, BLOCK, 0.1, 10,
                         np.random.default_rng(0))


def test_city_subset_keeps_the_named_cities_in_order():
    summaries = {"blocks__rl": np.arange(4)[:, None, None] * np.ones((4, 2, 3)), "cities": np.array([3, 5, 7, 9]),
                 "seeds": np.arange(2), "block_slots": np.int64(10)}
    sub = city_subset(summaries, [9, 5])
    np.testing.assert_array_equal(sub["cities"], [5, 9])
    np.testing.assert_array_equal(sub["blocks__rl"][:, 0, 0], [1, 3])
    np.testing.assert_array_equal(sub["seeds"], [0, 1])
    with pytest.raises(ValueError, match="none of the cities"):
        city_subset(summaries, [0])


# -- the words --------------------------------------------------------------------------------


def decline_rows():
    def row(policy, peak, slot, final, beyond, low, high, held, hlow, hhigh):
        return {"policy": policy, "peak_bps_hz": peak, "peak_slot": slot, "final_bps_hz": final,
                "decline_bps_hz": peak - final, "ci_low": 0.0, "ci_high": 1.0, "beyond_oracle_bps_hz": beyond,
                "beyond_ci_low": low, "beyond_ci_high": high, "heldout_beyond_bps_hz": held, "heldout_ci_low": hlow,
                "heldout_ci_high": hhigh, "n_cities": 32, "n_seeds": 16}

    return pd.DataFrame([row("rl", 9.373, 3179, 8.411, 1.048, 0.41, 1.681, 0.834, 0.265, 1.454),
                         row("enhanced_plos", 11.392, 2079, 10.784, 0.672, 0.419, 0.946, 0.643, 0.414, 0.904),
                         row("oracle", 11.955, 9999, 11.937, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)], columns=list(COLUMNS))


def test_the_decline_sentence_names_each_learners_numbers_and_the_scope():
    text = decline_sentences(decline_rows())
    assert text.startswith("Over the headline ensemble (32 cities x 16 seeds), zero-initialised Q-learning peaks at 9.37 bps/Hz "
                           "at slot 3,179 and ends at 8.41 in its final window, a decline beyond the oracle's of 1.05 "
                           "[0.41, 1.68] bps/Hz (0.834 [0.265, 1.45] from the other half of the cities' peak slot); "
                           "the probabilistic-LoS enhanced learner peaks at 11.4 bps/Hz at slot 2,079")
    assert "0.672 [0.419, 0.946]" in text and "oracle peaks" not in text
    assert text.endswith("A peak picked on the same cities biases the first value upward (its interval, over cities "
                         "then seeds at that slot, leaves the pick out); the second is free of the pick.")


def test_the_mechanism_sentence_reads_the_tables(registered):
    mechanism, predictions = run_registered(*registered)
    predictions.loc[(predictions.prediction == "E1") & (predictions.policy == "rl"), "verdict"] = "refuted"
    text = decline_sentences(decline_rows(), mechanism, predictions, floor=0.05)
    second = text[text.index("The registered test"):]
    assert second.startswith("The registered test of the walk-and-exploration explanation (4 of these cities, 3 seeds "
                             "each, from the slot where the other 28 cities peak) finds declines beyond the oracle's "
                             "of 2 [2, 2] bps/Hz for zero-initialised Q-learning as registered, 0 [0, 0] with "
                             "users standing still (W1 holds, W2 holds), 1 [1, 1] with an exploration floor of "
                             "0.05 (E1 refuted); 2 [2, 2] bps/Hz for the probabilistic-LoS enhanced learner")
    assert second.count("E1 holds") == 1  # enhanced_plos's, as its table row says
    assert second.endswith("so the explanation (all three predictions holding) is supported for the probabilistic-LoS "
                           "enhanced learner, and the walk's part alone (W1 and W2) for zero-initialised Q-learning.")
    predictions.loc[predictions.prediction == "E1", "verdict"] = "not shown"
    assert decline_sentences(decline_rows(), mechanism, predictions).endswith(
        "is supported for neither learner, and the walk's part alone (W1 and W2) for zero-initialised Q-learning and the "
        "probabilistic-LoS enhanced learner.")
    predictions["verdict"] = "not shown"
    assert decline_sentences(decline_rows(), mechanism, predictions).endswith("is supported for neither learner.")
