"""evaluate_ensemble_claims on synthetic city ensembles whose answers are known by construction.

Rates are dyadic fractions, so float32 block means and prefix means are exact. Every city has its
own level and every seed its own channel quality, shared by the policies (common random
numbers); paired differences keep only the effect and the noise put in on purpose: WOBBLE, a
per-seed term of mean 0, and a per-city effect where cities are meant to differ.
"""

import logging

import numpy as np
import pandas as pd
import pytest

from uavmaneuver.analysis import convergence_claims, paper_claims, pooling, verdicts
from uavmaneuver.analysis.ensemble_claims import (
    CITY_COLUMNS,
    COLUMNS,
    city_effects_table,
    evaluate_city_claims,
    evaluate_ensemble_claims,
    regime_map_table,
)
from uavmaneuver.analysis.paper_claims import holds_at as _holds_at
from uavmaneuver.analysis.stats import mean_ci
from uavmaneuver.names import LEARNERS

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
    return {r.claim_id: r for r in table(summaries, **kwargs).itertuples()}


def test_columns_ids_and_sources():
    df = table(ensemble(**{"sweep.fast": blocks(-1), "sweep.paper": blocks(0)}))
    assert tuple(df.columns) == COLUMNS
    # 10 claims with the parts of 5 and 6 after them, regrets against oracle (4 learners, heuristic,
    # static_best, random: 11-17) and static_best (heuristic, random: 18-19; the learners' are
    # claim 10's pairs), then the fitted expert against the plos and the los expert (20-21)
    assert df.claim_id.tolist() == ["1", "2", "3", "4", "5", "5a", "5b", "6", "6a", "6b", *map(str, range(7, 22))]
    df = df.set_index("claim_id")
    assert (df.source == ["paper"] * 12 + ["ours"] * 13).all()
    assert (df.kind == ["claim"] * 12 + ["sanity", "finding"] + ["sanity"] * 7 + ["finding"] * 4).all()
    assert (df.n_cities == B).all() and (df.n_seeds == S).all()
    assert "(fast)" in df.metric["8"]  # sweep.paper is enhanced_plos itself, not a set to beat
    over_durations = ["5", "5a", "5b", "6", "6a"]
    assert df.holds_at[over_durations].all() and not df.holds_at.drop(over_durations).any()
    assert df.metric["20"] == "paired gain enhanced_fitted - enhanced_plos over the horizon, bps/Hz"
    assert df.metric["18"] == "regret of heuristic against static_best, bps/Hz"


def test_a_claim_true_in_every_city():
    row = rows(ensemble(enhanced_plos=blocks(0.25, wobble=1)))["7"]
    assert row.holds and row.value == pytest.approx(0.25)
    assert 0 < row.ci_low <= row.value <= row.ci_high
    assert row.share_of_cities_holding == 1 and row.share_ci_high == 1 and 0.6 < row.share_ci_low < 0.7


def test_a_claim_true_in_no_city():
    row = rows(ensemble(enhanced_plos=blocks(-0.25, wobble=1)))["7"]
    assert not row.holds and row.ci_high < 0
    assert row.share_of_cities_holding == 0 and row.share_ci_low == 0 and row.share_ci_high < 0.4


def test_a_claim_true_in_half_the_cities_pools_over_cities():
    effect = np.where(np.arange(B) % 2, -0.5, 1.0)[:, None, None]  # (B, 1, 1): +1 or -1/2
    summaries = ensemble(enhanced_plos=blocks(effect, wobble=1))
    row = rows(summaries)["7"]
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
    row = rows(ensemble(heuristic=heuristic))["5"]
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
CITY_KEYS = ("cities", "los_share", "heuristic_no_los_share", "built_share")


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
    assert r["1"].value == 10 * (T_RL.mean() + 4) == 415
    assert r["1"].ci_low < r["1"].value < r["1"].ci_high and 240 <= r["1"].ci_low and r["1"].ci_high <= 590
    assert r["1"].share_of_cities_holding == 6 / 8  # 240 and 290 lie below the band [300, 600]
    # claim 2: the slower design in the pooled mean (both gain 100 slots on average); every city holds
    assert r["2"].value == 100 and r["2"].ci_high == 100 and r["2"].ci_low > 0 and r["2"].holds
    assert r["2"].share_of_cities_holding == 1
    # claim 3: los - plos is +50 slots in even cities, -50 in odd ones
    assert r["3"].value == 0 and r["3"].ci_low < 0 < r["3"].ci_high and not r["3"].holds
    assert r["3"].share_of_cities_holding == 0.5


def test_convergence_is_paired_across_designs_within_each_city():
    # seeds converging at very different blocks: rl's own slot is uncertain in every city, its gain
    # over a design shifted by whole blocks is the shift in every resample of the seeds
    effects = city_effects_table(stepping({"rl": T_RL, "enhanced_plos": T_RL - 10, "enhanced_los": T_RL - 8},
                                          seed_offsets=np.arange(S) * 2), DURATIONS, BLOCK, CFG,
                                 np.random.default_rng(0))
    one = effects[effects.claim_id == "1"]
    assert (one.ci_high - one.ci_low >= 40).all()
    two, three = effects[effects.claim_id == "2"], effects[effects.claim_id == "3"]
    assert (two.effect == 80).all() and (two.ci_low == 80).all() and (two.ci_high == 80).all()
    assert (three.effect == 20).all() and (three.ci_low == 20).all() and three.holds.all()


def test_windows_must_be_whole_blocks():
    with pytest.raises(ValueError, match="moving_average_slots"):
        table(ensemble(), cfg={**CFG, "moving_average_slots": 55})


# -- one city: the illustrative table is this engine on one city's per-slot runs ---------------------


def one_city_rates(rng):
    """(S, blocks) block rates of one city whose designs ramp up to different levels, and per-slot
    runs constant within each block (so that block and slot summaries agree)."""
    oracle = 3.0 + rng.normal(0, 0.1, (S, 1)) + rng.normal(0, 0.05, (S, BLOCKS))  # (S, blocks)
    ramp = {"rl": 40, "enhanced_plos": 15, "enhanced_los": 25}
    rates = {p: oracle * (0.7 + 0.25 * np.minimum(np.arange(BLOCKS) / t, 1)) + rng.normal(0, 0.05, (S, BLOCKS))
             for p, t in ramp.items()}
    rates.update(oracle=oracle, heuristic=0.8 * oracle, static_best=0.85 * oracle, random=0.5 * oracle)
    rates = {p: r.astype(np.float32) for p, r in rates.items()}
    los_users = np.repeat(rng.integers(1, 4, (S, BLOCKS)).astype(np.int8), BLOCK, axis=1)  # (S, N)
    runs = {p: {"rate": np.repeat(r, BLOCK, axis=1), "los_users": los_users} for p, r in rates.items()}
    return rates, runs, (los_users[:, ::BLOCK] >= 2).astype(np.float32)[None]


def test_one_city_from_per_slot_runs_equals_its_block_summaries():
    rates, runs, majority = one_city_rates(np.random.default_rng(3))
    city = evaluate_city_claims(runs, {"paper": runs["enhanced_plos"]}, DURATIONS, CFG, np.random.default_rng(0), 3)
    blocks_table = table(summarise({p: r[None] for p, r in rates.items()}, majority=majority))
    city, blocks_table = city.set_index("claim_id"), blocks_table.set_index("claim_id")
    assert list(city.index) == list(blocks_table.index)
    assert (city.claim == blocks_table.claim).all() and (city.holds_at == blocks_table.holds_at).all()
    # throughput: the same values and, the bootstraps drawing the same seeds, the same CIs
    for cid in ("5", "5a", "5b", "6", "6a", "6b", "7", "9", "10", "11"):
        assert city.metric[cid] == blocks_table.metric[cid]
        for col in ("value", "ci_low", "ci_high"):
            assert city[col][cid] == pytest.approx(blocks_table[col][cid], abs=1e-5)
    for cid in ("1", "2", "3"):  # convergence: at slot resolution, equal up to a block
        assert abs(city.value[cid] - blocks_table.value[cid]) <= 2 * BLOCK
    assert (city.n_seeds == S).all()


def test_one_city_pooled_cis_are_its_seed_bootstrap():
    # one city whose seeds converge 0 ... 14 blocks apart: its convergence slots are uncertain
    one = {k: v[:1] if k.startswith(("prefix", "blocks", "majority")) or k in CITY_KEYS else v
           for k, v in stepping({"rl": T_RL, "enhanced_plos": T_RL - 10, "enhanced_los": T_RL - 5},
                                seed_offsets=np.arange(S) * 2).items()}
    pooled = table(one).set_index("claim_id")
    own = city_effects_table(one, DURATIONS, BLOCK, CFG, np.random.default_rng(0)).set_index("claim_id")
    assert pooled.ci_high["1"] - pooled.ci_low["1"] >= 40  # not the point a bootstrap over one city gives
    for cid in ("1", "2", "3"):
        assert (pooled.ci_low[cid], pooled.ci_high[cid]) == (own.ci_low[cid], own.ci_high[cid])
    assert "bootstrap over seeds" in pooled.definition["1"] and "over cities" not in pooled.definition["1"]
    assert "bootstrap over seeds" in pooled.definition["7"] and (pooled.n_cities == 1).all()


# -- the per-city and the regime-map tables ---------------------------------------------------------


def test_city_effects_table_carries_each_citys_effect_and_properties():
    effect = np.where(np.arange(B) % 2, -0.5, 1.0)
    summaries = ensemble(enhanced_plos=blocks(effect[:, None, None], wobble=1))
    effects = city_effects_table(summaries, DURATIONS, BLOCK, CFG, np.random.default_rng(0))
    assert tuple(effects.columns) == CITY_COLUMNS
    assert len(effects) == B * 24  # no learning sweep: no claim 8; the parts of 5 and 6
    seven = effects[effects.claim_id == "7"].reset_index(drop=True)
    assert seven.effect.to_numpy() == pytest.approx(effect)
    assert (seven.holds == (effect > 0)).all() and (seven.unit == "bps/Hz").all()
    assert (seven.los_share == summaries["los_share"]).all() and (seven.city == np.arange(B)).all()
    assert set(effects[effects.claim_id == "1"].unit) == {"slots"}


def test_regime_map_table_has_the_papers_claims_per_level():
    levels = {0.1: ensemble(enhanced_plos=blocks(0.25, wobble=1)), 0.5: ensemble(enhanced_plos=blocks(-0.25, wobble=1))}
    regime = regime_map_table(levels, DURATIONS, BLOCK, CFG, np.random.default_rng(0))
    assert regime.columns[0] == "alpha" and "definition" not in regime.columns
    assert {"unit", "mean_los_share", "mean_built_share", "share_of_cities_holding"} <= set(regime.columns)
    paper = ["1", "2", "3", "4", "5", "5a", "5b", "6", "6a", "6b", "7"]  # no sweep: no claim 8
    assert regime.groupby("alpha").claim_id.apply(list).tolist() == [paper] * 2
    seven = regime[regime.claim_id == "7"].set_index("alpha")
    assert seven.holds.tolist() == [True, False] and seven.share_of_cities_holding.tolist() == [1, 0]
    assert isinstance(pd.DataFrame.to_csv(regime), str)


def test_tables_render_the_share_of_cities_holding():
    from uavmaneuver.report.tables import claims_to_latex, claims_to_markdown

    df = table(ensemble(enhanced_plos=blocks(0.25, wobble=1)))
    markdown = claims_to_markdown(df).splitlines()
    assert markdown[0].endswith("| verdict | kind | censored | cities in its direction (95% CI) | "
                                "cities holding (95% CI) | cities refuted (95% CI) |")
    assert markdown[2 + 10].startswith("| 7 |")
    assert markdown[2 + 10].endswith("| holds | claim |  | 1 [0.676, 1] of 8 | 1 [0.676, 1] of 8 | 0 [0, 0.324] of 8 |")
    body = claims_to_latex(df).split(r"\endlastfoot", 1)[1]
    assert all(line.count(" & ") == 7 for line in body.splitlines() if line.endswith("\\\\"))


# -- every verdict rule against known answers; wrong variants of the rules are caught ---------------
#
# Each check builds the smallest ensemble whose verdict a subtly wrong rule would get wrong, and
# asserts the right one. known_answer_failures() runs them all; the planted-bug test swaps one rule
# of the engine for a plausible wrong variant and requires a check to notice.


def check_deciding_pair():
    """Claims over all pairs are decided by the pair whose CI reaches lowest, not the lowest mean."""
    # paper's set minus "tight": 0.25 + a small per-seed noise; minus "wide": mean 0.5, +1.5 or -0.5
    # by city and +-2 by seed, so its CI reaches far lower, pooled and in every city
    wide = np.where(ODD, -0.5, 1.5)[:, None, None]
    r = rows(ensemble(**{"sweep.tight": blocks(-0.25, wobble=1), "sweep.wide": blocks(-wide, wobble=32)}))["8"]
    assert "(wide)" in r.metric and r.value == pytest.approx(0.5), r.metric
    assert r.ci_low < 0 and not r.holds
    assert r.share_of_cities_holding == 0  # in the +1.5 cities too: +-2 per seed reaches below 0.25 - 1/16


def check_strict_threshold():
    """A CI whose lower bound sits exactly on the threshold does not hold."""
    r = rows(ensemble())["7"]  # the two experts alike: every paired difference is exactly 0
    assert (r.value, r.ci_low, r.ci_high) == (0, 0, 0)
    assert not r.holds and r.share_of_cities_holding == 0
    shares = rows(summarise({**{p: blocks(v) for p, v in DEFAULT.items()}}, majority=np.full((B, S, BLOCKS), 0.5)))
    assert shares["4"].ci_low == 0.5 and not shares["4"].holds


def check_band():
    """Claim 1, stated as a band, holds only when its whole CI lies inside the band [300, 600]."""
    for slots, holds in (((380, 700), False), ((200, 560), False), ((400, 500), True)):
        t = np.where(ODD, slots[1], slots[0]) // BLOCK - 4  # converged at block t + 4
        r = rows(stepping({"rl": t, "enhanced_plos": t - 10, "enhanced_los": t - 10}))["1"]
        assert r.value == np.mean(slots) and 300 <= r.value <= 600
        assert bool(r.holds) is holds, (slots, r.ci_low, r.ci_high)
        if not holds:  # one bound inside the band, the other outside
            assert (r.ci_low >= 300) != (r.ci_high <= 600), (slots, r.ci_low, r.ci_high)


def check_shrink_direction():
    """Claim 6b ("most for short durations") holds when the gain at the shortest duration exceeds
    that at the longest, and not the other way round."""
    short_slow = blocks(-0.25, wobble=1) - np.where(np.arange(BLOCKS) < 10, 0.5, 0.0)  # rl worse over N = 100
    late_slow = blocks(-0.25, wobble=1) - np.where(np.arange(BLOCKS) >= 50, 0.5, 0.0)  # rl worse late
    shrinking = rows(ensemble(rl=short_slow.astype(np.float32)))
    assert shrinking["6b"].holds and shrinking["6b"].value == pytest.approx(0.75 - 0.3)
    growing = rows(ensemble(rl=late_slow.astype(np.float32)))
    assert not growing["6b"].holds and growing["6b"].value == pytest.approx(0.25 - 0.5)
    assert growing["6a"].holds and not growing["6"].holds  # each design still beats rl everywhere


def check_post_convergence():
    """Claim 4's share of post-convergence blocks counts the block of the convergence slot."""
    t = np.full(B, 20)  # every design converges in block 24
    summaries = stepping({"rl": t, "enhanced_plos": t, "enhanced_los": t})
    majority = np.ones((B, S, BLOCKS), np.float32)
    majority[..., 24] = 0  # no majority in LoS in the convergence block only
    for p in LEARNERS:
        summaries[f"majority__{p}"] = majority
    r = rows(summaries)["4"]
    assert r.value == pytest.approx(75 / 76)  # blocks 24 ... 99, one of them without


def check_parts_and_parent():
    """A conjunctive claim holds exactly when each part does; its numbers are its deciding part's."""
    level = blocks(-0.25, wobble=1)
    t = rows(ensemble(rl=level, heuristic=level))  # rl exactly as the heuristic, the enhanced designs better
    assert not t["5a"].holds and t["5a"].holds_at == "none" and t["5a"].share_of_cities_holding == 0
    assert t["5b"].holds and t["5b"].holds_at == "N >= 100" and t["5b"].share_of_cities_holding == 1
    assert not t["5"].holds and t["5"].share_of_cities_holding == 0
    assert (t["5"].value, t["5"].ci_low, t["5"].ci_high) == (t["5a"].value, t["5a"].ci_low, t["5a"].ci_high)
    assert "(rl - heuristic" in t["5a"].metric and "(enhanced_" in t["5b"].metric
    # each enhanced design beats rl by the same 0.25 at every duration: 6a holds, 6b (a larger gain
    # at the shortest duration) does not, and neither does claim 6
    assert t["6a"].holds and not t["6b"].holds and t["6b"].value == 0 and not t["6"].holds
    assert t["6"].share_of_cities_holding == 0 < t["6a"].share_of_cities_holding
    assert (t["6"].value, t["6"].ci_low, t["6"].ci_high) == (t["6a"].value, t["6a"].ci_low, t["6a"].ci_high)


KNOWN_ANSWERS = (check_deciding_pair, check_strict_threshold, check_band, check_shrink_direction,
                 check_post_convergence, check_parts_and_parent)


def known_answer_failures():
    """Names of the known-answer checks that fail, with their messages."""
    failures = []
    for check in KNOWN_ANSWERS:
        try:
            check()
        except AssertionError as error:
            failures.append(f"{check.__name__}: {error}")
    return failures


def test_every_verdict_rule_gives_its_known_answer():
    assert known_answer_failures() == []


PLANTED = {
    "the lowest mean decides": (pooling, "deciding", lambda mean, low, high=None, side="above", axis=0:
                                np.argmin(np.asarray(mean), axis=axis), "check_deciding_pair"),
    ">= for >": (verdicts, "above", lambda low, threshold=0.0: np.asarray(low) >= threshold, "check_strict_threshold"),
    "band: the lower bound only": (convergence_claims, "inside", lambda low, high, band: band[0] <= low, "check_band"),
    "band: an overlap is enough": (convergence_claims, "inside",
                                   lambda low, high, band: (band[0] <= high) & (low <= band[1]), "check_band"),
    "band: the point value": (convergence_claims, "inside",
                              lambda low, high, band: (band[0] <= (low + high) / 2) & ((low + high) / 2 <= band[1]),
                              "check_band"),
    "shrink reversed": (paper_claims, "shrink", lambda gain, short, long_: gain[..., long_] - gain[..., short],
                        "check_shrink_direction"),
    "convergence block excluded": (paper_claims, "from_convergence",
                                   lambda n_blocks, start: np.arange(n_blocks) > np.asarray(start)[..., None],
                                   "check_post_convergence"),
}


@pytest.mark.parametrize("bug", PLANTED)
def test_a_planted_bug_in_a_verdict_rule_is_caught(monkeypatch, bug):
    module, rule, wrong, check = PLANTED[bug]
    monkeypatch.setattr(module, rule, wrong)
    failures = known_answer_failures()
    assert any(f.startswith(check + ":") for f in failures), failures


def test_durations_past_the_horizon_are_dropped_with_a_note(caplog):
    summaries = ensemble()
    expected = table(summaries)
    with caplog.at_level(logging.INFO, logger="uavmaneuver"):
        dropped = table(summaries, durations=DURATIONS + [2000])  # summaries without the extra duration
    pd.testing.assert_frame_equal(dropped, expected)
    assert "[2000] lie past the horizon (1000 slots)" in caplog.text
    extra = {k: np.concatenate([v, v[..., -1:]], axis=-1) if k.startswith("prefix__") else v
             for k, v in summaries.items()}  # summaries with a column for it
    pd.testing.assert_frame_equal(table(extra, durations=DURATIONS + [1200]), expected)
    with pytest.raises(ValueError, match="the last must be the horizon"):
        table({k: v[..., :-1] if k.startswith("prefix__") else v for k, v in summaries.items()},
              durations=DURATIONS[:-1])


def test_a_design_not_converged_by_the_horizon_is_measured_on_its_last_block(caplog):
    t = np.full(B, 20)
    summaries = stepping({"rl": np.full(B, 96), "enhanced_plos": t, "enhanced_los": t})  # rl still rising at the end
    majority = np.zeros((B, S, BLOCKS), np.float32)
    majority[..., -1] = 1  # a majority in LoS in the last block only
    for p in LEARNERS:
        summaries[f"majority__{p}"] = majority
    with caplog.at_level(logging.INFO, logger="uavmaneuver"):
        effects = city_effects_table(summaries, DURATIONS, BLOCK, CFG, np.random.default_rng(0))
    four = effects[effects.claim_id == "4"]
    assert (four.metric.str.contains(r"\(enhanced_")).all()  # rl's last block alone: share 1
    assert "rl in 8 of 8 cities, not converged by the horizon" in caplog.text
