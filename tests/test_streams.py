"""Reproducibility: named random streams, batching of seeds, horizon prefixes, common random numbers."""

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from uavmaneuver.agents.learning import pretrain
from uavmaneuver.agents.online import OnlineQLearner
from uavmaneuver.agents.policies import simulate
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.core.artifacts import load_runs, save_npz
from uavmaneuver.core.draws import standard_normal_block, uniform_block
from uavmaneuver.core.streams import name_key, states, stream
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.scenario import build_scenario

RANDOMISED = ("rl", "enhanced_plos", "random")
KEYS = ("rate", "cell", "los_users")


# -- named streams ---------------------------------------------------------------------

def test_name_key_is_the_first_four_sha256_bytes():
    for name in ("channel", "paper", "", "speed0.5"):
        expected = int.from_bytes(hashlib.sha256(name.encode()).digest()[:4], "little")
        assert name_key(name) == expected
    assert name_key("channel") != name_key("Channel")


def test_stream_integers_are_used_as_they_are_and_strings_hashed():
    a = stream(7, "tiny", "channel", 3).random(4)
    b = np.random.Generator(np.random.SFC64(np.random.SeedSequence(7, spawn_key=(name_key("tiny"), name_key("channel"), 3)))).random(4)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(stream(7, "tiny", np.int64(3)).random(3), stream(7, "tiny", 3).random(3))


def test_streams_differ_by_every_name_and_root_seed():
    draws = {
        key: stream(*key).random(3).tobytes()
        for key in [(1, "s", "channel", 0), (1, "s", "channel", 1), (1, "s", "rl", 0), (1, "t", "channel", 0), (2, "s", "channel", 0)]
    }
    assert len(set(draws.values())) == len(draws)
    assert stream(1, "s", "channel", 0).random(3).tobytes() == draws[(1, "s", "channel", 0)]


def test_stream_is_stable_across_processes():
    code = ("from uavmaneuver.core.streams import stream, name_key; "
            "print(repr(stream(20240607, 'tiny', 'channel', 5).random()), name_key('enhanced_plos'))")
    values = set()
    for hash_seed in ("0", "12345"):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
        values.add(out.stdout.strip())
    here = f"{stream(20240607, 'tiny', 'channel', 5).random()!r} {name_key('enhanced_plos')}"
    assert values == {here}


# -- compiled draws are numpy's draws ----------------------------------------------------------

def test_compiled_block_draws_are_numpys_draws_in_the_same_order():
    """Normals and uniforms interleaved, over enough draws to visit the ziggurat's wedges and tail."""
    names = [(11, "x", i) for i in range(5)]
    state = states(stream(*n) for n in names)
    blocks = [standard_normal_block(state, 40_000), uniform_block(state, 3), standard_normal_block(state, 7)]
    for i, n in enumerate(names):
        g = stream(*n)
        expected = [g.standard_normal(40_000), g.random(3), g.standard_normal(7)]
        for block, want in zip(blocks, expected):
            np.testing.assert_array_equal(block[:, i], want)
    z = blocks[0]
    assert np.abs(z).max() > 3.7  # ziggurat_nor_r = 3.654: the tail was drawn
    assert np.array_equal(states(stream(*n) for n in names), states(stream(*n) for n in names))


def test_compiled_draws_advance_the_state_copy_not_the_generator():
    g = stream(3, "y")
    state = states([g])
    first = uniform_block(state, 4)[:, 0]
    np.testing.assert_array_equal(uniform_block(state, 2)[:, 0], stream(3, "y").random(6)[4:])
    np.testing.assert_array_equal(g.random(4), first)  # g itself did not move


def test_compiled_draws_need_sfc64_generators():
    with pytest.raises(ValueError, match="SFC64"):
        states([np.random.default_rng(1)])


def test_editing_any_module_moves_the_compiled_code_cache(tmp_path):
    """numba checks a cached function against its own file only, and our loops inline helpers
    from other modules: editing a helper must lead to a fresh cache, and nothing else may."""
    import shutil

    import uavmaneuver

    copy = tmp_path / "uavmaneuver"
    shutil.copytree(Path(uavmaneuver.__file__).parent, copy, ignore=shutil.ignore_patterns("__pycache__"))

    def cache_dir():
        code = "import numba, uavmaneuver.core.jit; print(numba.config.CACHE_DIR)"
        env = {**os.environ, "PYTHONPATH": str(tmp_path)}
        env.pop("NUMBA_CACHE_DIR", None)
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                              check=True).stdout.strip()

    first = cache_dir()
    assert first.startswith(str(copy / "__pycache__")) and cache_dir() == first
    with open(copy / "streams.py", "a") as f:
        f.write("\n# an edit to a helper module\n")
    assert cache_dir() != first


def test_a_copy_of_the_same_sources_finds_their_compiled_code(tmp_path):
    """The cache path holds the sources' hash, not their folder: a second copy of the package in
    another folder loads what the first compiled, and an edited copy compiles afresh."""
    import shutil

    import uavmaneuver

    def copy(name):
        dest = tmp_path / name / "uavmaneuver"
        shutil.copytree(Path(uavmaneuver.__file__).parent, dest, ignore=shutil.ignore_patterns("__pycache__"))
        return dest

    def hits_and_misses(package):
        code = ("from uavmaneuver.core.draws import standard_normal_block as f; from uavmaneuver.core.streams import "
                "states, stream; f(states([stream(1, 'z')]), 4); print(sum(f.stats.cache_hits.values()), "
                "sum(f.stats.cache_misses.values()))")
        env = {**os.environ, "PYTHONPATH": str(package.parent), "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
        return tuple(int(n) for n in out.stdout.split())

    first, second, edited = copy("a"), copy("b"), copy("c")
    with open(edited / "streams.py", "a") as f:
        f.write("\n# an edit to a helper module\n")
    assert hits_and_misses(first) == (0, 1)
    assert hits_and_misses(second) == (1, 0)
    assert hits_and_misses(edited) == (0, 1)


def test_compiled_normals_are_standard_normal():
    z = standard_normal_block(states([stream(5, "z")]), 200_000)[:, 0]
    assert stats.kstest(z, "norm").pvalue > 1e-3
    assert abs(z.mean()) < 0.01 and abs(z.var() - 1) < 0.01


# -- batching of seeds ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def q0(scenario, channel, plos_expert, params):
    return pretrain(scenario, channel, plos_expert, params, "value_iteration", {}, None)[0]


def run(name, scenario, channel, seeds, params, plos_expert, q0, root_seed, scenario_name, chunk_slots=128):
    return run_policy(name, scenario, channel, seeds, root_seed=root_seed, scenario_name=scenario_name,
                      params=params, q0=q0, expert=plos_expert, chunk_slots=chunk_slots)


@pytest.mark.parametrize("name", RANDOMISED)
def test_batching_does_not_change_a_seeds_results(name, scenario, channel, params, plos_expert, q0, root_seed,
                                                  scenario_name):
    args = (scenario, channel)
    kw = dict(params=params, plos_expert=plos_expert, q0=q0, root_seed=root_seed, scenario_name=scenario_name)
    whole = run(name, *args, list(range(6)), **kw)
    singles = [run(name, *args, [s], **kw) for s in range(6)]
    halves = [run(name, *args, [3, 4, 5], **kw), run(name, *args, [0, 1, 2], **kw)]
    keys = KEYS + (("q_final",) if name != "random" else ())
    for key in keys:
        np.testing.assert_array_equal(np.concatenate([p[key] for p in singles]), whole[key])
        np.testing.assert_array_equal(np.concatenate([halves[1][key], halves[0][key]]), whole[key])
        assert whole[key].dtype == singles[0][key].dtype
    np.testing.assert_array_equal(whole["seeds"], np.arange(6))
    # the seeds do differ from each other
    assert len({whole["cell"][s].tobytes() for s in range(6)}) == 6


def test_load_runs_reassembles_batches_in_seed_order(tmp_path, scenario, channel, params, plos_expert, q0,
                                                     root_seed, scenario_name):
    kw = dict(params=params, plos_expert=plos_expert, q0=q0, root_seed=root_seed, scenario_name=scenario_name)
    whole = run("rl", scenario, channel, list(range(6)), **kw)
    paths = []
    for i, seeds in enumerate(([3, 4, 5], [0, 1, 2])):
        part = run("rl", scenario, channel, seeds, **kw)
        paths.append(tmp_path / f"part{i}.npz")
        save_npz(paths[-1], part, {"seeds": seeds})
    loaded = load_runs(paths)
    np.testing.assert_array_equal(loaded["seeds"], np.arange(6))
    for key in KEYS:
        np.testing.assert_array_equal(loaded[key], whole[key])


# -- horizon prefix -------------------------------------------------------------------------

@pytest.mark.parametrize("mobility", ["waypoints", "random_waypoint"])
def test_a_shorter_horizon_is_a_prefix_of_the_longer_scenario(scenario_cfg, mobility):
    if mobility == "random_waypoint":
        scenario_cfg["buildings"] = {"layout": "manhattan", "block_m": 10.0, "street_m": 10.0, "height_m": 20.0}
        scenario_cfg["users"] = {"mobility": "random_waypoint", "n_users": 3, "speed_m_per_slot": 1.0}
    n = 300 if mobility == "waypoints" else 100  # random walks draw waypoints for the whole horizon
    short = build_scenario(scenario_cfg, n, 9, "prefix")
    long = build_scenario(scenario_cfg, 2 * n, 9, "prefix")
    np.testing.assert_array_equal(short.users_xy, long.users_xy[:n])
    np.testing.assert_array_equal(short.los, long.los[:n])
    np.testing.assert_array_equal(short.buildings, long.buildings)


@pytest.mark.parametrize("name", RANDOMISED + ("heuristic",))
def test_a_shorter_horizon_gives_the_first_slots_of_a_longer_run(name, scenario_cfg, channel, params, plos_expert,
                                                                 root_seed):
    short = build_scenario(scenario_cfg, 300, root_seed, "prefix")
    long = build_scenario(scenario_cfg, 600, root_seed, "prefix")
    q0 = pretrain(short, channel, plos_expert, params, "value_iteration", {}, None)[0]
    kw = dict(params=params, plos_expert=plos_expert, q0=q0, root_seed=root_seed, scenario_name="prefix")
    a = run(name, short, channel, [0, 1, 2], **kw)
    b = run(name, long, channel, [0, 1, 2], **kw)
    assert b["rate"].shape == (3, 600)
    for key in KEYS:
        np.testing.assert_array_equal(a[key], b[key][:, :300])


@pytest.mark.parametrize("name", RANDOMISED)
def test_chunk_size_does_not_change_a_run(name, scenario, channel, params, plos_expert, q0, root_seed, scenario_name):
    """The streams are consumed sequentially, so serving the horizon in chunks of any size draws the
    same numbers (the per-slot reference loop relies on this)."""
    kw = dict(params=params, plos_expert=plos_expert, q0=q0, root_seed=root_seed, scenario_name=scenario_name)
    base = run(name, scenario, channel, [0, 4], chunk_slots=128, **kw)
    for chunk_slots in (7, 300, 1000):
        other = run(name, scenario, channel, [0, 4], chunk_slots=chunk_slots, **kw)
        for key in KEYS:
            np.testing.assert_array_equal(other[key], base[key])


# -- which numbers a run depends on -----------------------------------------------------------

def test_policy_key_names_the_exploration_stream(scenario, channel, params, root_seed, scenario_name):
    env = Environment(scenario, channel, [0, 1], root_seed, scenario_name, chunk_slots=128)
    q0 = np.zeros((scenario.grid.n_cells, 5))
    a = simulate(OnlineQLearner(q0, params, scenario.grid.transitions()), env, "rl")
    b = simulate(OnlineQLearner(q0, params, scenario.grid.transitions()), env, "rl_variant")
    c = simulate(OnlineQLearner(q0, params, scenario.grid.transitions()), env, "rl")
    assert not np.array_equal(a["cell"], b["cell"])
    np.testing.assert_array_equal(a["cell"], c["cell"])
    np.testing.assert_array_equal(a["rate"], c["rate"])
    # both start at the same cell and see the same channel there
    np.testing.assert_array_equal(a["rate"][:, 0], b["rate"][:, 0])


def test_policies_share_the_channel_of_a_seed(scenario, channel, params, plos_expert, q0, root_seed, scenario_name):
    """Common random numbers: whenever two policies put the UAV in the same cell, they measure the same rate."""
    kw = dict(params=params, plos_expert=plos_expert, q0=q0, root_seed=root_seed, scenario_name=scenario_name)
    runs = {name: run(name, scenario, channel, [0, 1, 2], **kw) for name in ("rl", "enhanced_plos", "heuristic", "random")}
    names = list(runs)
    shared = 0
    for i, x in enumerate(names):
        for y in names[i + 1:]:
            same = runs[x]["cell"] == runs[y]["cell"]
            np.testing.assert_array_equal(runs[x]["rate"][same], runs[y]["rate"][same])
            shared += same.sum()
    assert shared > 100
    # a different seed is a different channel
    r = runs["heuristic"]["rate"]
    assert not np.array_equal(r[0], r[1])


def test_los_users_counts_the_users_in_los_of_the_uav(scenario, channel, params, plos_expert, q0, root_seed,
                                                     scenario_name):
    out = run("enhanced_plos", scenario, channel, [0, 1], params, plos_expert, q0, root_seed, scenario_name)
    for s in range(2):
        for n in range(0, scenario.n_slots, 7):
            assert out["los_users"][s, n] == scenario.los[n, :, out["cell"][s, n]].sum()
    assert out["rate"].dtype == np.float32 and out["cell"].dtype == np.int16
