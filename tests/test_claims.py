"""The one-city claims table (the illustrative city's) on synthetic runs whose answers are known by
construction, and the claim ids' helpers.

The table is the ensemble engine on an ensemble of one city (:func:`evaluate_city_claims`), so
every CI is a bootstrap over seeds. For each claim one policy is made better (the claim holds), equal (it does not) or worse (it
does not, and the CI lies on the other side of zero). Every rate is a dyadic fraction, so float32
sums and means are exact and "equal" is exactly equal. Seeds share a channel quality (common
random numbers), so paired differences keep only the noise we put in on purpose.
"""

import numpy as np
import pytest

from uavmaneuver.analysis import claims as ids
from uavmaneuver.analysis.ensemble_claims import ONE_CITY_COLUMNS, evaluate_city_claims

POLICIES = ("rl", "enhanced_plos", "enhanced_los", "heuristic", "oracle", "static_best", "random")
N_USERS = 3
S, N = 8, 200  # seeds, slots of the throughput cases
DURATIONS = [50, 200]
SEED_LEVEL = np.arange(S)[:, None] / 8  # (S, 1): each seed's channel quality, shared by the policies
WOBBLE = np.array([1, -1, 1, -1, -1, 1, -1, 1])[:, None] / 16  # (S, 1), mean 0: per-seed noise of a difference
CFG = {"convergence_tolerance": 0.05, "final_window_slots": 100, "rl_convergence_band_slots": [300, 600],
       "bootstrap_resamples": 20, "moving_average_slots": 50}
HALF = 1 / 16  # the widest a bootstrap CI of a mean of +- WOBBLE can reach on either side


def rate(offset, wobble=0.0, n_slots=N):
    """(S, n_slots) float32 rates: 2 + seed level + offset + wobble * WOBBLE."""
    return np.broadcast_to(2.0 + SEED_LEVEL + offset + wobble * WOBBLE, (S, n_slots)).astype(np.float32)


def run(r):
    """A run of rates `r` (S, N) whose users are all in LoS."""
    return {"rate": r, "los_users": np.full(r.shape, N_USERS, np.int8)}


def make_runs(**rates):
    """A run per policy; unnamed ones get a level out of the way of the claim under test."""
    default = {"rl": rate(0), "enhanced_plos": rate(0), "enhanced_los": rate(0), "heuristic": rate(-1),
               "oracle": rate(2), "static_best": rate(-1.5), "random": rate(-1.75)}
    default.update(rates)
    return {p: run(r) for p, r in default.items()}


def claims(runs=None, sweep=None, cfg=CFG, durations=DURATIONS, seed=0):
    """The table by claim id; a sweep's paper set is the run of enhanced_plos, as in the pipeline."""
    runs = make_runs() if runs is None else runs
    if sweep is not None:
        runs = {**runs, "enhanced_plos": sweep["paper"]}
    sweep = {"paper": runs["enhanced_plos"]} if sweep is None else sweep
    df = evaluate_city_claims(runs, sweep, durations, cfg, np.random.default_rng(seed), N_USERS)
    return {r.claim_id: r for r in df.itertuples()}


def assert_holds(row, value):
    assert row.holds
    assert row.value == pytest.approx(value)
    assert 0 < row.ci_low <= row.value <= row.ci_high
    assert row.n_seeds == S


def assert_equal_does_not_hold(row):
    assert not row.holds
    assert row.value == pytest.approx(0.0, abs=1e-6)
    assert row.ci_low < 0 < row.ci_high  # a verdict read off the wrong bound would say "holds"


def assert_reversed(row, value):
    assert not row.holds
    assert row.value == pytest.approx(value)
    assert row.ci_low <= row.value <= row.ci_high < 0


def test_table_columns_and_ids():
    table = evaluate_city_claims(make_runs(), {"paper": make_runs()["enhanced_plos"], "fast": run(rate(-1))},
                                 DURATIONS, CFG, np.random.default_rng(0), N_USERS)
    assert list(table.columns) == ["claim_id", "claim", "metric", "definition", "value", "ci_low", "ci_high",
                                   "n_seeds", "holds", "verdict", "source", "kind", "holds_at",
                                   "censored_share"] == list(ONE_CITY_COLUMNS)
    # 10 claims, the parts of 5 and 6 after them, then regrets against oracle (the 3 designs: 11-13,
    # no fitted learner on one city: no 14; heuristic, static_best, random: 15-17) and static_best
    # (heuristic, random: 18-19; the designs' are claim 10's pairs)
    assert table.claim_id.tolist() == ["1", "2", "3", "4", "5", "5a", "5b", "6", "6a", "6b",
                                       *map(str, [7, 8, 9, 10, 11, 12, 13, 15, 16, 17, 18, 19])]
    assert (table.source == ["paper"] * 12 + ["ours"] * 10).all()
    assert "bootstrap over seeds" in table.definition[0] and "cities" not in table.definition.str.cat()


def test_claim_ids_sort_by_number_then_part():
    assert sorted(["10", "6b", "5", "2", "5a", "11", "6"], key=ids.sort_key) == ["2", "5", "5a", "6", "6b", "10", "11"]
    assert ids.parent("5a") == ids.parent(5) == "5" and ids.is_part("6b") and not ids.is_part("6")
    assert [ids.source(c) for c in ("8", "6a", "9")] == ["paper", "paper", "ours"]
    assert [ids.unit(c) for c in ("1", "4", "5a", 6)] == ["slots", "share", "bps/Hz", "bps/Hz"]
    with pytest.raises(ValueError, match="claim_id 'V'"):
        ids.sort_key("V")


# -- claim 5: every RL design beats the heuristic at every duration --------------------------------


def test_claim5_holds_when_the_heuristic_is_lower():
    row = claims(make_runs(heuristic=rate(-0.25, wobble=1)))["5"]
    assert_holds(row, 0.25)
    assert 0.25 - HALF <= row.ci_low < 0.25 < row.ci_high <= 0.25 + HALF  # a bootstrap over seeds


def test_claim5_equal_does_not_hold():
    assert_equal_does_not_hold(claims(make_runs(heuristic=rate(0, wobble=1)))["5"])


def test_claim5_reversed():
    assert_reversed(claims(make_runs(heuristic=rate(0.25, wobble=1)))["5"], -0.25)


def test_claim5_needs_every_duration():
    heuristic = rate(-0.5)
    heuristic[:, :50] = rate(0, wobble=1, n_slots=50)  # as good as every design over the first 50 slots
    row = claims(make_runs(heuristic=heuristic))["5"]
    assert "N=50" in row.metric
    assert_equal_does_not_hold(row)


def test_claim5_needs_every_design():
    rows = claims(make_runs(heuristic=rate(-0.25), enhanced_los=rate(-0.25, wobble=1)))
    assert "enhanced_los - heuristic" in rows["5"].metric
    assert_equal_does_not_hold(rows["5"])
    assert rows["5a"].holds and rows["5a"].value == pytest.approx(0.25) and "(rl - heuristic" in rows["5a"].metric
    assert_equal_does_not_hold(rows["5b"])
    assert (rows["5b"].value, rows["5b"].ci_low, rows["5b"].ci_high) == (rows["5"].value, rows["5"].ci_low,
                                                                          rows["5"].ci_high)


# -- claim 6: the enhanced designs beat rl, most at short durations --------------------------------


def rl_slow_start(extra_first_50):
    rl = rate(-0.25, wobble=1)
    rl[:, :50] -= np.float32(extra_first_50)
    return rl


def test_claim6_holds_when_the_gain_shrinks_with_duration():
    # gain 0.75 over the first 50 slots, 0.25 after: 0.375 over 200; the worst is N=200
    rows = claims(make_runs(rl=rl_slow_start(0.5)))
    assert "N=200" in rows["6"].metric
    assert_holds(rows["6"], 0.375)
    assert rows["6a"].holds and rows["6b"].holds
    assert rows["6b"].value == rows["6b"].ci_low == rows["6b"].ci_high == pytest.approx(0.75 - 0.375)


def test_claim6_a_gain_that_does_not_shrink_does_not_hold():
    rows = claims(make_runs(rl=rl_slow_start(0.0)))
    assert rows["6"].value == pytest.approx(0.25) and rows["6"].ci_low > 0  # the designs do beat rl ...
    assert not rows["6"].holds  # ... but not most at short durations (the shrink is exactly 0)
    assert rows["6a"].holds and (rows["6a"].value, rows["6a"].ci_low) == (rows["6"].value, rows["6"].ci_low)
    assert not rows["6b"].holds and rows["6b"].value == rows["6b"].ci_low == rows["6b"].ci_high == 0
    assert rows["6a"].holds_at == "N >= 50" and rows["6b"].holds_at == ""


def test_claim6_equal_does_not_hold():
    assert_equal_does_not_hold(claims(make_runs(rl=rate(0, wobble=1)))["6"])


def test_claim6_reversed():
    assert_reversed(claims(make_runs(rl=rate(0.25, wobble=1)))["6"], -0.25)


def test_claim6_needs_both_enhanced_designs():
    rl = rl_slow_start(0.5)
    row = claims(make_runs(rl=rl, enhanced_los=(rl + WOBBLE).astype(np.float32)))["6"]  # enhanced_los as rl
    assert "enhanced_los - rl" in row.metric
    assert_equal_does_not_hold(row)


# -- claim 7: probabilistic-LoS expert beats the pure-LoS expert -----------------------------------


def test_claim7_holds():
    assert_holds(claims(make_runs(enhanced_plos=rate(0.25, wobble=1)))["7"], 0.25)


def test_claim7_equal_does_not_hold():
    assert_equal_does_not_hold(claims(make_runs(enhanced_plos=rate(0, wobble=1)))["7"])


def test_claim7_reversed():
    assert_reversed(claims(make_runs(enhanced_plos=rate(-0.25, wobble=1)))["7"], -0.25)


# -- claim 8: the paper's learning parameters are the best of the sweep ----------------------------


def sweep_with(fast):
    return {"paper": run(rate(0.5)), "fast": run(fast), "greedy": run(rate(-0.5))}


def test_claim8_holds_and_names_the_closest_set():
    row = claims(sweep=sweep_with(rate(0.25, wobble=1)))["8"]
    assert "(fast)" in row.metric
    assert_holds(row, 0.25)


def test_claim8_equal_does_not_hold():
    assert_equal_does_not_hold(claims(sweep=sweep_with(rate(0.5, wobble=1)))["8"])


def test_claim8_reversed():
    assert_reversed(claims(sweep=sweep_with(rate(0.75, wobble=1)))["8"], -0.25)


def test_claim8_absent_without_other_sets():
    rows = claims(sweep={"paper": run(rate(0))})
    assert "8" not in rows and "9" in rows


# -- claim 9: the best causal design stays below the oracle ----------------------------------------


def test_claim9_holds():
    row = claims(make_runs(oracle=rate(0.25, wobble=1), heuristic=rate(-0.5)))["9"]
    assert_holds(row, 0.25)


def test_claim9_equal_does_not_hold():
    assert_equal_does_not_hold(claims(make_runs(oracle=rate(0, wobble=1)))["9"])


def test_claim9_reversed_names_the_best_design():
    row = claims(make_runs(oracle=rate(0.25, wobble=1), enhanced_los=rate(0.5)))["9"]
    assert "(enhanced_los)" in row.metric
    assert_reversed(row, -0.25)


# -- claim 10: every RL design beats the best static cell ------------------------------------------


def test_claim10_holds_and_names_the_worst_design():
    row = claims(make_runs(enhanced_los=rate(-0.125), static_best=rate(-0.25, wobble=1)))["10"]
    assert "(enhanced_los)" in row.metric
    assert_holds(row, 0.125)


def test_claim10_equal_does_not_hold():
    assert_equal_does_not_hold(claims(make_runs(enhanced_los=rate(-0.125), static_best=rate(-0.125, wobble=1)))["10"])


def test_claim10_reversed():
    assert_reversed(claims(make_runs(static_best=rate(0.25, wobble=1)))["10"], -0.25)


# -- claim 4: LoS of most users after convergence --------------------------------------------------


def test_claim4_takes_the_worst_design_share():
    runs = make_runs()
    los = np.full((S, N), N_USERS, np.int8)
    los[:, ::4] = 1  # a majority (2 of 3) in 3 of every 4 slots
    runs["enhanced_los"]["los_users"] = los
    row = claims(runs)["4"]
    assert "(enhanced_los)" in row.metric and row.value == pytest.approx(0.75) and row.holds
    los[:, 1::4] = 1  # now only in half of the slots
    row = claims(runs)["4"]
    assert row.value == pytest.approx(0.5) and not row.holds


# -- claims 1-3: convergence, measured on the oracle-normalised seed-mean curve ---------------------
#
# A design's rate is 5/8 of the oracle's before its step slot T and equal to it from T on. With a
# W = 50 slot moving average the normalised curve is 1 - (3/8) k / 50, k the pre-step slots still
# in the window (k = T + 49 - n); it is outside the 5% band while k >= 7, i.e. up to slot T + 42,
# so the convergence slot is T + 43.

W, LOW = 50, 0.625
CONV_CFG = {**CFG, "bootstrap_resamples": 200}


def stepping_runs(steps, seed_offsets=None, n_slots=1000, level_change_slot=None):
    """Runs whose designs step up to the oracle at `steps[p]` (+ a per-seed offset).

    The oracle's level differs across seeds and, with `level_change_slot`, jumps by half from
    that slot on (the users walk somewhere better): normalising by it removes both.
    """
    offsets = np.zeros(S, int) if seed_offsets is None else np.asarray(seed_offsets)
    oracle = np.broadcast_to(2.0 + SEED_LEVEL, (S, n_slots)).copy()  # (S, N)
    if level_change_slot is not None:
        oracle[:, level_change_slot:] *= 1.5
    runs = {"oracle": oracle.astype(np.float32)}
    for p, t in steps.items():
        slot = np.arange(n_slots)[None, :]
        runs[p] = (oracle * np.where(slot < t + offsets[:, None], LOW, 1.0)).astype(np.float32)
    runs["heuristic"] = (0.5 * oracle).astype(np.float32)
    runs["static_best"] = (0.5 * oracle).astype(np.float32)
    return {p: {"rate": r, "los_users": np.full(r.shape, N_USERS, np.int8)} for p, r in runs.items()}


def conv_claims(runs, cfg=CONV_CFG):
    return claims(runs, cfg=cfg, durations=[100, runs["rl"]["rate"].shape[1]])


@pytest.mark.parametrize("t_rl, holds", [(400, True), (257, True), (256, False), (557, True), (558, False)])
def test_claim1_point_value_and_band(t_rl, holds):
    # band [300, 600]: convergence slots t_rl + 43 = 443, 300 and 600 are inside, 299 and 601 not
    rows = conv_claims(stepping_runs({"rl": t_rl, "enhanced_plos": 100, "enhanced_los": 150}, level_change_slot=800))
    row = rows["1"]
    assert row.value == t_rl + 43
    assert row.ci_low == row.ci_high == row.value  # every seed alike: no spread to resample
    assert bool(row.holds) is holds
    # the oracle's jump at slot 800 is tracked, so it is no exit from the band
    assert rows["2"].value == t_rl - 150  # min(rl - plos, rl - los): the slower design counts
    assert rows["3"].value == 50


def test_claim1_without_normalisation_the_level_change_would_count():
    # sanity check of the construction: the raw curve leaves the band at the oracle's jump
    from uavmaneuver.analysis.stats import convergence_slot, moving_average

    runs = stepping_runs({"rl": 400, "enhanced_plos": 100, "enhanced_los": 150}, level_change_slot=800)
    raw = moving_average(runs["rl"]["rate"].mean(axis=0), W)
    assert convergence_slot(raw, 0.05, 100) > 800
    assert conv_claims(runs)["1"].value == 443


@pytest.mark.parametrize("t_plos, t_los, value2, value3", [
    (100, 150, 150, 50),  # both faster than rl (300), plos faster than los: claims 2 and 3 hold
    (300, 300, 0, 0),  # as fast as rl and as each other: neither holds
    (400, 350, -100, -50),  # claim 2 takes the slower design  # slower than rl, los faster than plos: both reversed
])
def test_claims2_3_faster_equal_slower(t_plos, t_los, value2, value3):
    rows = conv_claims(stepping_runs({"rl": 300, "enhanced_plos": t_plos, "enhanced_los": t_los}))
    for cid, value in (("2", value2), ("3", value3)):
        row = rows[cid]
        assert row.value == value
        assert row.ci_low == row.ci_high == value
        assert bool(row.holds) is (value > 0)


# Seeds that converge at very different slots (offsets 0 to 280): each design's convergence slot
# varies widely over bootstrap resamples, but with the same seeds drawn for every design the seed
# mean curves of two designs are exact shifts of each other, so the difference of their
# convergence slots is the shift in every resample. An unpaired bootstrap would spread it.
SPREAD = np.arange(S) * 40


def test_claims2_3_are_paired_across_designs():
    rows = conv_claims(stepping_runs({"rl": 300, "enhanced_plos": 100, "enhanced_los": 120}, SPREAD, n_slots=800))
    assert rows["1"].ci_high - rows["1"].ci_low > 100  # rl's own convergence slot is uncertain ...
    assert rows["1"].ci_low < rows["1"].value < rows["1"].ci_high
    assert (rows["2"].value, rows["2"].ci_low, rows["2"].ci_high) == (180, 180, 180)  # ... its gain is not
    assert (rows["3"].value, rows["3"].ci_low, rows["3"].ci_high) == (20, 20, 20)
    assert rows["2"].holds and rows["3"].holds


def test_a_lettered_series_sorts_after_the_numbered_claims_and_is_ours():
    from uavmaneuver.analysis.claims import parent, series, sort_key, source
    from uavmaneuver.report.claim_labels import claim_suffix

    ids = ["F2", "10", "5a", "F1", "1", "5"]
    assert sorted(ids, key=sort_key) == ["1", "5", "5a", "10", "F1", "F2"]
    assert [series(c) for c in ("F1", "5a")] == ["F", ""] and parent("F1") == "F1"
    assert source("F1") == "ours" and source("1") == "paper"
    assert claim_suffix("F2") == "FII" and claim_suffix("2") == "II"
