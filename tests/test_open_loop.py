"""The bulk paths of the policies that ignore measured rates, and of the oracle's tables, give the
same records bit for bit as the slot-by-slot loop and the straightforward formulas."""

import types
from pathlib import Path

import numpy as np
import pytest

from uavmaneuver.agents.oracle import expected_rates, plan_oracle
from uavmaneuver.agents.policies import SlotPolicy, make_policy, measure_path, simulate
from uavmaneuver.core.streams import stream
from uavmaneuver.names import MAIN_SCENARIO
from uavmaneuver.physics.channel import ExpertModel
from uavmaneuver.physics.environment import Chunk, Environment
from uavmaneuver.physics.geometry import Grid
from uavmaneuver.physics.scenario import build_scenario
from uavmaneuver.pipeline.configuration import channel_model, scenario_section
from uavmaneuver.pipeline.validation import layered_config

TEST_CONFIG = Path(__file__).resolve().parents[1] / "config" / "test.yaml"
OPEN_LOOP = ("heuristic", "static_best", "oracle", "random")


def slot_by_slot(policy):
    """`policy` serving its chunks with the plain slot loop of :class:`SlotPolicy`."""
    policy.run_chunk = types.MethodType(SlotPolicy.run_chunk, policy)
    return policy


def assert_same_records(a, b):
    assert a.keys() == b.keys()
    for key in a:
        assert a[key].dtype == b[key].dtype and np.array_equal(a[key], b[key]), key


def random_chunk(rng, n_slots, n_users, n_cells, n_seeds):
    """A chunk with mean SNRs over nine decades, random LoS flags and the paper's fading."""
    coefficients = np.array([[0.51, 0.0, np.sqrt(0.5)], [0.33, np.sqrt(31.6 / 32.6), np.sqrt(1 / 65.2)]])
    normals = rng.standard_normal((n_slots, n_users, 3, n_seeds))
    shadowing = np.exp(coefficients[:, 0, None, None, None] * normals[:, :, 0])
    shape = (n_slots, n_users, n_cells)
    return Chunk(0, 10.0 ** rng.uniform(-3, 6, shape), rng.random(shape) < 0.5, normals, shadowing, coefficients)


@pytest.mark.parametrize("n_users", range(1, 10))
@pytest.mark.parametrize("n_seeds", [1, 2, 7, 16])
def test_measure_path_equals_measure_slot_by_slot(n_users, n_seeds):
    rng = np.random.default_rng(100 * n_users + n_seeds)
    chunk = random_chunk(rng, 37, n_users, 25, n_seeds)
    path = rng.integers(0, 25, size=(37, n_seeds))
    rate, los = measure_path(chunk, path)
    for t in range(chunk.n_slots):
        rate_t, los_t = chunk.measure(t, path[t])
        assert np.array_equal(rate[t], rate_t) and np.array_equal(los[t], los_t), t


@pytest.fixture(scope="module")
def test_config():
    return layered_config(TEST_CONFIG)


@pytest.fixture(scope="module")
def test_config_scenario(test_config):
    section, horizon = scenario_section(test_config, MAIN_SCENARIO)
    return build_scenario(section, horizon, test_config["root_seed"], MAIN_SCENARIO)


@pytest.fixture(scope="module")
def cases(scenario, channel, plos_expert, root_seed, scenario_name, test_config, test_config_scenario):
    """(scenario, channel, expert, root seed, name) of the tiny scenario and of config/test.yaml's."""
    expert = ExpertModel.from_config(test_config["experts"]["plos"])
    return {
        "tiny": (scenario, channel, plos_expert, root_seed, scenario_name),
        "test.yaml": (test_config_scenario, channel_model(test_config), expert, test_config["root_seed"],
                      MAIN_SCENARIO),
    }


@pytest.mark.parametrize("which", ["tiny", "test.yaml"])
@pytest.mark.parametrize("name", OPEN_LOOP)
@pytest.mark.parametrize("chunk_slots", [128, 37])
def test_open_loop_policies_give_the_records_of_the_slot_loop(cases, which, name, chunk_slots):
    sc, channel, expert, root_seed, scenario_name = cases[which]
    expected, _ = expected_rates(sc, channel, np.random.default_rng(4), n_samples=8)
    env = Environment(sc, channel, np.arange(5), root_seed, scenario_name, chunk_slots)

    def policy():
        return make_policy(name, sc, channel, expert=expert, expected=expected)

    bulk, loop = simulate(policy(), env, name), simulate(slot_by_slot(policy()), env, name)
    assert_same_records(bulk, loop)
    if name != "random":
        assert (bulk["cell"] == bulk["cell"][:1]).all()  # one path for every seed
    assert len(np.unique(bulk["cell"])) > 3  # the UAV moves


@pytest.mark.parametrize("name", OPEN_LOOP)
def test_open_loop_policies_fly_each_seed_from_its_own_cell(scenario, channel, plos_expert, root_seed, name):
    expected, _ = expected_rates(scenario, channel, np.random.default_rng(4), n_samples=8)
    chunk = next(Environment(scenario, channel, np.arange(6), root_seed, "tiny", 64).chunks())
    starts = np.array([0, 35, 7, 0, 20, 35])
    records = []
    for policy in (make_policy(name, scenario, channel, expert=plos_expert, expected=expected),
                   slot_by_slot(make_policy(name, scenario, channel, expert=plos_expert, expected=expected))):
        policy.start([stream(root_seed, "tiny", name, s) for s in range(6)])
        policy.prepare(chunk.slot0, chunk.n_slots)
        out = np.empty((64, 6), np.float32), np.empty((64, 6), np.int16), np.empty((64, 6), np.int8)
        records.append((policy.run_chunk(chunk, starts.copy(), *out), *out))
    for bulk, loop in zip(*records):
        assert bulk.dtype == loop.dtype and np.array_equal(bulk, loop)


# -- the oracle's tables -----------------------------------------------------------------------------

def straightforward_expected_rates(scenario, channel, rng, n_samples):
    """The expected-rate table in chunks of 128 slots, with fresh temporaries and a second mean
    inside the standard deviation: the formulation :func:`expected_rates` must reproduce."""
    z = rng.standard_normal((3, n_samples, scenario.n_users))
    f_los, f_nlos = channel.los.random_factor(*z), channel.nlos.random_factor(*z)
    mean = np.empty((scenario.n_slots, scenario.grid.n_cells))
    stderr = np.empty_like(mean)
    for lo in range(0, scenario.n_slots, 128):
        slots = np.arange(lo, min(lo + 128, scenario.n_slots))
        los = np.moveaxis(scenario.los[slots], 1, -1)
        snr0 = np.moveaxis(channel.mean_snr(scenario.los[slots], scenario.distances(slots)), 1, -1)
        rates = np.log2(1.0 + (np.where(los, snr0, 0.0) @ f_los.T + np.where(los, 0.0, snr0) @ f_nlos.T))
        mean[slots], stderr[slots] = rates.mean(axis=-1), rates.std(axis=-1, ddof=1) / np.sqrt(n_samples)
    return mean, stderr


@pytest.mark.parametrize("which", ["tiny", "test.yaml"])
@pytest.mark.parametrize("chunk_slots", [None, 1, 7, 1000])
def test_expected_rates_equal_the_straightforward_formulation(cases, which, chunk_slots):
    sc, channel, *_ = cases[which]
    kwargs = {} if chunk_slots is None else {"chunk_slots": chunk_slots}
    mean, stderr = expected_rates(sc, channel, np.random.default_rng(9), n_samples=64, **kwargs)
    ref_mean, ref_stderr = straightforward_expected_rates(sc, channel, np.random.default_rng(9), n_samples=64)
    assert np.array_equal(mean, ref_mean) and np.array_equal(stderr, ref_stderr)


def test_plan_oracle_equals_the_two_pass_dp_with_ties():
    grid = Grid(60.0, 6)
    transitions = grid.transitions()
    expected = np.round(np.random.default_rng(3).random((400, 36)) * 4) / 4  # many ties
    expected[:, 10] = 0.0
    plan, value = plan_oracle(expected, transitions)
    ref_value = np.zeros(36)
    for n in range(399, -1, -1):
        ahead = ref_value[transitions[0]]
        assert np.array_equal(plan[n], ahead.argmax(axis=1))
        ref_value = expected[n] + ahead.max(axis=1)
    assert np.array_equal(value, ref_value)
