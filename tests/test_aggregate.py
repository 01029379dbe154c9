"""The tidy tables on tiny synthetic runs whose means, CIs and shares are known by hand."""

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from uavmaneuver.analysis import aggregate
from uavmaneuver.analysis.stats import moving_average, nested_mean_ci

T975_2 = 4.302653  # t(0.975, 2 degrees of freedom), from tables
HALF_SD1_N3 = T975_2 / np.sqrt(3)  # 95% half-width for three seeds whose values have sd 1


def run(rate, **extra):
    return {"rate": np.asarray(rate, np.float32), **extra}


def ramp_run(offset=0.0, n_seeds=3, n_slots=10):
    """rate[s, n] = s + n + offset: seeds 0, 1, 2 differ by 1 (sd 1), slots by 1."""
    s, n = np.meshgrid(np.arange(n_seeds), np.arange(n_slots), indexing="ij")
    return run(s + n + offset)


def test_duration_table_prefix_means_and_cis():
    df = aggregate.duration_table({"a": ramp_run(), "b": ramp_run(2.0)}, [2, 10])
    assert list(df.columns) == ["policy", "duration_slots", "throughput_bps_hz_mean", "throughput_bps_hz_ci_low",
                                "throughput_bps_hz_ci_high", "n_seeds"]
    assert df[["policy", "duration_slots"]].values.tolist() == [["a", 2], ["a", 10], ["b", 2], ["b", 10]]
    # over the first N slots seed s averages s + (N - 1) / 2; seed mean 1 + (N - 1) / 2
    np.testing.assert_allclose(df.throughput_bps_hz_mean, [1.5, 5.5, 3.5, 7.5])
    np.testing.assert_allclose(df.throughput_bps_hz_ci_low, df.throughput_bps_hz_mean - HALF_SD1_N3, atol=1e-5)
    np.testing.assert_allclose(df.throughput_bps_hz_ci_high, df.throughput_bps_hz_mean + HALF_SD1_N3, atol=1e-5)
    assert (df.n_seeds == 3).all()


def test_duration_table_rejects_a_duration_beyond_the_horizon():
    with pytest.raises(ValueError, match="exceeds the horizon 10"):
        aggregate.duration_table({"a": ramp_run()}, [11])


def test_regret_table_paired_gaps_and_percentages():
    runs = {"oracle": ramp_run(4.0), "static_best": ramp_run(1.0), "rl": ramp_run(2.0),
            "random": run(np.array([[0.0] * 10, [2.0] * 10, [1.0] * 10]))}
    df = aggregate.regret_table(runs)
    key = {(r.policy, r.reference): r for r in df.itertuples()}
    assert set(key) == {("static_best", "oracle"), ("rl", "oracle"), ("random", "oracle"),
                        ("oracle", "static_best"), ("rl", "static_best"), ("random", "static_best")}
    # same seeds, constant gaps: a zero-width CI
    r = key[("rl", "oracle")]
    assert (r.regret_bps_hz_mean, r.regret_bps_hz_ci_low, r.regret_bps_hz_ci_high) == pytest.approx((2.0, 2.0, 2.0))
    assert r.regret_pct_mean == pytest.approx(100 * 2.0 / 9.5)  # oracle's mean over seeds and slots: 1 + 4.5 + 4
    assert key[("oracle", "static_best")].regret_bps_hz_mean == pytest.approx(-3.0)
    # random per seed 0, 2, 1 against oracle 8.5, 9.5, 10.5: gaps 8.5, 7.5, 9.5, sd 1
    rnd = key[("random", "oracle")]
    assert rnd.regret_bps_hz_mean == pytest.approx(8.5)
    assert rnd.regret_bps_hz_ci_low == pytest.approx(8.5 - HALF_SD1_N3, abs=1e-5)
    assert rnd.regret_bps_hz_ci_high == pytest.approx(8.5 + HALF_SD1_N3, abs=1e-5)
    assert (df.n_seeds == 3).all()


def test_regret_table_skips_missing_references():
    df = aggregate.regret_table({"oracle": ramp_run(4.0), "rl": ramp_run()})
    assert df[["policy", "reference"]].values.tolist() == [["rl", "oracle"]]


def test_convergence_table_moving_average_per_slot_with_stride():
    df = aggregate.convergence_table({"a": ramp_run()}, window=2, stride=4)
    assert df.slot.tolist() == [0, 4, 8, 9]  # every 4th slot and the last
    # 2-slot trailing mean of s + n: s at slot 0, s + n - 0.5 after; seed mean 1 + that
    np.testing.assert_allclose(df.throughput_bps_hz_mean, [1.0, 4.5, 8.5, 9.5])
    np.testing.assert_allclose(df.throughput_bps_hz_ci_high - df.throughput_bps_hz_mean, HALF_SD1_N3, atol=1e-5)
    np.testing.assert_allclose(df.throughput_bps_hz_mean - df.throughput_bps_hz_ci_low, HALF_SD1_N3, atol=1e-5)
    assert (df.n_seeds == 3).all() and (df.policy == "a").all()


def test_convergence_table_does_not_repeat_a_last_slot_on_the_stride():
    df = aggregate.convergence_table({"a": ramp_run(n_slots=9)}, window=3, stride=4)
    assert df.slot.tolist() == [0, 4, 8]


def test_learning_table_one_row_per_set_with_its_parameters():
    params = {"paper": SimpleNamespace(alpha=0.3, gamma=0.9, epsilon=0.9),
              "fast": SimpleNamespace(alpha=0.6, gamma=0.9, epsilon=0.9)}
    df = aggregate.learning_table({"paper": ramp_run(1.0), "fast": ramp_run()}, params)
    assert df.learning_set.tolist() == ["paper", "fast"]
    assert df.alpha.tolist() == [0.3, 0.6]
    # horizon average of s + n + offset over 10 slots: s + 4.5 + offset
    np.testing.assert_allclose(df.throughput_bps_hz_mean, [6.5, 5.5])
    np.testing.assert_allclose(df.throughput_bps_hz_ci_low, [6.5 - HALF_SD1_N3, 5.5 - HALF_SD1_N3], atol=1e-5)
    assert (df.n_seeds == 3).all()


def test_occupancy_table_shares_from_the_first_slot_on():
    centres = np.array([[-5.0, -5.0], [5.0, -5.0], [-5.0, 5.0], [5.0, 5.0]])
    scenario = SimpleNamespace(grid=SimpleNamespace(n_cells=4, centres=centres))
    cell = np.array([[3, 3, 0, 0, 1, 1],
                     [3, 3, 0, 1, 1, 1]])  # (seeds, slots)
    df = aggregate.occupancy_table(scenario, {"cell": cell}, first_slot=2)
    # from slot 2: cells 0,0,1,1 and 0,1,1,1 -> cell 0: 3/8, cell 1: 5/8, cells 2 and 3 never
    np.testing.assert_allclose(df.share, [3 / 8, 5 / 8, 0.0, 0.0])
    assert df.cell.tolist() == [0, 1, 2, 3]
    np.testing.assert_array_equal(df[["x_m", "y_m"]].to_numpy(), centres)
    whole = aggregate.occupancy_table(scenario, {"cell": cell}, first_slot=0)
    assert whole.share.sum() == pytest.approx(1.0)
    assert whole.share[3] == pytest.approx(4 / 12)


def test_study_table_rows_per_value_and_policy():
    df = aggregate.study_table("speed", "user_speed_m_per_slot", [(0.5, "rl", ramp_run()), (2.0, "rl", ramp_run(1.0))])
    assert isinstance(df, pd.DataFrame)
    assert df[["study", "parameter", "value", "policy"]].values.tolist() == [
        ["speed", "user_speed_m_per_slot", 0.5, "rl"], ["speed", "user_speed_m_per_slot", 2.0, "rl"]]
    np.testing.assert_allclose(df.throughput_bps_hz_mean, [5.5, 6.5])


# --- the city ensemble: nested (cities, then seeds) CIs against a brute-force bootstrap -----------

ENSEMBLE_RESAMPLES = 300


def brute_force_nested_ci(values, resamples, rng):
    """The two-stage bootstrap written out resample by resample, drawing the indices as
    stats.nested_mean_ci does (all city draws of the block, then all seed draws): values (B, S, P)."""
    n_cities, n_seeds, n_points = values.shape
    cities = rng.integers(0, n_cities, (resamples, n_cities))
    seeds = rng.integers(0, n_seeds, (resamples, n_cities, n_seeds))
    means = np.zeros((resamples, n_points))
    for r in range(resamples):
        for c in range(n_cities):
            for s in range(n_seeds):
                means[r] += values[cities[r, c], seeds[r, c, s]]
    means /= n_cities * n_seeds
    low, high = np.percentile(means, [2.5, 97.5], axis=0)
    return values.mean(axis=(0, 1)), low, high


def ensemble_batch(n_cities=4, n_seeds=3, n_slots=60, block=5, durations=(5, 20, 60)):
    """Per-slot rates (B, S, N) with a city effect, a seed effect and a trend, and their summaries
    as ensemble.summarise stores them."""
    gen = np.random.default_rng(3)
    rates = {p: (gen.normal(size=(n_cities, 1, 1)) + gen.normal(size=(n_cities, n_seeds, 1))
                 + np.linspace(0, 1 + i, n_slots) + 0.1 * gen.normal(size=(n_cities, n_seeds, n_slots)))
             for i, p in enumerate(("a", "b"))}
    durations = np.asarray(durations)
    summaries = {"durations": durations}
    for p, rate in rates.items():
        summaries[f"blocks__{p}"] = rate.reshape(n_cities, n_seeds, -1, block).mean(axis=-1)
        summaries[f"prefix__{p}"] = np.cumsum(rate, axis=-1)[..., durations - 1] / durations
    return rates, summaries


def test_ensemble_convergence_table_matches_per_slot_moving_average_and_brute_force_ci():
    rates, summaries = ensemble_batch()
    window, stride, block = 15, 12, 5  # stride rounds up to 3 blocks
    df = aggregate.ensemble_convergence_table(summaries, ["a", "b"], window, stride, block, ENSEMBLE_RESAMPLES,
                                              np.random.default_rng(11))
    assert list(df.columns) == ["policy", "slot", "throughput_bps_hz_mean", "throughput_bps_hz_ci_low",
                                "throughput_bps_hz_ci_high", "n_cities", "n_seeds"]
    brute_rng = np.random.default_rng(11)  # the table draws policy after policy from one generator
    for p in ("a", "b"):
        d = df[df.policy == p]
        assert d.slot.tolist() == [14, 29, 44, 59]  # every third block's last slot, and the last slot
        per_slot = moving_average(rates[p], window, axis=-1)[..., d.slot]  # (B, S, points)
        mean, low, high = brute_force_nested_ci(per_slot, ENSEMBLE_RESAMPLES, brute_rng)
        np.testing.assert_allclose(d.throughput_bps_hz_mean, mean, rtol=1e-12)
        np.testing.assert_allclose(d.throughput_bps_hz_ci_low, low, rtol=1e-10)
        np.testing.assert_allclose(d.throughput_bps_hz_ci_high, high, rtol=1e-10)
        assert (d.throughput_bps_hz_ci_low < d.throughput_bps_hz_mean).all()
        assert (d.n_cities == 4).all() and (d.n_seeds == 3).all()


def test_ensemble_convergence_ci_equals_nested_mean_ci_at_each_point():
    _, summaries = ensemble_batch()
    df = aggregate.ensemble_convergence_table(summaries, ["a"], 10, 5, 5, ENSEMBLE_RESAMPLES,
                                              np.random.default_rng(5))
    ma = moving_average(summaries["blocks__a"], 2, axis=-1)
    for i, row in enumerate(df.itertuples()):
        expected = nested_mean_ci(ma[..., i], resamples=ENSEMBLE_RESAMPLES, rng=np.random.default_rng(5))
        assert (row.throughput_bps_hz_mean, row.throughput_bps_hz_ci_low, row.throughput_bps_hz_ci_high) == \
            pytest.approx(expected, rel=1e-12)


def test_ensemble_convergence_table_rejects_a_window_off_the_blocks():
    _, summaries = ensemble_batch()
    with pytest.raises(ValueError, match="moving_average_slots .12. must be a multiple of cities.block_slots .5."):
        aggregate.ensemble_convergence_table(summaries, ["a"], 12, 5, 5, 10, np.random.default_rng(0))


def test_ensemble_duration_table_prefix_means_and_brute_force_ci():
    rates, summaries = ensemble_batch()
    df = aggregate.ensemble_duration_table(summaries, ["a", "b"], ENSEMBLE_RESAMPLES, np.random.default_rng(2))
    assert list(df.columns) == ["policy", "duration_slots", "throughput_bps_hz_mean", "throughput_bps_hz_ci_low",
                                "throughput_bps_hz_ci_high", "n_cities", "n_seeds"]
    brute_rng = np.random.default_rng(2)
    for p in ("a", "b"):
        d = df[df.policy == p]
        assert d.duration_slots.tolist() == [5, 20, 60]
        prefix = np.stack([rates[p][..., :n].mean(axis=-1) for n in (5, 20, 60)], axis=-1)  # (B, S, D)
        mean, low, high = brute_force_nested_ci(prefix, ENSEMBLE_RESAMPLES, brute_rng)
        np.testing.assert_allclose(d.throughput_bps_hz_mean, mean, rtol=1e-12)
        np.testing.assert_allclose(d.throughput_bps_hz_ci_low, low, rtol=1e-10)
        np.testing.assert_allclose(d.throughput_bps_hz_ci_high, high, rtol=1e-10)
        assert (d.n_cities == 4).all() and (d.n_seeds == 3).all()
