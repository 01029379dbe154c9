"""The tidy tables on tiny synthetic runs whose means, CIs and shares are known by hand."""

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from uavmaneuver import aggregate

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
