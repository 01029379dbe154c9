"""evaluate_ensemble_claims on synthetic city ensembles whose answers are known by construction.

Rates are dyadic fractions, so float32 block means and prefix means are exact. Every city has its
own level and every seed its own channel quality, shared by the policies (common random
numbers); paired differences keep only the effect and the noise put in on purpose: WOBBLE, a
per-seed term of mean 0, and a per-city effect where cities are meant to differ.
"""

import numpy as np
import pandas as pd
import pytest

from uavmaneuver.claims import evaluate_claims
from uavmaneuver.ensemble_claims import (CITY_COLUMNS, COLUMNS, _holds_at, city_effects_table,
                                         evaluate_ensemble_claims, regime_map_table)
from uavmaneuver.stats import mean_ci

B, S, BLOCKS, BLOCK = 8, 8, 100, 10  # cities, seeds, blocks per run, slots per block (N = 1000 slots)
DURATIONS = [100, 200, 500, 1000]
CITY_LEVEL = np.arange(B)[:, None, None] / 4  # (B, 1, 1)
SEED_LEVEL = np.arange(S)[None, :, None] / 8  # (1, S, 1)
WOBBLE = np.array([1, -1, 1, -1, -1, 1, -1, 1])[None, :, None] / 16  # (1, S, 1), mean 0
CFG = {"convergence_tolerance": 0.05, "final_window_slots": 200, "rl_convergence_band_slots": [300, 600],
       "bootstrap_resamples": 200, "moving_average_slots": 50}
DEFAULT = {"rl": 0, "enhanced_plos": 0, "enhanced_los": 0, "enhanced_fitted": 0, "heuristic": -1, "oracle": 2,
           "static_best": -1.5, "random": -1.75}


def blocks(offset=0.0, wobble=0.0):
    """(B, S, BLOCKS) float32 block rates: 2 + city level + seed level + offset + wobble * WOBBLE."""
    rate = 2.0 + CITY_LEVEL + SEED_LEVEL + np.asarray(offset, float) + wobble * WOBBLE
    return np.broadcast_to(rate, (B, S, BLOCKS)).astype(np.float32)


def summarise(rates, majority=None, durations=DURATIONS):
    """Summaries as the engine writes them, from (B, S, blocks) block rates per policy."""
    out = {"cities": np.arange(len(rates["rl"])), "seeds": np.arange(rates["rl"].shape[1])}
    for p, r in rates.items():
        mean_to = np.cumsum(r, axis=-1, dtype=float) / np.arange(1, r.shape[-1] + 1)  # mean of the first blocks
        out[f"prefix__{p}"] = mean_to[..., [n // BLOCK - 1 for n in durations]]
        out[f"blocks__{p}"] = r
        out[f"majority__{p}"] = np.ones_like(r) if majority is None else majority
    n = len(out["cities"])
    out.update(los_share=np.linspace(0.2, 0.9, n), heuristic_no_los_share=np.linspace(0.5, 0.1, n),
               built_share=np.linspace(0.6, 0.1, n))
    return out


def ensemble(**rates):
    return summarise({**{p: blocks(v) for p, v in DEFAULT.items()}, **rates})


def table(summaries, cfg=CFG, durations=DURATIONS, seed=0):
    return evaluate_ensemble_claims(summaries, durations, BLOCK, cfg, np.random.default_rng(seed))


def rows(summaries, **kwargs):
    return {int(r.claim_id): r for r in table(summaries, **kwargs).itertuples()}


def test_columns_ids_and_sources():
    df = table(ensemble(**{"sweep.fast": blocks(-1), "sweep.paper": blocks(0)}))
    assert tuple(df.columns) == COLUMNS
    # 10 claims, regrets against oracle (4 learners, heuristic, static_best, random) and static_best
    # (4 learners, heuristic, random), then the fitted expert against the plos and the los expert
    assert df.claim_id.tolist() == list(range(1, 26))
    assert (df.source == ["paper"] * 8 + ["ours"] * 17).all()
    assert (df.n_cities == B).all() and (df.n_seeds == S).all()
    assert "(fast)" in df.metric[7]  # sweep.paper is enhanced_plos itself, not a set to beat
    assert df.holds_at[4] and df.holds_at[5] and not df.holds_at.drop([4, 5]).any()
    assert df.metric[23] == "paired gain enhanced_fitted - enhanced_plos over the horizon, bps/Hz"


def test_a_claim_true_in_every_city():
    row = rows(ensemble(enhanced_plos=blocks(0.25, wobble=1)))[7]
    assert row.holds and row.value == pytest.approx(0.25)
    assert 0 < row.ci_low <= row.value <= row.ci_high
    assert row.share_of_cities_holding == 1 and row.share_ci_high == 1 and 0.6 < row.share_ci_low < 0.7


def test_a_claim_true_in_no_city():
    row = rows(ensemble(enhanced_plos=blocks(-0.25, wobble=1)))[7]
    assert not row.holds and row.ci_high < 0
    assert row.share_of_cities_holding == 0 and row.share_ci_low == 0 and row.share_ci_high < 0.4


def test_a_claim_true_in_half_the_cities_pools_over_cities():
    effect = np.where(np.arange(B) % 2, -0.5, 1.0)[:, None, None]  # (B, 1, 1): +1 or -1/2
    summaries = ensemble(enhanced_plos=blocks(effect, wobble=1))
    row = rows(summaries)[7]
    assert row.value == pytest.approx(0.25)
    assert row.share_of_cities_holding == 0.5 and row.share_ci_low < 0.5 < row.share_ci_high
    gain = summaries["prefix__enhanced_plos"][..., -1] - summaries["prefix__enhanced_los"][..., -1]
    _, naive_low, naive_high, _ = mean_ci(gain.ravel())  # all B * S values as one sample
    assert naive_low > 0  # the naive interval would call it a win ...
    assert row.ci_high - row.ci_low > 2 * (naive_high - naive_low)
    assert row.ci_low < 0 < row.ci_high and not row.holds  # ... the cities do not


def test_holds_at_lists_the_durations_from_which_a_claim_holds():
    early = np.arange(BLOCKS) < 20  # the first 200 slots: the heuristic as good as every design
    heuristic = np.where(early, blocks(0, wobble=1), blocks(-1)).astype(np.float32)
    row = rows(ensemble(heuristic=heuristic))[5]
    assert row.holds_at == "N >= 500"
    assert not row.holds and "N=100" in row.metric or "N=200" in row.metric
    assert row.share_of_cities_holding == 0


def test_holds_at_text():
    assert _holds_at([100, 200, 500], [False, True, True]) == "N >= 200"
    assert _holds_at([100, 2000, 5000], [True, True, True]) == "N >= 100"
    assert _holds_at([100, 200, 500], [True, False, True]) == "100, 500"
    assert _holds_at([100, 200], [False, False]) == "none"


# -- claims 1-3: convergence at known blocks --------------------------------------------------------
#
# A design's rate is 5/8 of the oracle's before its step block t and equal from t on. With a 50-slot
# (5-block) moving average the normalised curve is 1 - (3/8) k / 5, k the pre-step blocks still in
# the window: outside the 5% band while k >= 1, i.e. up to block t + 3; it converges at block
# t + 4, slot 10 (t + 4).

LOW = 0.625


def stepping(steps, seed_offsets=0):
    """Summaries whose designs step up to the oracle at block steps[p][city] (+ per-seed offsets)."""
    oracle = np.broadcast_to(2.0 + CITY_LEVEL + SEED_LEVEL, (B, S, BLOCKS))
    block = np.arange(BLOCKS)
    rates = {"oracle": oracle, "heuristic": 0.5 * oracle, "static_best": 0.5 * oracle}
    for p, t in steps.items():
        start = np.asarray(t)[:, None, None] + np.broadcast_to(seed_offsets, (S,))[None, :, None]  # (B, S, 1)
        rates[p] = oracle * np.where(block < start, LOW, 1.0)
    return summarise({p: r.astype(np.float32) for p, r in rates.items()})


T_RL = np.array([20, 25, 30, 35, 40, 45, 50, 55])  # converged at slots 240 ... 590
ODD = np.arange(B) % 2 == 1


def test_convergence_slots_at_known_blocks():
    # plos 10 blocks before rl everywhere; los 5 blocks before rl in even cities, 15 in odd ones
    r = rows(stepping({"rl": T_RL, "enhanced_plos": T_RL - 10, "enhanced_los": T_RL - np.where(ODD, 15, 5)}))
    assert r[1].value == 10 * (T_RL.mean() + 4) == 415
    assert r[1].ci_low < r[1].value < r[1].ci_high and 240 <= r[1].ci_low and r[1].ci_high <= 590
    assert r[1].share_of_cities_holding == 6 / 8  # 240 and 290 lie below the band [300, 600]
    # claim 2: the slower design in the pooled mean (both gain 100 slots on average); every city holds
    assert r[2].value == 100 and r[2].ci_high == 100 and r[2].ci_low > 0 and r[2].holds
    assert r[2].share_of_cities_holding == 1
    # claim 3: los - plos is +50 slots in even cities, -50 in odd ones
    assert r[3].value == 0 and r[3].ci_low < 0 < r[3].ci_high and not r[3].holds
    assert r[3].share_of_cities_holding == 0.5


def test_convergence_is_paired_across_designs_within_each_city():
    # seeds converging at very different blocks: rl's own slot is uncertain in every city, its gain
    # over a design shifted by whole blocks is the shift in every resample of the seeds
    effects = city_effects_table(stepping({"rl": T_RL, "enhanced_plos": T_RL - 10, "enhanced_los": T_RL - 8},
                                          seed_offsets=np.arange(S) * 2), DURATIONS, BLOCK, CFG,
                                 np.random.default_rng(0))
    one = effects[effects.claim_id == 1]
    assert (one.ci_high - one.ci_low >= 40).all()
    two, three = effects[effects.claim_id == 2], effects[effects.claim_id == 3]
    assert (two.effect == 80).all() and (two.ci_low == 80).all() and (two.ci_high == 80).all()
    assert (three.effect == 20).all() and (three.ci_low == 20).all() and three.holds.all()


def test_windows_must_be_whole_blocks():
    with pytest.raises(ValueError, match="moving_average_slots"):
        table(ensemble(), cfg={**CFG, "moving_average_slots": 55})


# -- one city: the single-city table of evaluate_claims ---------------------------------------------


def test_one_city_reduces_to_the_single_city_claims():
    rng = np.random.default_rng(3)
    oracle = 3.0 + rng.normal(0, 0.1, (S, 1)) + rng.normal(0, 0.05, (S, BLOCKS))  # (S, blocks)
    ramp = {"rl": 40, "enhanced_plos": 15, "enhanced_los": 25}
    rates = {p: oracle * (0.7 + 0.25 * np.minimum(np.arange(BLOCKS) / t, 1)) + rng.normal(0, 0.05, (S, BLOCKS))
             for p, t in ramp.items()}
    rates.update(oracle=oracle, heuristic=0.8 * oracle, static_best=0.85 * oracle, random=0.5 * oracle)
    rates = {p: r.astype(np.float32) for p, r in rates.items()}
    los_users = rng.integers(1, 4, (S, BLOCKS * BLOCK)).astype(np.int8)
    los_users = np.repeat(los_users[:, ::BLOCK], BLOCK, axis=1)  # constant within a block
    runs = {p: {"rate": np.repeat(r, BLOCK, axis=1), "los_users": los_users} for p, r in rates.items()}
    single = evaluate_claims(runs, {"paper": runs["enhanced_plos"]}, DURATIONS, CFG, np.random.default_rng(0), 3)
    majority = (los_users[:, ::BLOCK] >= 2).astype(np.float32)[None]
    ens = table(summarise({p: r[None] for p, r in rates.items()}, majority=majority))
    single, ens = single.set_index("claim_id"), ens.set_index("claim_id")
    assert (ens.claim[:7] == single.claim[:7]).all()
    for cid in (5, 7, 9, 10, 11):  # throughput: same values, same t-based per-city verdicts
        assert ens.metric[cid] == single.metric[cid]
        assert ens.value[cid] == pytest.approx(single.value[cid], abs=1e-5)  # float32 sums in another order
        assert ens.share_of_cities_holding[cid] == single.holds[cid]
    for cid in (1, 2, 3):  # convergence: equal up to block resolution
        assert abs(ens.value[cid] - single.value[cid]) <= 2 * BLOCK
    assert ens.value[4] == pytest.approx(single.value[4], abs=0.02)
    assert (ens.holds[:7] == single.holds[:7]).all()


# -- the per-city and the regime-map tables ---------------------------------------------------------


def test_city_effects_table_carries_each_citys_effect_and_properties():
    effect = np.where(np.arange(B) % 2, -0.5, 1.0)
    summaries = ensemble(enhanced_plos=blocks(effect[:, None, None], wobble=1))
    effects = city_effects_table(summaries, DURATIONS, BLOCK, CFG, np.random.default_rng(0))
    assert tuple(effects.columns) == CITY_COLUMNS
    assert len(effects) == B * 24  # no learning sweep: no claim 8
    seven = effects[effects.claim_id == 7].reset_index(drop=True)
    assert seven.effect.to_numpy() == pytest.approx(effect)
    assert (seven.holds == (effect > 0)).all() and (seven.unit == "bps/Hz").all()
    assert (seven.los_share == summaries["los_share"]).all() and (seven.city == np.arange(B)).all()
    assert set(effects[effects.claim_id == 1].unit) == {"slots"}


def test_regime_map_table_has_the_papers_claims_per_level():
    levels = {0.1: ensemble(enhanced_plos=blocks(0.25, wobble=1)), 0.5: ensemble(enhanced_plos=blocks(-0.25, wobble=1))}
    regime = regime_map_table(levels, DURATIONS, BLOCK, CFG, np.random.default_rng(0))
    assert regime.columns[0] == "alpha" and "definition" not in regime.columns
    assert {"unit", "mean_los_share", "mean_built_share", "share_of_cities_holding"} <= set(regime.columns)
    assert regime.groupby("alpha").claim_id.apply(list).tolist() == [list(range(1, 8))] * 2  # no sweep: no claim 8
    seven = regime[regime.claim_id == 7].set_index("alpha")
    assert seven.holds.tolist() == [True, False] and seven.share_of_cities_holding.tolist() == [1, 0]
    assert isinstance(pd.DataFrame.to_csv(regime), str)


def test_tables_render_the_share_of_cities_holding():
    from uavmaneuver.tables import claims_to_latex, claims_to_markdown

    df = table(ensemble(enhanced_plos=blocks(0.25, wobble=1)))
    markdown = claims_to_markdown(df).splitlines()
    assert markdown[0].endswith("| verdict | source | cities holding (95% CI) |")
    assert markdown[2 + 6].endswith("| holds | paper | 1 [0.676, 1] of 8 |")  # claim 7
    body = claims_to_latex(df).split(r"\endlastfoot", 1)[1]
    assert all(line.count(" & ") == 7 for line in body.splitlines() if line.endswith("\\\\"))
