"""Every user's rate along flown paths, the fair learners and oracle, and fairness claims F1-F3
decided on synthetic summaries with known answers."""

import numpy as np
import pandas as pd
import pytest

from uavmaneuver.agents.oracle import expected_rates, plan_oracle
from uavmaneuver.agents.per_user import fair_summaries, user_rates
from uavmaneuver.agents.policies import make_policy, simulate
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.analysis.ensemble_claims import COLUMNS
from uavmaneuver.analysis.fairness import design_metrics, fairness_table
from uavmaneuver.analysis.fairness_claims import fairness_claims
from uavmaneuver.names import FAIR_COUNTERPART, SUM_RATE_DESIGNS
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.geometry import N_ACTIONS
from uavmaneuver.physics.noma import max_min_rates, sic_rates, symmetric_rate
from uavmaneuver.physics.scenario import Scenario

CFG = {"fair_equal_share_below": 0.5, "fair_sum_rate_loss_below": 0.1, "bootstrap_resamples": 200}


@pytest.fixture(scope="module")
def short_scenario(scenario):
    """The first 40 slots of the tiny scenario."""
    return Scenario(scenario.grid, scenario.uav_height_m, scenario.start_cell, scenario.buildings,
                    scenario.users_xy[:40], scenario.los[:40])


# -- every user's rate along a run ----------------------------------------------------------------

def test_user_rates_regenerate_the_runs_own_snrs(short_scenario, channel, root_seed, scenario_name):
    seeds = np.arange(3)
    out = run_policy("random", short_scenario, channel, seeds, root_seed=root_seed, scenario_name=scenario_name,
                     chunk_slots=7)
    n_slots = short_scenario.n_slots
    # the max-min point lies on the dominant face: users' rates add up to the recorded sum rate
    np.testing.assert_allclose(out["user_rate"].sum(axis=1), out["rate"].mean(axis=1, dtype=np.float64), rtol=1e-5)
    np.testing.assert_allclose(out["user_rate_sic"].sum(axis=1), out["rate"].mean(axis=1, dtype=np.float64),
                               rtol=1e-5)
    assert out["symmetric_rate"].shape == (3, n_slots) and out["symmetric_rate"].dtype == np.float32
    assert np.all(out["symmetric_rate"].mean(axis=1) <= out["user_rate"].min(axis=1) + 1e-6)
    # by hand: slot by slot, the SNRs the environment serves at the flown cells
    env = Environment(short_scenario, channel, seeds, root_seed, scenario_name, chunk_slots=5)
    users, sic, sym = np.zeros((3, short_scenario.n_users)), np.zeros((3, short_scenario.n_users)), []
    for chunk in env.chunks():
        for t in range(chunk.n_slots):
            cells = out["cell"][:, chunk.slot0 + t]
            los = chunk.los[t][:, cells]  # (K, S)
            snr = (chunk.mean_snr[t][:, cells] * np.where(los, chunk.factors[1, t], chunk.factors[0, t])).T
            users += max_min_rates(snr)
            sic += sic_rates(snr, "strongest_first")
            sym.append(symmetric_rate(snr))
    np.testing.assert_allclose(out["user_rate"], users / n_slots, rtol=1e-12)
    np.testing.assert_allclose(out["user_rate_sic"], sic / n_slots, rtol=1e-12)
    np.testing.assert_allclose(out["symmetric_rate"], np.array(sym).T, rtol=1e-6)


def test_fair_summaries_average_blocks():
    rates = {"user_rate": np.ones((2, 3)), "user_rate_sic": np.ones((2, 3)),
             "symmetric_rate": np.arange(12, dtype=np.float32).reshape(2, 6)}
    out = fair_summaries(rates, 3)
    np.testing.assert_array_equal(out["symmetric"], [[1, 4], [7, 10]])
    assert out["symmetric"].dtype == np.float32


# -- the fair learner and the fair oracle ---------------------------------------------------------

def test_fair_learner_is_rewarded_with_the_symmetric_rate(short_scenario, channel, params, root_seed, scenario_name):
    """With alpha = 1 and gamma = 0 a learner's Q entry of its last move is that slot's reward."""
    from dataclasses import replace

    greedy = replace(params, alpha=1.0, gamma=0.0, epsilon=1.0, epsilon_decay_per_slot=0.0, offgrid_penalty=0.0)
    q0 = np.zeros((short_scenario.grid.n_cells, N_ACTIONS))
    env = Environment(short_scenario, channel, np.arange(2), root_seed, scenario_name)
    for name, reward in (("rl_fair", "symmetric_rate"), ("rl", "rate")):
        agent = make_policy(name, short_scenario, channel, params=greedy, q0=q0)
        out = simulate(agent, env, name)
        if reward == "symmetric_rate":
            out.update(user_rates(env, out["cell"]))
        q = agent.final_tables()
        for s in range(2):  # the entry of the move from slot N-2 holds the reward measured at slot N-1
            cell, nxt = out["cell"][s, -2], out["cell"][s, -1]
            moved = np.isclose(q[s, cell], out[reward][s, -1], rtol=1e-6)
            assert moved.any(), (name, s)
            assert nxt in short_scenario.grid.transitions()[0][cell, moved]


def test_fair_oracle_plans_on_the_expected_symmetric_rate(short_scenario, channel):
    mean, _, fair = expected_rates(short_scenario, channel, np.random.default_rng(5), n_samples=32, symmetric=True)
    plain, _ = expected_rates(short_scenario, channel, np.random.default_rng(5), n_samples=32)
    np.testing.assert_array_equal(mean, plain)  # the sum-rate table does not change
    assert np.all(fair <= mean / short_scenario.n_users + 1e-12)  # symmetric rate <= equal share of the sum
    # by hand for one (slot, cell): the mean symmetric rate over the same draws
    z = np.random.default_rng(5).standard_normal((3, 32, short_scenario.n_users))
    f_los, f_nlos = channel.los.random_factor(*z), channel.nlos.random_factor(*z)
    t, c = 3, 7
    snr0 = channel.mean_snr(short_scenario.los[[t]], short_scenario.distances([t]))[0, :, c]
    snr = snr0 * np.where(short_scenario.los[t, :, c], f_los, f_nlos)
    assert fair[t, c] == pytest.approx(symmetric_rate(snr).mean(), rel=1e-12)
    oracle = make_policy("oracle_fair", short_scenario, channel, expected=fair)
    np.testing.assert_array_equal(oracle.plan, plan_oracle(fair, short_scenario.grid.transitions())[0])


# -- fairness claims on synthetic summaries --------------------------------------------------------

def synthetic(n_cities=4, n_seeds=6, worst=0.1, fair_gain=0.3, fair_loss=0.05, failing_city=None, seed=0):
    """Summaries with user averages (worst, 1, 2) per sum-rate design plus noise; fair learners'
    worst user higher by `fair_gain` and their sum rate lower by the share `fair_loss`."""
    rng = np.random.default_rng(seed)
    out = {}
    designs = SUM_RATE_DESIGNS + tuple(FAIR_COUNTERPART) + ("oracle", "oracle_fair")
    for p in designs:
        users = np.array([worst, 1.0, 2.0]) + 0.01 * rng.standard_normal((n_cities, n_seeds, 3))
        if p in FAIR_COUNTERPART:
            base = out[f"users__{FAIR_COUNTERPART[p]}"]
            users = base.copy()
            users[..., 0] += fair_gain
            users *= (1 - fair_loss) * base.sum(-1, keepdims=True) / users.sum(-1, keepdims=True)
            if failing_city is not None:
                users[failing_city] = base[failing_city]
        out[f"users__{p}"] = out[f"users_sic__{p}"] = users
        out[f"prefix__{p}"] = users.sum(-1)[..., None]
        out[f"symmetric__{p}"] = np.repeat(users.min(-1)[..., None], 4, axis=-1)
    return out


def claims(summaries):
    return fairness_claims(summaries, CFG, np.random.default_rng(1)).set_index("claim_id")


def test_fairness_claims_hold_on_a_clear_case():
    table = fairness_claims(synthetic(), CFG, np.random.default_rng(1))
    assert list(table.columns) == list(COLUMNS) and table.claim_id.tolist() == ["F1", "F2", "F3"]
    assert table.holds.all() and (table.source == "ours").all()
    assert (table.share_of_cities_holding == 1.0).all() and (table.n_cities == 4).all() and (table.n_seeds == 6).all()
    t = table.set_index("claim_id")
    # F1: worst / (sum / 3) with users (0.1, 1, 2): 0.3 / 3.1
    assert t.loc["F1", "value"] == pytest.approx(0.3 / 3.1, abs=0.02)
    assert t.loc["F2", "value"] == pytest.approx(0.3 * 0.95 * 3.1 / 3.4 - 0.1 * 0.05, abs=0.02)
    assert t.loc["F3", "value"] == pytest.approx(0.05, abs=1e-9)


def test_fairness_claims_fail_where_their_rules_say():
    # F1: sum-rate designs whose users get (1.5, 1, 2): the worst gets 1 / 1.5 of an equal share
    t = claims(synthetic(worst=1.5))
    assert not t.loc["F1", "holds"] and t.loc["F1", "share_of_cities_holding"] == 0.0
    assert t.loc["F1", "value"] == pytest.approx(1.0 / (4.5 / 3), abs=0.02)
    # F2: fair learners no better for the worst user; F3: a loss above a tenth
    t = claims(synthetic(fair_gain=-0.05, fair_loss=0.2))
    assert not t.loc["F2", "holds"] and not t.loc["F3", "holds"]
    assert t.loc["F3", "value"] == pytest.approx(0.2, abs=1e-9)
    assert "rl_fair" in t.loc["F3", "metric"] or "enhanced_fair" in t.loc["F3", "metric"]


def test_share_of_cities_counts_the_cities_where_the_rule_holds():
    t = claims(synthetic(failing_city=2))  # in city 2 the fair learners equal their counterparts
    assert t.loc["F2", "share_of_cities_holding"] == pytest.approx(0.75)
    assert t.loc["F3", "share_of_cities_holding"] == 1.0  # no loss there: below a tenth
    assert t.loc["F1", "share_of_cities_holding"] == 1.0


def test_fairness_table_known_answers():
    s = synthetic()
    table = fairness_table(s, ["rl", "rl_fair", "oracle", "oracle_fair"], 100, np.random.default_rng(0))
    rl = table[table.policy == "rl"].set_index(["metric", "user"])
    users = s["users__rl"]
    assert rl.loc[("sum_rate", -1), "value"] == pytest.approx(users.sum(-1).mean())
    assert rl.loc[("worst_user_rate", -1), "value"] == pytest.approx(users.min(-1).mean())
    for k in range(3):
        assert rl.loc[("user_rate", k), "value"] == pytest.approx(users[..., k].mean())
    assert rl.loc[("p5_user_rate", -1), "value"] == pytest.approx(np.percentile(users, 5))
    jain = (users.sum(-1) ** 2 / (3 * (users**2).sum(-1))).mean()
    assert rl.loc[("jain_index", -1), "value"] == pytest.approx(jain)
    regret = design_metrics(s, "oracle_fair")["symmetric_rate"] - design_metrics(s, "rl")["symmetric_rate"]
    assert rl.loc[("regret_symmetric_rate", -1), "value"] == pytest.approx(regret.mean())
    assert (table.ci_low <= table.value).all() or table.ci_low.isna().any()
    assert isinstance(table, pd.DataFrame)


# -- the Gymnasium environment's reward and what plug-ins see --------------------------------------

def test_gym_symmetric_reward_is_the_slots_symmetric_rate(test_yaml_config, test_yaml_scenario):
    pytest.importorskip("gymnasium")
    from uavmaneuver.gym import UavNomaEnv

    fair = UavNomaEnv(config=test_yaml_config, scenario=test_yaml_scenario, reward="symmetric_rate")
    plain = UavNomaEnv(config=test_yaml_config, scenario=test_yaml_scenario)
    fair.reset(seed=3)
    plain.reset(seed=3)
    for action in (0, 2, 3, 1, 1, 4):
        _, reward, _, _, info = fair.step(action)
        _, plain_reward, _, _, plain_info = plain.step(action)
        assert info["rate"] == plain_info["rate"]  # the same flight and channel
        penalty = info["rate"] - plain_reward
        assert reward == pytest.approx(float(symmetric_rate(info["snr"])) - penalty, rel=1e-12, abs=1e-12)
    with pytest.raises(ValueError, match="reward must be one of sum_rate, symmetric_rate"):
        UavNomaEnv(config=test_yaml_config, scenario=test_yaml_scenario, reward="jain")


class _Recorder:
    """A plug-in that asks for the symmetric rates and hovers."""

    seen = []

    def __init__(self, n_cells, n_actions, rngs):
        self.n = len(rngs)

    def act(self, cells, rewards, symmetric_rates):
        _Recorder.seen.append(np.array(symmetric_rates))
        return np.zeros(self.n, dtype=int)


def test_plugins_asking_for_it_see_the_symmetric_rate(short_scenario, channel, root_seed, scenario_name):
    from uavmaneuver.agents.plugins import PluginPolicy

    _Recorder.seen.clear()
    agent = PluginPolicy(_Recorder, short_scenario.grid.transitions(), 10.0)
    env = Environment(short_scenario, channel, np.arange(2), root_seed, scenario_name)
    out = simulate(agent, env, "recorder")
    np.testing.assert_allclose(np.array(_Recorder.seen).T, user_rates(env, out["cell"])["symmetric_rate"], rtol=1e-6)


@pytest.mark.parametrize("k", [1, 2, 3, 6])
def test_compiled_user_rates_equal_the_numpy_definitions(k):
    from uavmaneuver.physics.symmetric import accumulate_user_rates, mean_symmetric

    rng = np.random.default_rng(k)
    snr = rng.lognormal(0.0, 3.0, (40, 5, k))
    snr[0, 0] = 2.0  # ties: strongest-first decodes the earlier of equal users first
    snr[1, 1, : min(k, 2)] = 5.0
    users, sic, symmetric = np.zeros((5, k)), np.zeros((5, k)), np.empty((40, 5))
    accumulate_user_rates(snr, users, sic, symmetric)
    np.testing.assert_allclose(users, max_min_rates(snr).sum(axis=0), rtol=1e-12)
    np.testing.assert_allclose(sic, sic_rates(snr, "strongest_first").sum(axis=0), rtol=1e-12)
    np.testing.assert_allclose(symmetric, symmetric_rate(snr), rtol=1e-12)
    los, f_los, f_nlos = rng.random((3, 4, k)) < 0.5, rng.lognormal(0, 1, (16, k)), rng.lognormal(0, 1, (16, k))
    snr0, out = rng.lognormal(0, 3, (3, 4, k)), np.empty((3, 4))
    los[0, 0], snr0[0, 0], f_los[0] = True, 2.0, 1.5  # every user tied in one draw
    mean_symmetric(los, snr0, f_los, f_nlos, out)
    user = np.where(los, snr0, 0.0)[:, :, None] * f_los + np.where(los, 0.0, snr0)[:, :, None] * f_nlos
    np.testing.assert_allclose(out, symmetric_rate(user).mean(axis=-1), rtol=1e-12)
    assert np.array_equal(out, _mean_of_points(user))  # bit for bit: the fair oracle's tables


def _mean_of_points(user):
    """The mean symmetric rate of each (slot, cell) of `user` (T, C, M, K), point by point in
    :func:`symmetric_point` and summed in draw order: what :func:`mean_symmetric` vectorises."""
    from uavmaneuver.physics.symmetric import symmetric_point

    out = np.empty(user.shape[:2])
    for index in np.ndindex(*out.shape):
        total = 0.0
        for point in user[index]:
            total += symmetric_point(point.copy())
        out[index] = total / user.shape[2]
    return out


def test_the_fair_designs_run_in_the_families_that_decide_the_fairness_claims(test_yaml_config):
    from uavmaneuver.ensembles.ensemble import run_keys
    from uavmaneuver.names import FAIR_POLICIES
    from uavmaneuver.pipeline.configuration import city_config, city_families

    headline = test_yaml_config["cities"]["headline"]
    other = next(f for f in city_families(test_yaml_config) if f != headline)
    with_fair, without = run_keys(city_config(test_yaml_config, headline)), run_keys(city_config(test_yaml_config, other))
    assert with_fair[-3:] == FAIR_POLICIES and with_fair[:-3] == without
    assert not set(FAIR_POLICIES) & set(without)


def test_the_multiverse_specifications_run_no_fair_design(test_yaml_config):
    """The multiverse's batches take the headline's config with fairness off: the same runs as a
    regime-map family, and no per-user summaries kept."""
    from uavmaneuver.agents.per_user import FAIR_SUMMARIES
    from uavmaneuver.ensembles.ensemble import run_keys, summary_parts
    from uavmaneuver.ensembles.specification import CitySpec
    from uavmaneuver.names import FAIR_POLICIES
    from uavmaneuver.pipeline.configuration import city_config

    headline = test_yaml_config["cities"]["headline"]
    multiverse = CitySpec.from_config(city_config(test_yaml_config, headline, fairness=False), headline,
                                      [("learning.offgrid_penalty", 1)])
    headline_spec = CitySpec.from_config(test_yaml_config, headline)
    assert headline_spec.fairness and not multiverse.fairness
    assert run_keys(multiverse) == run_keys(headline_spec)[:-len(FAIR_POLICIES)]
    assert not set(FAIR_SUMMARIES) & set(summary_parts(multiverse))
    assert set(FAIR_SUMMARIES) <= set(summary_parts(headline_spec))


def test_each_registered_fairness_claim_is_decided_alone_as_in_the_table():
    """A fairness claim is one function registered under its id: called alone, in any order, it
    gives its own row of the table, number for number (no state shared between claims)."""
    from uavmaneuver.analysis.fairness_claims import FAIRNESS_CLAIMS
    from uavmaneuver.analysis.pooling import Pooling

    summaries = synthetic(failing_city=1)
    table = claims(summaries)
    assert list(FAIRNESS_CLAIMS) == table.index.tolist()
    for claim_id in reversed(list(FAIRNESS_CLAIMS)):
        pooling = Pooling(np.random.default_rng(1), int(CFG["bootstrap_resamples"]))
        (row,) = FAIRNESS_CLAIMS[claim_id](summaries, CFG, pooling)
        assert row["claim_id"] == claim_id
        for column in ("claim", "metric", "definition", "value", "ci_low", "ci_high", "holds", "verdict"):
            assert row[column] == table.loc[claim_id, column], (claim_id, column)
