"""The sensitivity studies' tables: paired comparisons and bit-identical runs (known answers)."""

import copy

import numpy as np
import pytest
from scipy import stats

from uavmaneuver import names
from uavmaneuver.aggregate import study_table

SEEDS, SLOTS = 6, 5
CAUSAL = ["rl", "enhanced_plos", "heuristic"]


def run(per_seed, slots=SLOTS, seeds=None):
    """A run whose seed s averages per_seed[s] over its slots (the slots vary around it)."""
    per_seed = np.asarray(per_seed, float)
    wiggle = np.linspace(-1, 1, slots)  # mean 0 over the slots
    return {"rate": per_seed[:, None] + wiggle[None, :], "seeds": np.arange(len(per_seed)) if seeds is None else seeds}


def t_interval(x):
    """Mean and 95% t interval of `x`, written out."""
    x = np.asarray(x, float)
    half = stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / np.sqrt(len(x))
    return x.mean(), x.mean() - half, x.mean() + half


# --- the study tables -----------------------------------------------------------------------------

BASE = np.array([10.0, 4.0, 12.0, 7.0, 9.0, 5.0])  # seeds differ a lot: unpaired CIs are wide
GAIN = np.array([0.5, 0.7, 0.4, 0.6, 0.5, 0.6])  # the learner's per-seed gain: small and steady


def policy_study():
    parts = []
    for value, shift in ((0.0, 0.0), (1.0, -1.0)):
        parts += [(value, "heuristic", run(BASE)), (value, "enhanced_plos", run(BASE + GAIN + shift)),
                  (value, "rl", run(BASE - 2)), (value, "oracle", run(BASE + 3))]
    return study_table("speed", names.STUDIES["speed"], parts, versus_policy="heuristic", causal=CAUSAL)


def test_study_table_pairs_each_causal_learner_with_the_heuristic_seed_by_seed():
    table = policy_study().set_index(["value", "policy"])
    for value, shift in ((0.0, 0.0), (1.0, -1.0)):
        row = table.loc[(value, "enhanced_plos")]
        expected = t_interval(GAIN + shift)  # the per-seed differences, not the two means' intervals
        assert (row.paired_gain_bps_hz_mean, row.paired_gain_bps_hz_ci_low, row.paired_gain_bps_hz_ci_high) == \
            pytest.approx(expected)
        assert row.paired_against == "heuristic"
        assert table.loc[(value, "rl")].paired_gain_bps_hz_mean == pytest.approx(-2)
        for policy in ("heuristic", "oracle"):  # the reference itself, and a clairvoyant policy
            assert np.isnan(table.loc[(value, policy)].paired_gain_bps_hz_mean)
    unpaired = t_interval(BASE + GAIN)
    assert unpaired[1] < t_interval(BASE)[2]  # the unpaired intervals overlap, the paired one is clear of 0
    assert (table.horizon_slots == SLOTS).all() and (table.n_seeds == SEEDS).all()


def test_study_table_pairs_every_cell_with_the_reference_cell():
    parts = [("C5", "enhanced_plos", run(BASE + 0.3)), ("C10", "enhanced_plos", run(BASE)),
             ("C15", "enhanced_plos", run(BASE - GAIN))]
    table = study_table("mismatch", names.STUDIES["mismatch"], parts, versus_value="C10").set_index("value")
    assert table.loc["C5"].paired_gain_bps_hz_mean == pytest.approx(0.3)
    assert table.loc["C5"].paired_gain_bps_hz_ci_high - table.loc["C5"].paired_gain_bps_hz_ci_low == pytest.approx(0)
    columns = ["paired_gain_bps_hz_mean", "paired_gain_bps_hz_ci_low", "paired_gain_bps_hz_ci_high"]
    assert table.loc["C15", columns].tolist() == pytest.approx(t_interval(-GAIN))
    assert np.isnan(table.loc["C10"].paired_gain_bps_hz_mean) and table.loc["C15"].paired_against == "C10"


def test_study_table_finds_the_bit_identical_runs():
    same = run(BASE)
    almost = copy.deepcopy(same)
    almost["rate"][3, 2] = np.nextafter(almost["rate"][3, 2], np.inf)  # one slot of one seed, one ulp
    parts = [("a", "enhanced_plos", run(BASE + 1)), ("b", "enhanced_plos", same),
             ("c", "enhanced_plos", copy.deepcopy(same)), ("d", "enhanced_plos", almost), ("e", "rl", same)]
    table = study_table("mismatch", "expert", parts)
    assert table.identical_to.tolist() == ["", "b", "b", "", ""]  # another policy's equal run is no match


def test_study_table_refuses_to_pair_runs_of_other_seeds():
    parts = [(0, "heuristic", run(BASE)), (0, "rl", run(BASE, seeds=np.arange(1, SEEDS + 1)))]
    with pytest.raises(ValueError, match="seeds differ"):
        study_table("speed", "speed", parts, versus_policy="heuristic")
