"""ITU-R P.1410 cities, walks along their streets, and the LoS curve fitted to a building map."""

import numpy as np
import pytest
from scipy import stats

from uavmaneuver.physics import channel
from uavmaneuver.physics.channel import elevation_deg, fit_los_probability, los_probability, sample_los
from uavmaneuver.physics.geometry import SLIVER_M, inside_footprints, itu_city, manhattan_layout, segment_blocked
from uavmaneuver.physics.mobility import street_centre_lines, street_walk, street_waypoints

#: ITU-R P.1410 environments: (alpha, beta per km^2, gamma m)
ENVIRONMENTS = {
    "suburban": (0.1, 750.0, 8.0),
    "urban": (0.3, 500.0, 15.0),
    "dense_urban": (0.5, 300.0, 20.0),
    "high_rise": (0.5, 300.0, 50.0),
}
AREA_M, UAV_HEIGHT_M = 200.0, 100.0


def lattice(alpha, beta):
    """Pitch, building side and street width of the ITU lattice, m."""
    pitch = 1000.0 / np.sqrt(beta)
    return pitch, np.sqrt(alpha) * pitch, pitch - np.sqrt(alpha) * pitch


def built_share(boxes, area_m):
    return float(np.prod(boxes[:, 2:4] - boxes[:, :2], axis=1).sum() / area_m**2)


def dense_city(seed, jitter=0.5):
    """The densest city the walks must cope with: 60% built, 300 buildings per km^2, 40 m tall."""
    return itu_city(np.random.default_rng(seed), AREA_M, 0.6, 300.0, height_m=40.0, jitter=jitter)


# -- itu_city ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("jitter", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("env", ENVIRONMENTS)
def test_mean_built_up_share_is_alpha(env, jitter):
    alpha, beta, gamma = ENVIRONMENTS[env]
    rng = np.random.default_rng(101)
    shares = np.array([built_share(itu_city(rng, AREA_M, alpha, beta, gamma_m=gamma, jitter=jitter), AREA_M)
                       for _ in range(600)])
    pitch, side, _ = lattice(alpha, beta)
    # With a random phase the expectation is exactly alpha, less what the dropped slivers take away.
    sliver_loss = 2 * side * SLIVER_M / (pitch**2 * AREA_M)
    se = shares.std(ddof=1) / np.sqrt(len(shares))
    assert se > 0
    assert abs(shares.mean() - alpha) <= 3 * se + sliver_loss


@pytest.mark.parametrize("jitter", [0.5, 1.0])
def test_buildings_per_km2_is_beta_away_from_the_border(jitter):
    alpha, beta, gamma = ENVIRONMENTS["dense_urban"]
    rng = np.random.default_rng(7)
    counts = []
    for _ in range(30):
        boxes = itu_city(rng, 2000.0, alpha, beta, gamma_m=gamma, jitter=jitter)
        centre = (boxes[:, :2] + boxes[:, 2:4]) / 2
        counts.append(np.all(np.abs(centre) < 500.0, axis=1).sum())  # the central km^2: nothing clipped
    counts = np.array(counts)
    assert abs(counts.mean() - beta) <= 3 * counts.std(ddof=1) / np.sqrt(len(counts)) + 1e-9


@pytest.mark.parametrize("jitter", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("env", ENVIRONMENTS)
def test_buildings_never_overlap_and_streets_keep_their_minimum_width(env, jitter):
    alpha, beta, gamma = ENVIRONMENTS[env]
    _, _, street = lattice(alpha, beta)
    rng = np.random.default_rng(3)
    for _ in range(10):
        b = itu_city(rng, AREA_M, alpha, beta, gamma_m=gamma, jitter=jitter)
        i, j = np.triu_indices(len(b), k=1)
        # separation of two boxes: their largest gap along x or y (< 0 exactly when they overlap)
        gap = np.max([b[j, 0] - b[i, 2], b[i, 0] - b[j, 2], b[j, 1] - b[i, 3], b[i, 1] - b[j, 3]], axis=0)
        assert gap.min() >= (1 - jitter) * street - 1e-9


@pytest.mark.parametrize("env", ENVIRONMENTS)
def test_buildings_lie_inside_the_area_and_only_border_pieces_are_cut(env):
    alpha, beta, gamma = ENVIRONMENTS[env]
    _, side, _ = lattice(alpha, beta)
    rng = np.random.default_rng(11)
    for _ in range(20):
        b = itu_city(rng, AREA_M, alpha, beta, gamma_m=gamma, jitter=1.0)
        assert np.all(b[:, :4] >= -AREA_M / 2) and np.all(b[:, :4] <= AREA_M / 2)
        sides = b[:, 2:4] - b[:, :2]
        on_border = np.isin(b[:, :4], [-AREA_M / 2, AREA_M / 2])
        cut = on_border[:, :2] | on_border[:, 2:]  # (B, 2): clipped in x, in y
        np.testing.assert_allclose(sides[~cut], side, rtol=1e-12)
        assert np.all(sides[cut] >= SLIVER_M) and np.all(sides <= side * (1 + 1e-12))


def test_dense_urban_in_200_m_has_the_documented_sizes():
    pitch, side, street = lattice(*ENVIRONMENTS["dense_urban"][:2])
    assert (round(side, 1), round(street, 1), round(300 * (AREA_M / 1000) ** 2)) == (40.8, 16.9, 12)
    boxes = itu_city(np.random.default_rng(0), AREA_M, 0.5, 300.0, height_m=40.0)
    assert np.isclose(np.prod(boxes[:, 2:4] - boxes[:, :2], axis=1).max(), side**2)


def test_fixed_heights_are_exact():
    boxes = itu_city(np.random.default_rng(4), AREA_M, 0.3, 500.0, height_m=40.0)
    assert len(boxes) > 10
    np.testing.assert_array_equal(boxes[:, 4], 40.0)


@pytest.mark.parametrize("env", ["dense_urban", "high_rise"])
def test_heights_are_rayleigh_with_scale_gamma(env):
    alpha, beta, gamma = ENVIRONMENTS[env]
    rng = np.random.default_rng(2)
    heights = np.concatenate([itu_city(rng, 2000.0, alpha, beta, gamma_m=gamma)[:, 4] for _ in range(8)])
    assert len(heights) > 9000
    assert stats.kstest(heights, stats.rayleigh(scale=gamma).cdf).pvalue > 0.01
    # the test has the power to see gamma mistaken for the mean height
    assert stats.kstest(heights, stats.rayleigh(scale=gamma * np.sqrt(np.pi / 2)).cdf).pvalue < 1e-6
    se = gamma * np.sqrt((4 - np.pi) / 2) / np.sqrt(len(heights))
    assert abs(heights.mean() - gamma * np.sqrt(np.pi / 2)) <= 3 * se


def test_cities_are_seeded():
    city = itu_city(np.random.default_rng(5), AREA_M, 0.5, 300.0, gamma_m=20.0)
    np.testing.assert_array_equal(city, itu_city(np.random.default_rng(5), AREA_M, 0.5, 300.0, gamma_m=20.0))
    assert not np.array_equal(city, itu_city(np.random.default_rng(6), AREA_M, 0.5, 300.0, gamma_m=20.0))


@pytest.mark.parametrize("kwargs, message", [
    (dict(alpha=0.0), r"alpha .* \(0, 1\), got 0.0"),
    (dict(alpha=1.0), r"alpha .* \(0, 1\), got 1.0"),
    (dict(alpha=-0.2), r"alpha .* got -0.2"),
    (dict(beta_per_km2=0.0), r"beta_per_km2 .* > 0, got 0.0"),
    (dict(beta_per_km2=-5.0), r"beta_per_km2 .* got -5.0"),
    (dict(height_m=40.0, gamma_m=20.0), "exactly one of height_m .* and gamma_m"),
    (dict(gamma_m=None), "exactly one of height_m .* and gamma_m"),
    (dict(gamma_m=0.0), "gamma_m must be > 0, got 0.0"),
    (dict(height_m=-1.0, gamma_m=None), "height_m must be > 0, got -1.0"),
    (dict(jitter=1.5), r"jitter must be in \[0, 1\], got 1.5"),
    (dict(area_m=0.0), "area_m must be > 0"),
])
def test_bad_city_parameters_raise(kwargs, message):
    args = dict(area_m=AREA_M, alpha=0.5, beta_per_km2=300.0, gamma_m=20.0) | kwargs
    with pytest.raises(ValueError, match=message):
        itu_city(np.random.default_rng(0), **args)


# -- walks along the streets ------------------------------------------------------------------------

def test_street_centre_lines_of_a_manhattan_city_are_its_streets():
    boxes = manhattan_layout(np.random.default_rng(0), AREA_M, 40.0, 10.0, 40.0)
    expected = [-97.5, -50.0, 0.0, 50.0, 97.5]  # half streets of 5 m along the border
    for lines in street_centre_lines(AREA_M, boxes):
        np.testing.assert_allclose(lines, expected)
    # an empty city has one street each way; a fully built one has none
    assert [lines.tolist() for lines in street_centre_lines(AREA_M, np.zeros((0, 5)))] == [[0.0], [0.0]]
    full = np.array([[-100.0, -100.0, 100.0, 100.0, 10.0]])
    with pytest.raises(ValueError, match="no street crosses the area"):
        street_waypoints(np.random.default_rng(0), AREA_M, full, 100.0)


@pytest.mark.parametrize("jitter", [0.5, 1.0])
def test_street_centre_lines_of_dense_cities_are_free(jitter):
    half = AREA_M / 2
    for seed in range(10):
        boxes = dense_city(seed, jitter)
        x_lines, y_lines = street_centre_lines(AREA_M, boxes)
        assert len(x_lines) >= 3 and len(y_lines) >= 3
        ends = [np.c_[x_lines, np.full_like(x_lines, -half), 0 * x_lines],
                np.c_[x_lines, np.full_like(x_lines, half), 0 * x_lines]]
        assert not segment_blocked(*ends, boxes).any()
        ends = [np.c_[np.full_like(y_lines, -half), y_lines, 0 * y_lines],
                np.c_[np.full_like(y_lines, half), y_lines, 0 * y_lines]]
        assert not segment_blocked(*ends, boxes).any()


@pytest.mark.parametrize("jitter", [0.5, 1.0])
def test_street_walks_in_dense_cities_never_enter_a_building(jitter):
    speed, n_slots = 1.0, 4000
    for seed in range(6):
        boxes = dense_city(seed, jitter)
        for user in range(3):
            walk = street_walk(np.random.default_rng([seed, user]), AREA_M, boxes, speed, n_slots)
            assert walk.shape == (n_slots, 2)
            assert np.all(np.abs(walk) <= AREA_M / 2)
            assert not inside_footprints(walk, boxes).any()
            legs = street_waypoints(np.random.default_rng([seed, user]), AREA_M, boxes, speed * (n_slots - 1))
            ground = np.zeros((len(legs) - 1, 1))
            assert not segment_blocked(np.c_[legs[:-1], ground], np.c_[legs[1:], ground], boxes).any()
            steps = np.linalg.norm(np.diff(walk, axis=0), axis=1)
            assert steps.max() <= speed + 1e-9
            assert np.mean(np.isclose(steps, speed)) > 0.95  # straight on, except around corners
            assert steps[-1] > 0  # still walking at the end of the horizon
            if jitter == 0.5:
                # streets are >= 6.5 m wide here, more than twice the step, so even a slot's chord
                # across a corner stays in the crossing
                ground = np.zeros((n_slots - 1, 1))
                assert not segment_blocked(np.c_[walk[:-1], ground], np.c_[walk[1:], ground], boxes).any()


def test_street_walks_are_seeded():
    boxes = dense_city(0)
    walk = street_walk(np.random.default_rng(9), AREA_M, boxes, 0.5, 500)
    np.testing.assert_array_equal(walk, street_walk(np.random.default_rng(9), AREA_M, boxes, 0.5, 500))
    assert not np.array_equal(walk, street_walk(np.random.default_rng(10), AREA_M, boxes, 0.5, 500))
    still = street_walk(np.random.default_rng(9), AREA_M, boxes, 0.0, 5)
    np.testing.assert_array_equal(still, np.repeat(walk[:1], 5, axis=0))  # same start, no motion
    with pytest.raises(ValueError, match="speed_m_per_slot must be >= 0"):
        street_walk(np.random.default_rng(9), AREA_M, boxes, -1.0, 5)


def test_street_walks_turn_like_the_manhattan_model():
    boxes = manhattan_layout(np.random.default_rng(0), 2000.0, 40.0, 10.0, 40.0)
    pts = street_waypoints(np.random.default_rng(1), 2000.0, boxes, 200_000.0)
    heading = np.sign(np.diff(pts, axis=0))  # (W - 1, 2): unit steps along x or y
    inner = np.all(np.abs(pts[1:-1]) < 990.0, axis=1)  # crossings with four streets
    before, after = heading[:-1][inner], heading[1:][inner]
    straight = np.all(before == after, axis=1)
    back = np.all(before == -after, axis=1)
    assert not back.any()
    n = len(straight)
    assert n > 3000
    assert abs(straight.mean() - 0.5) <= 3 * np.sqrt(0.25 / n)


# -- LoS probability fitted to a city ---------------------------------------------------------------

FIT_CITIES = {
    "suburban": dict(alpha=0.1, beta_per_km2=750.0, gamma_m=8.0),
    "urban": dict(alpha=0.3, beta_per_km2=500.0, gamma_m=15.0),
    "high_rise": dict(alpha=0.5, beta_per_km2=300.0, gamma_m=50.0),
    "paper_like": dict(alpha=0.5, beta_per_km2=300.0, height_m=40.0),
    "almost_all_los": dict(alpha=0.02, beta_per_km2=300.0, height_m=5.0),
    "almost_all_nlos": dict(alpha=0.6, beta_per_km2=300.0, height_m=1000.0),
}
#: Largest gap we allow between the fitted curve and a city's true LoS share in an elevation band,
#: beyond sampling noise: the two-parameter S-curve cannot follow every city's profile. Over these
#: cities the gap is at most 0.05 when measured with 10^6 samples per city.
MODEL_MISFIT = 0.06


@pytest.mark.parametrize("name", FIT_CITIES)
def test_fitted_curve_predicts_the_los_share_per_elevation_band(name):
    city = itu_city(np.random.default_rng(1), AREA_M, **FIT_CITIES[name])
    C, D = fit_los_probability(city, UAV_HEIGHT_M, AREA_M, np.random.default_rng(5))
    theta, los = sample_los(city, UAV_HEIGHT_M, AREA_M, np.random.default_rng(6), 20000)  # independent
    edges = np.quantile(theta, np.linspace(0, 1, 8))  # 7 bands of equal counts
    band = np.clip(np.searchsorted(edges, theta, side="right") - 1, 0, 6)
    for b in range(7):
        predicted = los_probability(theta[band == b], C, D).mean()
        n = np.sum(band == b)
        se = np.sqrt(predicted * (1 - predicted) / n)
        assert abs(los[band == b].mean() - predicted) <= 3 * se + MODEL_MISFIT, (name, b, C, D)


def test_fit_is_the_maximum_likelihood_point():
    """At an interior optimum of the logistic likelihood the score equations hold on the fitting
    sample: the mean fitted probability is the LoS share, and residuals are uncorrelated with
    the elevation."""
    city = itu_city(np.random.default_rng(1), AREA_M, **FIT_CITIES["urban"])
    C, D = fit_los_probability(city, UAV_HEIGHT_M, AREA_M, np.random.default_rng(5))
    theta, los = sample_los(city, UAV_HEIGHT_M, AREA_M, np.random.default_rng(5))
    residual = los_probability(theta, C, D) - los
    assert abs(residual.mean()) < 1e-6 and abs((residual * theta).mean()) < 1e-5
    assert 0.3 < los.mean() < 0.9  # a real mixture, not a degenerate city


def test_fit_is_seeded():
    city = itu_city(np.random.default_rng(1), AREA_M, **FIT_CITIES["paper_like"])
    first = fit_los_probability(city, UAV_HEIGHT_M, AREA_M, np.random.default_rng(8), n_samples=5000)
    assert first == fit_los_probability(city, UAV_HEIGHT_M, AREA_M, np.random.default_rng(8), n_samples=5000)
    assert first != fit_los_probability(city, UAV_HEIGHT_M, AREA_M, np.random.default_rng(9), n_samples=5000)


def test_an_empty_city_gets_a_curve_that_is_one_everywhere():
    C, D = fit_los_probability(np.zeros((0, 5)), UAV_HEIGHT_M, AREA_M, np.random.default_rng(0))
    assert los_probability(np.linspace(0.0, 90.0, 91), C, D).min() > 0.999


def test_a_city_without_los_gets_a_curve_that_is_zero_everywhere(monkeypatch):
    theta = np.linspace(20.0, 90.0, 100)
    monkeypatch.setattr(channel, "sample_los", lambda *args: (theta, np.zeros(100, dtype=bool)))
    C, D = fit_los_probability(np.zeros((0, 5)), UAV_HEIGHT_M, AREA_M, np.random.default_rng(0))
    assert los_probability(np.linspace(0.0, 90.0, 91), C, D).max() < 1e-3


def test_los_samples_cover_the_elevations_of_the_area():
    city = itu_city(np.random.default_rng(1), AREA_M, **FIT_CITIES["paper_like"])
    theta, los = sample_los(city, UAV_HEIGHT_M, AREA_M, np.random.default_rng(0), 5000)
    assert theta.shape == los.shape == (5000,) and los.dtype == bool
    assert theta.min() >= elevation_deg(AREA_M * np.sqrt(2), UAV_HEIGHT_M) and theta.max() <= 90.0
    full = np.array([[-100.0, -100.0, 100.0, 100.0, 10.0]])
    with pytest.raises(ValueError, match="under 1% of the area is free ground"):
        sample_los(full, UAV_HEIGHT_M, AREA_M, np.random.default_rng(0), 100)


def test_the_paper_constants_predict_los_almost_everywhere_in_its_area():
    """C = 10, D = 0.6 at H = 100 m over 200 m x 200 m: the lowest elevation is seen corner to
    corner (19.47 deg), where p_LoS = 0.967; the curve rises with elevation, so every link in the
    area is predicted LoS with probability >= 0.967, while the paper's city is mostly NLoS."""
    lowest = elevation_deg(AREA_M * np.sqrt(2), UAV_HEIGHT_M)
    assert lowest == pytest.approx(19.471, abs=1e-3)
    assert los_probability(lowest, 10.0, 0.6) == pytest.approx(0.9671, abs=1e-4)
    axis = np.linspace(-AREA_M / 2, AREA_M / 2, 21)
    ground = np.stack(np.meshgrid(axis, axis), axis=-1).reshape(-1, 1, 2)
    horizontal = np.linalg.norm(ground - ground.reshape(1, -1, 2), axis=-1)  # every pair of grid points
    assert los_probability(elevation_deg(horizontal, UAV_HEIGHT_M), 10.0, 0.6).min() == pytest.approx(0.9671, abs=1e-4)
