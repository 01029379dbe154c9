"""Physics at several altitude levels: the LoS, distance, mean-SNR, expert and expected-rate
tables over states (cell, level) keep the one-level tables as their first level, bit for bit,
and agree at the other levels with a point-by-point brute force."""

import numpy as np
import pytest

from uavmaneuver.agents.oracle import expected_rates
from uavmaneuver.physics.channel import expert_rates, los_probability
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.geometry import line_of_sight, segment_blocked
from uavmaneuver.physics.scenario import Scenario, compute_los

LEVELS = (30.0, 36.0, 45.0)  # the tiny city's boxes are 15, 20 and 40 m tall: the 40 m one drops below
N_SLOTS = 40


@pytest.fixture(scope="module")
def flat(scenario):
    """The first slots of the tiny scenario, rebuilt (at its one level, the paper's case)."""
    users = scenario.users_xy[:N_SLOTS]
    los = compute_los(users, scenario.grid, scenario.buildings, scenario.uav_height_m)
    return Scenario(scenario.grid, scenario.uav_height_m, scenario.start_cell, scenario.buildings, users, los)


@pytest.fixture(scope="module")
def layered(flat):
    """The same at three levels, with the full maneuver set."""
    los = compute_los(flat.users_xy, flat.grid, flat.buildings, flat.uav_height_m, altitudes_m=LEVELS)
    return Scenario(flat.grid, flat.uav_height_m, flat.start_cell, flat.buildings, flat.users_xy, los, LEVELS, "full")


def level(table, j, n_cells):
    """Level j's columns of a table whose last axis is the states (level-major)."""
    return table[..., j * n_cells:(j + 1) * n_cells]


def test_the_first_level_is_the_one_level_table_bit_for_bit(flat, layered):
    c = flat.grid.n_cells
    assert layered.los.shape == flat.los.shape[:2] + (3 * c,) and layered.n_states == 3 * c
    assert np.array_equal(level(layered.los, 0, c), flat.los)
    slots = np.arange(N_SLOTS)
    assert np.array_equal(level(layered.distances(slots), 0, c), flat.distances(slots))
    assert flat.altitudes_m == (30.0,) and flat.n_states == c


def test_los_at_every_level_is_the_slab_test_at_that_altitude(flat, layered):
    c, users, centres = flat.grid.n_cells, flat.users_xy, flat.grid.centres
    changed = 0
    for j, height in enumerate(LEVELS):
        want = line_of_sight(users[:, :, None], centres[None, None], flat.buildings, height)
        start = np.concatenate([users, np.zeros(users.shape[:2] + (1,))], axis=-1)[:, :, None]
        end = np.concatenate([centres, np.full((c, 1), height)], axis=-1)[None, None]
        assert np.array_equal(level(layered.los, j, c), want)
        assert np.array_equal(level(layered.los, j, c), ~segment_blocked(start, end, flat.buildings))
        changed += int((level(layered.los, j, c) != flat.los).sum())
    assert changed > 0  # the levels see differently: the test compares something


def test_distances_and_mean_snr_use_each_levels_altitude(flat, layered, channel):
    c, slots = flat.grid.n_cells, np.arange(N_SLOTS)
    env = Environment(layered, channel, [0], 1, "tiny", chunk_slots=16)
    flat_env = Environment(flat, channel, [0], 1, "tiny", chunk_slots=16)
    assert np.array_equal(level(env.mean_snr, 0, c), flat_env.mean_snr)
    for j, height in enumerate(LEVELS):
        dxy = flat.users_xy[:, :, None, :] - flat.grid.centres[None, None]
        want = np.sqrt((dxy ** 2).sum(axis=-1) + height ** 2)
        np.testing.assert_allclose(level(layered.distances(slots), j, c), want, rtol=1e-14)
        los = level(layered.los, j, c)
        state = np.where(los, channel.los.mean_gain(want), channel.nlos.mean_gain(want))
        np.testing.assert_allclose(level(env.mean_snr, j, c), channel.snr_scale * state, rtol=1e-12)


def test_expert_rates_at_every_level_use_its_elevation(flat, layered, channel, plos_expert, los_expert):
    c, slots = flat.grid.n_cells, np.arange(0, N_SLOTS, 7)
    for expert in (plos_expert, los_expert):
        rates = expert_rates(layered, channel.snr_scale, expert, slots)
        assert rates.shape == (len(slots), 3 * c)
        assert np.array_equal(level(rates, 0, c), expert_rates(flat, channel.snr_scale, expert, slots))
        for j, height in enumerate(LEVELS):
            for n, slot in enumerate(slots):
                for cell, (x, y) in enumerate(flat.grid.centres):
                    ground = np.hypot(*(flat.users_xy[slot] - (x, y)).T)  # (K,)
                    p = 1.0 if expert.kind == "los" else los_probability(np.degrees(np.arctan(height / ground)),
                                                                           expert.C, expert.D)
                    gain = (p + expert.eta * (1 - p)) * 10 ** (expert.beta_db / 10) * np.hypot(ground, height) ** -expert.alpha
                    want = np.log2(1 + channel.snr_scale * gain.sum())
                    assert rates[n, j * c + cell] == pytest.approx(want, rel=1e-12)


def test_expected_rates_keep_the_first_level_and_average_each_levels_links(flat, layered, channel):
    c = flat.grid.n_cells
    one, _ = expected_rates(flat, channel, np.random.default_rng(4), n_samples=32)
    many, _ = expected_rates(layered, channel, np.random.default_rng(4), n_samples=32)
    assert many.shape == (N_SLOTS, 3 * c)
    assert np.array_equal(level(many, 0, c), one)
    # brute force at the other levels: the same draws, averaged link by link
    z = np.random.default_rng(4).standard_normal((3, 32, flat.n_users))
    f_los, f_nlos = channel.los.random_factor(*z), channel.nlos.random_factor(*z)  # (M, K)
    env = Environment(layered, channel, [0], 1, "tiny")
    for n in (0, 17, N_SLOTS - 1):
        for state in range(3 * c):
            los = layered.los[n, :, state]
            snr = env.mean_snr[n, :, state] * np.where(los, f_los, f_nlos)  # (M, K)
            assert many[n, state] == pytest.approx(np.log2(1 + snr.sum(axis=1)).mean(), rel=1e-12)


def test_a_layered_scenario_survives_its_file_and_the_papers_keeps_its_members(tmp_path, flat, layered):
    layered.save(tmp_path / "l.npz", {})
    back = Scenario.load(tmp_path / "l.npz")
    assert back.altitudes_m == LEVELS and back.maneuvers == "full" and np.array_equal(back.los, layered.los)
    flat.save(tmp_path / "f.npz", {})
    import zipfile

    assert "altitudes_m.npy" not in zipfile.ZipFile(tmp_path / "f.npz").namelist()
    assert Scenario.load(tmp_path / "f.npz").altitudes_m == (30.0,)


def test_compute_los_refuses_levels_that_do_not_start_at_h(flat):
    with pytest.raises(ValueError, match="must start at scenario.uav_height_m"):
        compute_los(flat.users_xy[:2], flat.grid, flat.buildings, 30.0, altitudes_m=(40.0, 50.0))
