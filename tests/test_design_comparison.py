"""The tables across designs (uavmaneuver.analysis.design_comparison) on synthetic summaries of a
city ensemble: which designs, which run value, the references' own rows, P(Y > X) = 1 - P(X > Y),
streams named by the quantity, and the profiles' thresholds."""

import numpy as np
import pandas as pd
import pytest

from uavmaneuver import names
from uavmaneuver.analysis import design_comparison as dc
from uavmaneuver.analysis.pooling import quantity_stream

N_CITIES, N_SEEDS, BLOCK, N_BLOCKS = 4, 5, 10, 6
DURATIONS = (20, 40, N_BLOCKS * BLOCK)  # the last is the horizon
#: As a headline batch lists its runs: the registry's designs, a sweep variant, the fair ones, a plug-in.
POLICIES = ("rl", "enhanced_plos", "enhanced_los", "heuristic", "oracle", "static_best", "random",
            "sweep.alpha0.6", "rl_fair", "enhanced_fair", "oracle_fair", "sarsa")
RESAMPLES = 200


def summaries(policies=POLICIES, seed=0):
    """Merged batch summaries: per design a city level, seed noise and a design offset; the
    earlier durations hold other values (the horizon's are the last)."""
    g = np.random.default_rng(seed)
    city = g.normal(5.0, 0.5, (N_CITIES, 1))
    s = {"policies": np.array(policies), "durations": np.array(DURATIONS), "block_slots": np.int64(BLOCK),
         "blocks__rl": np.zeros((N_CITIES, N_SEEDS, N_BLOCKS), np.float32)}
    for i, p in enumerate(policies):
        horizon = city + 0.1 * i + g.normal(0, 0.3, (N_CITIES, N_SEEDS))
        early = g.normal(1.0, 0.1, (N_CITIES, N_SEEDS, len(DURATIONS) - 1))
        s[f"prefix__{p}"] = np.concatenate([early, horizon[..., None]], axis=-1)
    s["prefix__oracle"][..., -1] += 3.0  # above every design in every run
    return s


def rng():
    return np.random.default_rng(2024)


DESIGNS = ["rl", "enhanced_plos", "enhanced_los", "heuristic", "oracle", "static_best", "random", "rl_fair",
           "enhanced_fair", "oracle_fair", "sarsa"]


def test_designs_are_every_design_but_the_sweep_in_registry_order():
    assert dc.designs(summaries()) == DESIGNS
    shuffled = summaries(policies=("sarsa", "oracle_fair", "heuristic", "rl", "oracle", "sweep.gamma0.5"))
    assert dc.designs(shuffled) == ["rl", "heuristic", "oracle", "oracle_fair", "sarsa"]
    assert set(DESIGNS) - {"sarsa"} <= set(names.CITY_POLICIES + names.FAIR_POLICIES)


def test_a_run_value_is_the_horizon_average_and_a_score_the_ratio_to_the_reference_run():
    s = summaries()
    values = dc.run_values(s)
    assert list(values) == DESIGNS
    np.testing.assert_array_equal(values["rl"], s["prefix__rl"][..., -1])
    scores = dc.scores(values, "heuristic")
    np.testing.assert_array_equal(scores["rl"], s["prefix__rl"][..., -1] / s["prefix__heuristic"][..., -1])
    assert (scores["heuristic"] == 1).all()


def test_the_interquartile_mean_table():
    s = summaries()
    s["prefix__static_best"][..., -1] = 2 * s["prefix__heuristic"][..., -1]  # twice the heuristic in every run
    table = dc.interquartile_mean_table(s, RESAMPLES, rng())
    assert list(table.columns) == list(dc.IQM_COLUMNS)
    assert list(zip(table.reference, table.design)) == [(r, d) for r in dc.REFERENCES for d in DESIGNS]
    rows = table.set_index(["design", "reference"])
    for ref in dc.REFERENCES:
        assert tuple(rows.loc[(ref, ref), ["iqm", "ci_low", "ci_high"]]) == (1.0, 1.0, 1.0)
    assert tuple(rows.loc[("static_best", "heuristic"), ["iqm", "ci_low", "ci_high"]]) == pytest.approx((2, 2, 2))
    assert (table.n_cities == N_CITIES).all() and (table.n_seeds == N_SEEDS).all()
    below = table[(table.reference == "oracle") & ~table.design.isin(["oracle", "static_best"])]
    assert (below.ci_high < 1).all()  # the oracle leads every run of the others
    scores = dc.scores(dc.run_values(s), "oracle")["rl"]
    expected = dc.iqm_interval(scores, RESAMPLES, quantity_stream(rng(), "interquartile mean", "rl", "oracle"))
    assert tuple(rows.loc[("rl", "oracle"), ["iqm", "ci_low", "ci_high"]]) == expected


def test_the_probability_of_improvement_table():
    s = summaries()
    table = dc.probability_of_improvement_table(s, RESAMPLES, rng())
    assert list(table.columns) == list(dc.IMPROVEMENT_COLUMNS)
    assert list(zip(table.design_x, table.design_y)) == [(x, y) for x in DESIGNS for y in DESIGNS if x != y]
    rows = table.set_index(["design_x", "design_y"])
    for x, y in rows.index:
        p, low, high = rows.loc[(x, y)]
        q, q_low, q_high = rows.loc[(y, x)]
        assert (q, q_low, q_high) == (1 - p, 1 - high, 1 - low) or (p, low, high) == (1 - q, 1 - q_high, 1 - q_low)
        assert 0 <= low <= p <= high <= 1
    assert (rows.xs("oracle", level="design_x").to_numpy() == 1).all()  # it leads every pair of runs
    values = dc.run_values(s)
    expected = dc.improvement_interval(values["enhanced_plos"], values["heuristic"], RESAMPLES,
                                       quantity_stream(rng(), "probability of improvement", "enhanced_plos",
                                                       "heuristic"))
    assert tuple(rows.loc[("enhanced_plos", "heuristic")]) == expected


def test_a_pairs_interval_does_not_depend_on_the_other_designs():
    """Each quantity draws from the stream of its own name: dropping designs moves no other row."""
    fewer = ("rl", "enhanced_plos", "heuristic", "oracle")
    small = dc.probability_of_improvement_table(summaries(), RESAMPLES, rng()).set_index(["design_x", "design_y"])
    s = summaries()
    s["policies"] = np.array(fewer)
    part = dc.probability_of_improvement_table(s, RESAMPLES, rng()).set_index(["design_x", "design_y"])
    pd.testing.assert_frame_equal(part, small.loc[part.index])


def test_the_performance_profile_table():
    s = summaries()
    table = dc.performance_profile_table(s, RESAMPLES, rng(), points=21)
    assert list(table.columns) == list(dc.PROFILE_COLUMNS)
    for ref in dc.REFERENCES:
        every = np.concatenate([v.ravel() for v in dc.scores(dc.run_values(s), ref).values()])
        for design in DESIGNS:
            curve = table[(table.reference == ref) & (table.design == design)]
            assert len(curve) == 21
            np.testing.assert_allclose(curve.tau, np.linspace(every.min(), every.max(), 21))
            assert np.all(np.diff(curve.share) <= 0) and curve.share.iloc[-1] == 0 == curve.ci_high.iloc[-1]
            assert np.all(curve.ci_low <= curve.share) and np.all(curve.share <= curve.ci_high)
        own = table[(table.reference == ref) & (table.design == ref)]
        np.testing.assert_array_equal(own.share, (own.tau < 1).astype(float))  # every score is 1


def test_bad_inputs_name_what_is_wrong():
    s = summaries()
    s["durations"] = np.array(DURATIONS[:-1])
    with pytest.raises(ValueError, match=r"figures\.durations.*horizon \(60 slots\)"):
        dc.run_values(s)
    with pytest.raises(ValueError, match="reference 'static' is not a design"):
        dc.scores(dc.run_values(summaries()), "static")
    zero = summaries()
    zero["prefix__heuristic"][0, 0, -1] = 0.0
    with pytest.raises(ValueError, match="heuristic: a run of zero"):
        dc.interquartile_mean_table(zero, RESAMPLES, rng())
    with pytest.raises(ValueError, match="figures.profile_points"):
        dc.performance_profile_table(summaries(), RESAMPLES, rng(), points=1)
    with pytest.raises(ValueError, match="claims.bootstrap_resamples"):
        dc.iqm_interval(np.ones((2, 2)), 0, rng())
