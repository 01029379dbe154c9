"""Inference over the joint multiverse (docs/preregistration.md, "Across the joint multiverse, per
claim"): every specification's city effects from the one evaluation of its claims, the joint null
test and the decision sensitivity, on known answers."""

import logging

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from uavmaneuver.analysis.claims import Rule
from uavmaneuver.analysis.ensemble_claims import city_effects_table, claims_and_pairs, claims_pairs_and_cities
from uavmaneuver.analysis.multiverse import Choices, Specification, claims_settings, specification_table
from uavmaneuver.analysis.multiverse_cities import CITY_EFFECT_COLUMNS, specification_tables
from uavmaneuver.analysis.multiverse_inference import (
    RESIDUAL,
    SENSITIVITY_COLUMNS,
    decision_sensitivity,
    joint_null_test,
    null_shift,
    null_test_table,
    null_wording,
    reading_codes,
    t_holds,
    variance_shares,
)
from uavmaneuver.core.streams import stream

CFG = {"convergence_tolerance": 0.05, "final_window_slots": 200, "rl_convergence_band_slots": [300, 600],
       "bootstrap_resamples": 40, "moving_average_slots": 50}
POLICIES = ("rl", "enhanced_plos", "enhanced_los", "enhanced_fitted", "heuristic", "oracle", "static_best", "random")


def summaries(n_cities=4, n_seeds=3, n_blocks=100, block=10, durations=(100, 500, 1000), seed=0):
    """Cities with their own levels and noisy curves, every policy of the engine, a learning sweep."""
    g = np.random.default_rng(seed)
    s = {"cities": np.arange(n_cities), "seeds": np.arange(n_seeds), "durations": np.array(durations),
         "block_slots": np.int64(block), "los_share": np.linspace(0.2, 0.8, n_cities),
         "heuristic_no_los_share": np.linspace(0.5, 0.1, n_cities), "built_share": np.linspace(0.6, 0.1, n_cities)}
    rise = 1 - np.exp(-np.arange(n_blocks) / g.uniform(5, 40, (n_cities, 1, 1)))  # (B, 1, blocks)
    for i, p in enumerate((*POLICIES, "sweep.alpha0.1")):
        curve = (1 + i / 8) * rise + 0.05 * g.normal(size=(n_cities, n_seeds, n_blocks))
        s[f"blocks__{p}"] = curve.astype(np.float32)
        s[f"majority__{p}"] = g.uniform(0.3, 0.9, (n_cities, n_seeds, n_blocks)).astype(np.float32)
        means = np.cumsum(curve, axis=-1) / np.arange(1, n_blocks + 1)
        s[f"prefix__{p}"] = means[..., [n // block - 1 for n in durations]]
    return s


# --- step 1: the city effects beside the claims, from one evaluation ------------------------------------


def test_one_evaluation_gives_the_claims_pairs_and_city_effects():
    s = summaries()
    claims, pairs, cities = claims_pairs_and_cities(s, [100, 500, 1000], 10, CFG, np.random.default_rng(4))
    alone_claims, alone_pairs = claims_and_pairs(s, [100, 500, 1000], 10, CFG, np.random.default_rng(4))
    pd.testing.assert_frame_equal(claims, alone_claims)
    pd.testing.assert_frame_equal(pairs, alone_pairs)
    pd.testing.assert_frame_equal(cities, city_effects_table(s, [100, 500, 1000], 10, CFG, np.random.default_rng(4)))
    assert len(cities) == 4 * len(claims) and cities.effect.notna().all()


def test_every_specification_keeps_its_city_effects_under_its_own_readings():
    """The rows are specification_table's; each specification's city effects are the engine's under
    its analysis readings (a changed smoothing window moves the convergence slots)."""
    choices = Choices({}, {"figures.moving_average_slots": (50, 100), "claims.convergence_tolerance": (0.05, 0.1)},
                      {}, {})
    specs = [Specification("joint", (("figures.moving_average_slots", w), ("claims.convergence_tolerance", 0.05)))
             for w in (50, 100)]
    config = {"claims": {k: v for k, v in CFG.items() if k != "moving_average_slots"},
              "figures": {"moving_average_slots": 50}}
    s = summaries(seed=1)
    rows, cities = specification_tables(specs, lambda spec: s, choices, config, lambda: stream(3, "claims", "boot"))
    pd.testing.assert_frame_equal(rows, specification_table(specs, lambda spec: s, choices, config,
                                                            lambda: stream(3, "claims", "boot")))
    assert tuple(cities.columns) == CITY_EFFECT_COLUMNS
    for spec in specs:
        own = city_effects_table(s, [100, 500, 1000], 10, claims_settings(config, spec, choices),
                                 stream(3, "claims", "boot"))
        mine = cities[cities.spec_id == spec.spec_id].reset_index(drop=True)
        pd.testing.assert_frame_equal(mine[["claim_id", "city", "effect", "verdict"]],
                                      own[["claim_id", "city", "effect", "verdict"]].astype({"claim_id": str}))
        assert set(mine.design) == {"joint"}
    one = cities[cities.claim_id == "1"].groupby("spec_id").effect.apply(list)
    assert one[specs[0].spec_id] != one[specs[1].spec_id]


# --- step 2: the t rule, the shift and the joint null test ----------------------------------------------


def brute_t(values, rule):
    """The t rule city row by city row with scipy's t quantile."""
    out = []
    for row in np.reshape(values, (-1, np.shape(values)[-1])):
        half = sps.t.ppf(0.975, len(row) - 1) * row.std(ddof=1) / np.sqrt(len(row))
        low, high = row.mean() - half, row.mean() + half
        if rule.band is not None:
            out.append(rule.band[0] <= low and high <= rule.band[1])
        else:
            out.append(low > rule.threshold if rule.side == "above" else high < rule.threshold)
    return np.reshape(out, np.shape(values)[:-1])


@pytest.mark.parametrize("rule", [Rule(), Rule(0.5), Rule(0.2, "below"), Rule(band=(-0.5, 2.0))])
def test_the_t_rule_is_the_t_interval_over_cities(rule):
    g = np.random.default_rng(2)
    values = g.uniform(-1, 2, (50, 1)) + g.normal(0, 0.6, (50, 6))
    found = t_holds(values, rule)
    assert (found == brute_t(values, rule)).all() and 0 < found.sum() < 50


def test_the_null_puts_each_specifications_mean_on_the_threshold_or_the_nearer_band_edge():
    values = np.array([[1.0, 2.0, 6.0], [4.0, 5.0, 6.0], [-3.0, -1.0, 1.0]])
    assert null_shift(values, Rule(0.5)).mean(axis=1) == pytest.approx([0.5] * 3)
    assert np.diff(null_shift(values, Rule(0.5)) - values, axis=1) == pytest.approx(np.zeros((3, 2)))  # one constant
    band = null_shift(values, Rule(band=(0.0, 4.0)))
    assert band.mean(axis=1) == pytest.approx([4.0, 4.0, 0.0])  # means 3, 5 and -1: the nearer edges


def test_the_p_value_counts_the_draws_as_registered():
    """Brute force: the same draws of cities (one per draw for every specification), every
    specification judged on its own, and (1 + draws at least as many as the data) / (1 + draws)."""
    g = np.random.default_rng(5)
    values = 0.6 + 0.4 * g.normal(size=(1, 6)) + 0.4 * g.normal(size=(7, 6))
    holding, p, counts = joint_null_test({"7": values}, {"7": Rule(0.1)}, 60, stream(9, "test"))
    draws = stream(9, "test").integers(0, 6, size=(60, 6))
    shifted = values - values.mean(axis=1, keepdims=True) + 0.1
    brute = np.array([sum(brute_t(shifted[s, d], Rule(0.1)) for s in range(7)) for d in draws])
    assert (counts == brute).all()
    assert holding == brute_t(values, Rule(0.1)).sum() and 0 < holding < 7
    assert p == (1 + np.sum(brute >= holding)) / 61


def correlated(g, n_specs, n_cities, effect=0.0, rho=0.5):
    """City effects of `n_specs` specifications sharing their cities: a city's own term (weight rho)
    is common to every specification; true mean `effect`."""
    return effect + np.sqrt(rho) * g.normal(size=(1, n_cities)) + np.sqrt(1 - rho) * g.normal(size=(n_specs, n_cities))


def test_a_planted_effect_is_found():
    g = np.random.default_rng(11)
    holding, p, counts = joint_null_test({"7": correlated(g, 20, 8, effect=1.5)}, {"7": Rule()}, 200, stream(1, "a"))
    assert holding >= 15 and p < 0.01 and counts.max() < holding
    holding, p, _ = joint_null_test({"7": correlated(g, 20, 8, effect=-1.5)}, {"7": Rule()}, 200, stream(1, "a"))
    assert holding == 0 and p == 1


def null_p_values(n_specs, n_cities, rho, seeds=200):
    """The p-values of `seeds` data sets without an effect (true mean on the threshold)."""
    out = []
    for seed in range(seeds):
        g = np.random.default_rng([7, seed])
        out.append(joint_null_test({"7": correlated(g, n_specs, n_cities, rho=rho)}, {"7": Rule()}, 100,
                                   np.random.default_rng([7, seed, 1]))[1])
    return np.array(out)


@pytest.mark.parametrize("n_specs, n_cities, rho", [(20, 8, 0.5), (20, 8, 0.9), (20, 50, 0.5)])
def test_without_an_effect_the_test_rejects_no_more_often_than_its_level(n_specs, n_cities, rho):
    """Over 200 data sets without an effect, the share of p-values below 0.05 and below 0.2 is
    within the binomial bound of its level above (99.9%), and the p-values are not stuck at 1.
    The count of specifications holding is discrete and 0 in most null data sets (then p = 1),
    so the p-value is super-uniform: the test is valid and conservative, not exactly uniform."""
    p = null_p_values(n_specs, n_cities, rho)
    for level in (0.05, 0.2):
        assert np.mean(p < level) <= sps.binom.ppf(0.999, len(p), level) / len(p), (level, np.mean(p < level))
    assert np.mean(p < 0.2) >= 0.04 and np.mean(p == 1) < 0.95


def joint_cities(effects):
    """A city-effects table of the joint design from {claim_id: (S, C) array}."""
    frames = []
    for claim, values in effects.items():
        s, c = np.meshgrid(np.arange(values.shape[0]), np.arange(values.shape[1]), indexing="ij")
        frames.append(pd.DataFrame({"spec_id": [f"spec-{i:02d}" for i in s.ravel()], "claim_id": claim,
                                    "city": 100 + c.ravel(), "effect": values.ravel()}))
    return pd.concat(frames, ignore_index=True)


def test_a_conjunction_holds_where_each_part_holds():
    """5a holds in specifications 0-5, 5b in 3-9 (by the t rule): claim 5 in 3, 4 and 5."""
    spread = np.array([-0.1, 0.1, -0.05, 0.05, 0.0, 0.02])
    good, bad = 1.0 + spread, -1.0 + spread
    effects = {"5a": np.array([good] * 6 + [bad] * 4), "5b": np.array([bad] * 3 + [good] * 7)}
    table = null_test_table(joint_cities(effects), CFG, 1, ["5", "5a", "5b", "8"]).set_index("claim_id")
    assert table.joint_holding_t.tolist()[:3] == [3, 6, 7]
    assert pd.isna(table.joint_holding_t["8"]) and np.isnan(table.joint_null_p["8"])  # no joint effects
    assert 0 < table.joint_null_p["5"] <= 1


def test_the_draws_come_from_the_claims_named_stream_not_the_tables_order():
    g = np.random.default_rng(3)
    effects = {"7": correlated(g, 10, 8, effect=0.6), "9": correlated(g, 10, 8, effect=0.6)}
    cities = joint_cities(effects)
    once = null_test_table(cities, CFG, 5, ["7", "9"])
    shuffled = cities.sample(frac=1, random_state=0)
    pd.testing.assert_frame_equal(once, null_test_table(shuffled, CFG, 5, ["7", "9"]))
    assert once.joint_null_p.tolist() != null_test_table(cities, CFG, 6, ["7", "9"]).joint_null_p.tolist()
    alone = null_test_table(cities[cities.claim_id == "9"], CFG, 5, ["9"])
    assert alone.joint_null_p.iloc[0] == once.joint_null_p.iloc[1]  # another claim moves no claim's draws
    twins = null_test_table(joint_cities({"7": effects["9"], "9": effects["9"]}), CFG, 5, ["7", "9"])
    assert twins.joint_null_p.iloc[0] != twins.joint_null_p.iloc[1]  # each claim has its own draws


def test_the_band_claim_is_tested_against_its_nearer_edge():
    """Claim 1's band [300, 600]: specifications well inside it hold; under the null the effects
    sit on an edge, so they seldom do."""
    g = np.random.default_rng(8)
    table = null_test_table(joint_cities({"1": 450 + 20 * correlated(g, 12, 8)}), CFG, 2, ["1"])
    assert table.joint_holding_t.iloc[0] == 12 and table.joint_null_p.iloc[0] < 0.05


def test_the_null_wording_is_the_registered_one():
    assert null_wording(0.049) == "more joint readings hold than if it had no effect"
    assert null_wording(0.05) == null_wording(1.0) == "no more joint readings hold than if it had no effect"


# --- step 2: the decision sensitivity -------------------------------------------------------------------


def factorial(*levels):
    """Codes of a full factorial design over choices with the given numbers of readings."""
    grids = np.meshgrid(*[np.arange(n) for n in levels], indexing="ij")
    return {f"c{i}": g.ravel() for i, g in enumerate(grids)}


def test_a_choice_that_does_not_enter_the_effect_explains_none_of_it():
    codes = factorial(3, 2, 4)
    y = np.array([0.0, 1.5, -2.0])[codes["c0"]] + np.array([0.0, 0.7])[codes["c1"]]  # c2 does not enter
    shares = variance_shares(y, codes)
    assert shares["c2"] < 1e-12 and shares[RESIDUAL] < 1e-12
    total = np.var(y)
    assert shares["c0"] == pytest.approx(np.var(np.array([0.0, 1.5, -2.0])[codes["c0"]]) / total)
    assert shares["c0"] + shares["c1"] == pytest.approx(1)


def test_a_choice_that_is_the_whole_effect_explains_all_of_it_and_an_interaction_none():
    codes = factorial(2, 3, 2)
    whole = variance_shares(np.array([1.0, 4.0, -2.0])[codes["c1"]], codes)
    assert whole["c1"] == pytest.approx(1) and whole["c0"] < 1e-12 and whole["c2"] < 1e-12
    sign = np.where(codes["c0"] == codes["c2"], 1.0, -1.0)  # c0 x c2 only: no main effect
    crossed = variance_shares(sign, codes)
    assert crossed[RESIDUAL] == pytest.approx(1) and max(crossed["c0"], crossed["c1"], crossed["c2"]) < 1e-12


def test_an_effect_without_variance_has_no_shares(caplog):
    specs = pd.DataFrame({"spec_id": ["a", "b", "c"], "design": "joint", "claim_id": "9", "value": 2.0,
                          "learning.offgrid_penalty": [10, 1, 10]})
    choices = Choices({"learning.offgrid_penalty": (10, 1)}, {}, {}, {})
    with caplog.at_level(logging.INFO):
        table = decision_sensitivity(specs, choices)
    assert table.variance_share.isna().all() and table.choice.tolist() == ["learning.offgrid_penalty", RESIDUAL]
    assert "does not vary" in caplog.text


def test_decision_sensitivity_reads_the_readings_back_from_the_csv():
    """Readings as specifications.csv gives them back (NaN the null budget, numbers as floats);
    the joint design only; claims in table order, choices in config order, then the residual."""
    choices = Choices({"pretrain.budget_episodes": (None, 20), "channel.los.rician_k_db": (15, 3)},
                      {"claims.convergence_tolerance": (0.05, 0.1)}, {}, {})
    codes = factorial(2, 2, 2)
    readings = {"pretrain.budget_episodes": np.array([np.nan, 20.0])[codes["c0"]],
                "channel.los.rician_k_db": np.array([15.0, 3.0])[codes["c1"]],
                "claims.convergence_tolerance": np.array([0.05, 0.1])[codes["c2"]]}
    rows = [pd.DataFrame({"spec_id": [f"s{i}" for i in range(8)], "design": "joint", "claim_id": claim,
                          "value": 3.0 * codes["c0"] + (claim == "10") * codes["c2"], **readings})
            for claim in ("10", "2")]
    pre = rows[0].iloc[:1].assign(design="preregistered", value=99.0, spec_id="pre")
    table = decision_sensitivity(pd.concat([*rows, pre], ignore_index=True), choices)
    assert tuple(table.columns) == SENSITIVITY_COLUMNS
    assert table.claim_id.tolist() == ["2"] * 4 + ["10"] * 4
    two = table[table.claim_id == "2"].set_index("choice").variance_share
    assert two["pretrain.budget_episodes"] == pytest.approx(1) and two.drop("pretrain.budget_episodes").max() < 1e-12
    ten = table[table.claim_id == "10"].set_index("choice").variance_share
    assert ten["claims.convergence_tolerance"] == pytest.approx(1 / 10)  # variances 9/4 and 1/4 of 10/4
    codes_back = reading_codes(pd.DataFrame(readings), choices)
    assert (codes_back["pretrain.budget_episodes"] == codes["c0"]).all()
    with pytest.raises(ValueError, match=r"multiverse\.channel\.los\.rician_k_db.*\['9\.0'\]"):
        reading_codes(pd.DataFrame({**readings, "channel.los.rician_k_db": 9.0}), choices)


# --- step 2: the columns of robustness.csv and their renderings ------------------------------------------


def test_the_null_test_columns_follow_the_robustness_tables_own_and_are_rendered():
    from uavmaneuver.analysis.multiverse import ROBUSTNESS_COLUMNS
    from uavmaneuver.analysis.multiverse_inference import INFERENCE_COLUMNS, with_null_test
    from uavmaneuver.report.multiverse_render import robustness_latex, robustness_markdown

    g = np.random.default_rng(4)
    cities = joint_cities({"7": correlated(g, 6, 8, effect=2.0), "9": correlated(g, 6, 8, effect=-2.0)})
    cities = pd.concat([cities.assign(design="joint"), cities.assign(design="one_at_a_time", effect=5.0)])
    robustness = pd.DataFrame({"claim_id": ["7", "9", "F1"], "holds_preregistered": True, "joint_holding": [6, 0, 0],
                               "joint_total": [6, 6, 0], "joint_share_ci_low": 0.0, "joint_share_ci_high": 1.0,
                               "flipped_by": "", "favourable_spec_id": "spec-00", "holds_favourable_fresh": True,
                               "verdict_preregistered": "holds", "joint_refuted": 0, "joint_not_shown": 0,
                               "verdict_favourable_fresh": "holds", "wording": "holds under every reading"})
    assert list(robustness.columns) == [*ROBUSTNESS_COLUMNS, "wording"]
    tested = with_null_test(robustness, cities, CFG, 1)
    assert list(tested.columns) == [*ROBUSTNESS_COLUMNS, "wording", *INFERENCE_COLUMNS]
    pd.testing.assert_frame_equal(tested[robustness.columns], robustness)
    assert tested.joint_holding_t.tolist()[:2] == [6, 0] and pd.isna(tested.joint_holding_t[2])
    assert tested.joint_null_p[0] == 1 / 41 and tested.joint_null_p[1] == 1  # 40 draws: none hold 6 by chance
    text = robustness_markdown(tested)
    assert "| 7 | holds | 6 of 6 [0.00, 1.00] | 0 of 6 | none | holds (`spec-00`) | 6 of 6 | 0.024 |" in text
    assert "| F1 | holds | none run | none run | none | holds (`spec-00`) | -- | -- |" in text
    assert "- Claim 7: more joint readings hold than if it had no effect." in text
    assert "- Claim 9: no more joint readings hold than if it had no effect." in text
    assert "The joint null test ran on 2 claims; its p-values are not adjusted for that number." in text
    assert "7 & holds & 6 / 0 of 6 & holds & holds under every reading & 6 of 6 & 0.024 \\\\" in robustness_latex(tested)
    assert "null test" not in robustness_markdown(robustness)  # a table without the test, as before


# --- step 3: the report's wording, generated from the tables --------------------------------------------


def report_claims():
    """The claims table's ids and sources as the report reads them: the paper's with parts, ours."""
    ids = ["1", "2", "5", "5a", "5b", "7", "9"]
    return pd.DataFrame({"claim_id": ids, "source": ["paper"] * 6 + ["ours"]})


def robustness_with_null(p_values):
    """Robustness rows with the null test's columns, one per claim of `p_values` ({id: p})."""
    return pd.DataFrame({"claim_id": list(p_values), "joint_holding": 3, "joint_total": 8, "joint_holding_t": 2,
                         "joint_null_p": list(p_values.values()), "joint_share_ci_low": 0.1,
                         "joint_share_ci_high": 0.6, "flipped_by": "", "verdict_preregistered": "holds",
                         "verdict_favourable_fresh": "refuted", "wording": "depends on combinations of choices"})


@pytest.mark.parametrize("p_values, said", [
    ({"1": 0.01, "2": 0.2, "5": 0.049, "5a": 0.05, "5b": 1.0, "7": 0.5, "9": 0.001},
     "for each of claims~I and V, more joint readings hold than if it had no effect; for each of the original's other "
     "claims and parts, no more joint readings hold than if it had no effect (at $p<0.05$; 7 claims tested, every "
     "row of the robustness table, $p$ not adjusted for that number)"),
    ({"1": 0.3, "2": 0.002, "5": 0.9, "5a": 0.9, "5b": 0.9, "7": 0.9, "9": np.nan},
     "for claim~II, more joint readings hold than if it had no effect; for each of the original's other claims and "
     "parts, no more joint readings hold than if it had no effect (at $p<0.05$; 6 claims tested"),
    ({"1": 0.5, "2": 0.5, "5": 0.5, "5a": 0.5, "5b": 0.5, "7": 0.06, "9": 0.01},
     "for each of the original's claims and parts, no more joint readings hold than if it had no effect (at"),
    ({"1": 0.01, "2": 0.01, "5": 0.01, "5a": 0.01, "5b": 0.01, "7": 0.5, "9": 0.5},
     "for each of claims~I, II, V, V(a) and V(b), more joint readings hold than if it had no effect; for the "
     "original's other claims and parts, no more"),
])
def test_the_null_test_is_worded_per_claim_as_registered(p_values, said):
    from uavmaneuver.report.multiverse_text import null_test_phrase

    assert null_test_phrase(robustness_with_null(p_values), report_claims()).startswith(said)


def sensitivity_rows(shares):
    """Decision-sensitivity rows from {claim: {choice: share}}."""
    return pd.DataFrame([{"claim_id": c, "choice": k, "variance_share": v}
                         for c, row in shares.items() for k, v in row.items()])


def test_the_choice_that_moves_each_paper_claim_is_worded_as_registered():
    from uavmaneuver.report.multiverse_text import sensitivity_phrase

    choices = ("scenario.users.speed_m_per_slot", "pretrain.budget_episodes", "claims.convergence_tolerance")
    claims = pd.DataFrame({"claim_id": ["1", "2", "3", "4", "5", "5a", "6", "7", "9"], "source": ["paper"] * 8 + ["ours"]})
    table = sensitivity_rows({
        "1": dict(zip(choices, [0.5, 0.2, 0.1]), residual=0.2),  # at least 0.5: mainly
        "2": dict(zip(choices, [0.3, 0.45, 0.1]), residual=0.6),  # below 0.5: the two largest (not the residual)
        "3": dict(zip(choices, [0.1, 0.2, 0.3]), residual=0.4),
        "4": dict(zip(choices, [0.2, 0.7, 0.0]), residual=0.1),
        "5": dict(zip(choices, [np.nan] * 3), residual=np.nan),  # no variance
        "5a": dict(zip(choices, [0.9, 0, 0]), residual=0.1),  # a part: not named
        "6": dict(zip(choices, [0.004, 0.0, 0.001]), residual=0.0),  # every share prints as 0.00
        "7": dict(zip(choices, [0.8, 0.1, 0.0]), residual=0.1),
        "9": dict(zip(choices, [0.9, 0, 0]), residual=0.1),  # ours: not named
    })
    assert sensitivity_phrase(table, claims) == (
        "claims~I and VII are moved mainly by how slow the users walk (0.50 and 0.80); claim~IV is moved mainly by "
        "how long pre-training runs (0.70); claim~II is moved most by how long pre-training runs and how slow the "
        "users walk (0.45, 0.30); claim~III most by the convergence tolerance and how long pre-training runs (0.30, "
        "0.20); for claim~VI no single choice explains a share of the effect beyond the others (every share 0.00: "
        "the joint readings confound them); the effect of claim~V does not vary across the joint readings")


def test_the_reports_robustness_table_gives_the_t_rule_count_and_the_null_p():
    from uavmaneuver.report.multiverse_text import robustness_table_latex

    robustness = robustness_with_null({"1": 0.0123, "2": 0.5, "5": 1.0, "5a": 1.0, "5b": 1.0, "7": np.nan, "9": 0.001})
    tex = robustness_table_latex(robustness, report_claims(), caption="c", label="tab:r")
    assert r"I & holds & 3 of 8 [0.10, 0.60] & 2; 0.012 & refuted & depends on combinations of choices \\" in tex
    assert r"VII & holds & 3 of 8 [0.10, 0.60] & -- &" in tex and r"null $p$" in tex and "IX &" not in tex
