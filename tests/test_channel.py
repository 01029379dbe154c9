"""Small-scale fading, shadowing, path loss, the expert models and the environment's channel."""

import math

import numpy as np
import pytest
from scipy import stats

from uavmaneuver.core.streams import stream
from uavmaneuver.physics.channel import (
    ExpertModel,
    LinkState,
    SegmentedChannel,
    elevation_deg,
    fading_from_normals,
    los_probability,
    rician_power,
)
from uavmaneuver.physics.environment import Environment
from uavmaneuver.units import db_to_linear, dbm_to_watt

K_VALUES = [0.0, 1.0, 10.0, 31.6]

#: variance of 10 log10(X) for X ~ Exp(1) (Rayleigh power): (10 / ln 10)^2 * pi^2 / 6
RAYLEIGH_DB_VARIANCE = (10.0 / math.log(10.0)) ** 2 * math.pi**2 / 6.0


# -- units ------------------------------------------------------------------------

def test_decibel_conversions():
    np.testing.assert_allclose(db_to_linear([0.0, 10.0, -30.0, 3.0]), [1.0, 10.0, 1e-3, 1.9952623])
    np.testing.assert_allclose(dbm_to_watt([30.0, 0.0, 23.0]), [1.0, 1e-3, 0.19952623])


# -- small-scale fading -------------------------------------------------------------

@pytest.mark.parametrize("k", K_VALUES + [100.0])
def test_rician_power_has_unit_mean(k):
    rng = np.random.default_rng(int(k * 10) + 1)
    power = rician_power(rng, k, 400_000)
    stderr = power.std(ddof=1) / math.sqrt(power.size)
    assert abs(power.mean() - 1.0) < 4.5 * stderr
    # and the spread of |g|^2 is the Rician one: Var = (1 + 2K) / (K + 1)^2
    np.testing.assert_allclose(power.var(), (1 + 2 * k) / (k + 1) ** 2, rtol=0.02)


@pytest.mark.parametrize("k", K_VALUES)
def test_rician_amplitude_follows_the_rice_distribution(k):
    rng = np.random.default_rng(1000 + int(k * 10))
    amplitude = np.sqrt(rician_power(rng, k, 20_000))
    if k == 0:
        law = stats.rayleigh(scale=math.sqrt(0.5))
    else:
        law = stats.rice(b=math.sqrt(2 * k), scale=math.sqrt(1 / (2 * (k + 1))))
    assert stats.kstest(amplitude, law.cdf).pvalue > 0.01


def test_rician_amplitude_is_not_the_wrong_k():
    # the KS test above has power: K = 10 draws are rejected against the K = 1 law
    amplitude = np.sqrt(rician_power(np.random.default_rng(9), 10.0, 20_000))
    law = stats.rice(b=math.sqrt(2), scale=math.sqrt(1 / 4))
    assert stats.kstest(amplitude, law.cdf).pvalue < 1e-6


def test_rician_power_shapes_and_seeding():
    assert rician_power(np.random.default_rng(0), 1.0, 5).shape == (5,)
    assert rician_power(np.random.default_rng(0), 1.0, (3, 4)).shape == (3, 4)
    a = rician_power(np.random.default_rng(4), 2.0, (6,))
    b = rician_power(np.random.default_rng(4), 2.0, (6,))
    np.testing.assert_array_equal(a, b)
    assert (a > 0).all()


@pytest.mark.parametrize("k", [-1.0, -1e-9, [1.0, -2.0]])
def test_rician_power_rejects_negative_k(k):
    with pytest.raises(ValueError, match="k_factor"):
        rician_power(np.random.default_rng(0), k, 10)


def test_fading_from_normals_hand_values():
    # K = 0: |w|^2 / 2 per unit normal pair -> (1 + 1) / 2
    assert fading_from_normals(1.0, 1.0, 0.0) == pytest.approx(1.0)
    # K = 1: (sqrt(1/2) + 0.5 * 1)^2 + (0.5 * 2)^2
    assert fading_from_normals(1.0, 2.0, 1.0) == pytest.approx((math.sqrt(0.5) + 0.5) ** 2 + 1.0)
    # no scattering draws: the specular power K / (K + 1)
    assert fading_from_normals(0.0, 0.0, 9.0) == pytest.approx(0.9)


# -- shadowing ------------------------------------------------------------------------

def shadowing_db_samples(state, n, seed):
    """10 log10 of the shadowing factor alone: the random factor over the fading of the same draws."""
    rng = np.random.default_rng(seed)
    zs, zr, zi = rng.standard_normal((3, n))
    xi = state.random_factor(zs, zr, zi) / state.random_factor(np.zeros(n), zr, zi)
    return 10 * np.log10(xi)


@pytest.mark.parametrize("spread, expected_var", [("variance_db2", {"los": 2.0, "nlos": 5.0}),
                                                   ("std_db", {"los": 4.0, "nlos": 25.0})])
def test_shadowing_width_is_read_as_configured(channel_cfg, spread, expected_var):
    channel_cfg["shadowing_spread"] = spread
    ch = SegmentedChannel.from_config(channel_cfg)
    for name in ("los", "nlos"):
        state = getattr(ch, name)
        assert state.shadowing_std_db == pytest.approx(math.sqrt(expected_var[name]))
        db = shadowing_db_samples(state, 200_000, seed=len(name))
        # sample variance of a normal: relative standard error sqrt(2 / n) = 0.3 %
        assert db.var(ddof=1) == pytest.approx(expected_var[name], rel=0.015)
        assert abs(db.mean()) < 5 * math.sqrt(expected_var[name] / db.size)


def test_shadowing_spread_defaults_to_variance(channel_cfg):
    del channel_cfg["shadowing_spread"]
    ch = SegmentedChannel.from_config(channel_cfg)
    assert ch.los.shadowing_std_db == pytest.approx(math.sqrt(2.0))
    assert ch.nlos.shadowing_std_db == pytest.approx(math.sqrt(5.0))


def test_bad_shadowing_spread_names_the_allowed_values(channel_cfg):
    channel_cfg["shadowing_spread"] = "sigma"
    with pytest.raises(ValueError, match=r"channel\.shadowing_spread.*'variance_db2'.*'std_db'.*'sigma'"):
        SegmentedChannel.from_config(channel_cfg)


def test_negative_shadowing_width_is_rejected(channel_cfg):
    channel_cfg["nlos"]["shadowing_db"] = -1.0
    with pytest.raises(ValueError, match=r"channel\.nlos\.shadowing_db.*>= 0"):
        SegmentedChannel.from_config(channel_cfg)


# -- path loss and the segmented channel --------------------------------------------------

def test_segmented_channel_from_config_hand_values(channel):
    assert channel.snr_scale == pytest.approx(10 ** 10.3)  # 23 dBm over -80 dBm
    assert channel.los.k_linear == pytest.approx(10 ** 1.5)
    assert channel.nlos.k_linear == 0.0
    # LoS at 100 m: 10^10.3 * 1e-3 * 100^-2; NLoS: 10^10.3 * 1e-4 * 100^-4
    np.testing.assert_allclose(channel.mean_snr(np.array([True, False]), np.array([100.0, 100.0])),
                               [10 ** 3.3, 10 ** -1.7])
    assert LinkState(-30.0, 2.0, 1.0, None).mean_gain(10.0) == pytest.approx(1e-5)


@pytest.mark.parametrize("shape", [(7, 3, 40), (40,)])
def test_mean_snr_equals_both_states_then_choose_bit_for_bit(channel, shape):
    """Evaluating each link's path loss in its own state only is the same number as evaluating
    both and picking one: the stored runs and tables do not move."""
    rng = np.random.default_rng(3)
    los, distance = rng.random(shape) < 0.3, rng.uniform(100.0, 300.0, shape)
    both = channel.snr_scale * np.where(los, channel.los.mean_gain(distance), channel.nlos.mean_gain(distance))
    assert np.array_equal(channel.mean_snr(los, distance), both)
    # the flags broadcast against the distances, as np.where lets them
    row = los[..., :1]
    assert np.array_equal(channel.mean_snr(row, distance),
                          channel.snr_scale * np.where(row, channel.los.mean_gain(distance),
                                                       channel.nlos.mean_gain(distance)))


def test_environment_mean_snr_and_rates_match_a_direct_computation(scenario, channel, root_seed, scenario_name):
    env = Environment(scenario, channel, [0, 1, 2], root_seed, scenario_name, chunk_slots=64)
    rng = np.random.default_rng(3)
    cx, cy = scenario.grid.centres.T
    for _ in range(40):
        n, k, c = rng.integers(scenario.n_slots), rng.integers(scenario.n_users), rng.integers(36)
        ux, uy = scenario.users_xy[n, k]
        d = math.sqrt((ux - cx[c]) ** 2 + (uy - cy[c]) ** 2 + scenario.uav_height_m**2)
        los = bool(scenario.los[n, k, c])
        beta, alpha = (-30.0, 2.0) if los else (-40.0, 4.0)
        expected = 10 ** ((23.0 + 80.0) / 10) * 10 ** (beta / 10) * d**-alpha
        assert env.mean_snr[n, k, c] == pytest.approx(expected, rel=1e-12)
    for chunk in env.chunks():
        cells = rng.integers(0, 36, size=3)
        for t in (0, chunk.n_slots - 1):
            rate, _ = chunk.measure(t, cells)
            for s in range(3):
                snr = sum(
                    chunk.mean_snr[t, k, cells[s]]
                    * chunk.factors[int(chunk.los[t, k, cells[s]]), t, k, s]
                    for k in range(scenario.n_users)
                )
                assert rate[s] == pytest.approx(math.log2(1 + snr), rel=1e-12)


def test_chunk_factors_are_the_link_states_random_factors(scenario, channel, root_seed, scenario_name):
    """The chunk's draws turned into gains equal LinkState.random_factor on the same normals."""
    env = Environment(scenario, channel, [0, 4], root_seed, scenario_name, chunk_slots=50)
    chunk = next(env.chunks())
    z = chunk.normals  # (T, K, 3, S)
    for state, link in enumerate((channel.nlos, channel.los)):
        expected = link.random_factor(z[:, :, 0], z[:, :, 1], z[:, :, 2])
        np.testing.assert_allclose(chunk.factors[state], expected, rtol=1e-12)
    np.testing.assert_array_equal(z[:, :, :, 1].ravel(), stream(root_seed, scenario_name, "channel", 4).standard_normal(50 * scenario.n_users * 3))


def test_environment_draws_the_configured_shadowing_and_fading(scenario, channel, root_seed, scenario_name):
    env = Environment(scenario, channel, np.arange(40), root_seed, scenario_name, chunk_slots=128)
    los = np.concatenate([c.factors[1] for c in env.chunks()]).ravel()
    nlos = np.concatenate([c.factors[0] for c in env.chunks()]).ravel()
    assert los.size == nlos.size == scenario.n_slots * scenario.n_users * 40
    # NLoS: 10 log10 of shadowing x Rayleigh power has variance 5 + (Rayleigh in dB)
    assert np.var(10 * np.log10(nlos)) == pytest.approx(5.0 + RAYLEIGH_DB_VARIANCE, rel=0.03)
    # LoS: E[xi] E[|g|^2] with 10 log10 xi ~ N(0, 2) and unit-mean Rician fading
    sigma_ln = math.sqrt(2.0) * math.log(10) / 10
    assert los.mean() == pytest.approx(math.exp(sigma_ln**2 / 2), rel=0.01)
    # the LoS and NLoS factors share their random numbers (the same slot, user and seed)
    assert np.corrcoef(np.log(los), np.log(nlos))[0, 1] > 0.2


# -- probabilistic LoS and the expert ------------------------------------------------------

def test_los_probability_hand_values():
    C, D = 10.0, 0.6
    assert los_probability(10.0, C, D) == pytest.approx(1 / 11)  # theta = C
    assert los_probability(10.0 + math.log(10.0) / D, C, D) == pytest.approx(0.5)
    assert los_probability(90.0, C, D) == pytest.approx(1.0, abs=1e-15)
    assert los_probability(0.0, C, D) == pytest.approx(1 / (1 + 10 * math.exp(6.0)))
    # the urban values often quoted with this model
    assert los_probability(45.0, 9.61, 0.16) == pytest.approx(1 / (1 + 9.61 * math.exp(-0.16 * (45 - 9.61))))


@pytest.mark.parametrize("C, D", [(10.0, 0.6), (9.61, 0.16), (4.88, 0.43), (27.23, 0.08)])
def test_los_probability_increases_with_elevation(C, D):
    theta = np.linspace(0.0, 90.0, 901)
    p = los_probability(theta, C, D)
    assert np.all(np.diff(p) >= 0)  # non-decreasing (saturates at 1 in floating point)
    unsaturated = p[1:] < 0.999
    assert unsaturated.sum() > 50 and np.all(np.diff(p)[unsaturated] > 0)
    assert np.all((p > 0) & (p <= 1))


def test_elevation_angle():
    np.testing.assert_allclose(elevation_deg([100.0, 0.0, 100.0 * math.sqrt(3)], 100.0), [45.0, 90.0, 30.0])


def test_expert_models_hand_values():
    los = ExpertModel("los", -30.0, 2.0)
    assert los.mean_gain(40.0, 30.0) == pytest.approx(1e-3 / 2500.0)
    plos = ExpertModel("probabilistic_los", -30.0, 2.3, C=10.0, D=0.6, eta=0.1)
    height = 100.0
    theta = 10.0 + math.log(10.0) / 0.6  # p_LoS = 1/2 here
    horizontal = height / math.tan(math.radians(theta))
    d = math.hypot(horizontal, height)
    assert plos.mean_gain(horizontal, height) == pytest.approx((0.5 + 0.1 * 0.5) * 1e-3 * d**-2.3)
    # right below the UAV p_LoS ~ 1
    assert plos.mean_gain(0.0, height) == pytest.approx(1e-3 * height**-2.3, rel=1e-12)


def test_expert_from_config_and_bad_kind():
    e = ExpertModel.from_config({"kind": "probabilistic_los", "beta_db": -30, "alpha": 2.3, "C": 10, "D": 0.6, "eta": 0.1})
    assert (e.C, e.D, e.eta, e.alpha) == (10.0, 0.6, 0.1, 2.3)
    with pytest.raises(ValueError, match=r"'probabilistic_los' or 'los'.*'plos'"):
        ExpertModel.from_config({"kind": "plos", "beta_db": -30, "alpha": 2})
    with pytest.raises(ValueError, match=r"'probabilistic_los' or 'los'"):
        ExpertModel("nlos", -30.0, 2.0)
