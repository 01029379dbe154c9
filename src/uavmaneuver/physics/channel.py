"""The segmented air-to-ground channel and the expert (average-gain) models of the paper.

Channel power gain of user k at slot n (paper eq. 1 and Section IV):
``h = |g|^2 * xi * beta * d^-alpha`` with (beta, alpha, shadowing, Rician K) taken from the LoS or
the NLoS set depending on whether the user-UAV segment clears every building.
"""

from dataclasses import dataclass

import numpy as np

from ..units import db_to_linear, dbm_to_watt
from .geometry import check_buildings, inside_footprints, line_of_sight
from .noma import sum_rate, symmetric_rate

#: Bounds of the fitted S-curve's parameters (D per degree): wide enough for the ITU-R P.1410
#: environments (Al-Hourani et al. 2014 fit C of about 5 to 27 and D of 0.08 to 0.43), and finite,
#: so that a city without NLoS (LoS) links gets the flat curve (C_min, D_min) ~ 0.999
#: ((C_max, D_min) ~ 4e-4) at every elevation.
FIT_C_BOUNDS = (1e-3, 1e3)
FIT_D_BOUNDS = (1e-3, 5.0)


def rician_coefficients(k_factor):
    """LoS amplitude ``sqrt(K / (K + 1))`` and per-component scatter ``sqrt(1 / (2 (K + 1)))`` of
    unit-mean Rician fading with linear K-factor `k_factor`."""
    k = np.asarray(k_factor, float)
    return np.sqrt(k / (k + 1.0)), np.sqrt(1.0 / (2.0 * (k + 1.0)))


def rician_gain(z_real, z_imag, amplitude, scatter):
    """``|amplitude + scatter (z_real + j z_imag)|^2`` for standard normals z_real, z_imag."""
    re, im = amplitude + scatter * z_real, scatter * z_imag
    return re * re + im * im


def fading_from_normals(z_real, z_imag, k_factor):
    """Unit-mean Rician power gain built from two standard normals per draw.

    g = sqrt(K / (K + 1)) + sqrt(1 / (K + 1)) * w with w ~ CN(0, 1); returns |g|^2.
    Building the gain from given normals lets LoS and NLoS share the same random numbers.
    """
    return rician_gain(z_real, z_imag, *rician_coefficients(k_factor))


def rician_power(rng, k_factor, size):
    """Unit-mean small-scale power gains |g|^2 for a linear Rician K-factor (0 gives Rayleigh)."""
    if np.any(np.asarray(k_factor) < 0):
        raise ValueError(f"k_factor must be >= 0 (linear), got {k_factor}")
    z = rng.standard_normal((2,) + tuple(np.atleast_1d(size)))
    return fading_from_normals(z[0], z[1], k_factor).reshape(size)


def los_probability(elevation_deg, C, D):
    """Probabilistic-LoS model: ``1 / (1 + C exp(-D (theta - C)))``, theta in degrees."""
    return 1.0 / (1.0 + C * np.exp(-D * (np.asarray(elevation_deg, float) - C)))


def elevation_deg(horizontal_m, height_m):
    """Elevation angle of the UAV seen from a ground user, in degrees."""
    return np.degrees(np.arctan2(height_m, np.asarray(horizontal_m, float)))


def sample_los(buildings, uav_height_m, area_m, rng, n_samples=20000):
    """Exact LoS and elevation at random (free ground point, UAV position) pairs over a city.

    UAV positions are uniform in the square of side `area_m` centred at the origin, at
    `uav_height_m`; ground points are uniform in its free ground (rejection outside footprints).

    Parameters
    ----------
    rng : numpy.random.Generator
        Consumes ``2 n_samples`` uniforms (UAV positions), then ``2 n_samples`` per round of
        ground candidates until `n_samples` are free.

    Returns
    -------
    elevation : ndarray, shape (n_samples,)
        Elevation angle of the UAV from the ground point, degrees.
    los : ndarray of bool, shape (n_samples,)
    """
    boxes = check_buildings(buildings)
    half = area_m / 2
    uav = rng.uniform(-half, half, size=(n_samples, 2))
    ground, found, max_rounds = [], 0, 100
    for _ in range(max_rounds):
        batch = rng.uniform(-half, half, size=(n_samples, 2))
        ground.append(batch[~inside_footprints(batch, boxes)])
        found += len(ground[-1])
        if found >= n_samples:
            break
    else:
        raise ValueError(f"sample_los: under 1% of the area is free ground ({found} of {max_rounds * n_samples} draws)")
    ground = np.concatenate(ground)[:n_samples]
    elevation = elevation_deg(np.linalg.norm(uav - ground, axis=1), uav_height_m)
    return elevation, line_of_sight(ground, uav, boxes, uav_height_m)


def fit_los_probability(buildings, uav_height_m, area_m, rng, n_samples=20000):
    """Maximum-likelihood ``(C, D)`` of :func:`los_probability` for a building map.

    Fits the S-curve to exact LoS outcomes at the :func:`sample_los` pairs, so an expert model
    can be matched to the city it will fly over. In the logit ``D (theta - C) - ln C`` the
    pair (ln C, D) is a smooth one-to-one map of (intercept, slope > 0) of a logistic regression
    on the elevation, so the Bernoulli log-likelihood has a single optimum; L-BFGS-B finds it
    within :data:`FIT_C_BOUNDS` and :data:`FIT_D_BOUNDS`, starting from the paper's C = 10 and a
    slope of 0.1 per degree. At an interior optimum the fitted mean LoS probability equals the
    sample's LoS share (the logistic score equations). When every sampled link is LoS (or every
    one NLoS) there is no optimum, and the flat curve at the bounds is returned instead.

    At n_samples = 20000 a 200 m city of 15 to 35 buildings takes 0.1 to 0.15 s, mostly in the
    optimiser (drawing the sample and the exact LoS take about 15 ms).

    Parameters
    ----------
    buildings : ndarray, shape (B, 5)
    uav_height_m, area_m : float
        UAV altitude and side of the square area centred at the origin, m.
    rng : numpy.random.Generator
        Passed to :func:`sample_los`.
    n_samples : int

    Returns
    -------
    C, D : float
        D per degree.
    """
    # imported here: scipy.optimize would add 0.25 s to every pipeline step that imports this module
    from scipy.optimize import minimize
    from scipy.special import expit

    theta, los = sample_los(buildings, uav_height_m, area_m, rng, n_samples)
    if los.all() or not los.any():
        return float(FIT_C_BOUNDS[0] if los.all() else FIT_C_BOUNDS[1]), float(FIT_D_BOUNDS[0])
    y = los.astype(float)

    def neg_log_likelihood(params):
        log_c, d = params
        c = np.exp(log_c)
        z = d * (theta - c) - log_c  # logit of p_LoS
        residual = expit(z) - y  # d(nll)/dz per sample
        nll = np.mean(np.logaddexp(0.0, np.where(los, -z, z)))
        grad = [np.mean(residual * (-d * c - 1.0)), np.mean(residual * (theta - c))]
        return nll, np.array(grad)

    bounds = [tuple(np.log(FIT_C_BOUNDS)), FIT_D_BOUNDS]
    result = minimize(neg_log_likelihood, x0=[np.log(10.0), 0.1], jac=True, method="L-BFGS-B", bounds=bounds,
                      options={"ftol": 1e-12, "gtol": 1e-9, "maxiter": 1000})
    if not result.success:
        raise RuntimeError(f"fit_los_probability: the optimiser failed ({result.message})")
    return float(np.exp(result.x[0])), float(result.x[1])


@dataclass(frozen=True)
class LinkState:
    """Large- and small-scale parameters of one propagation state (LoS or NLoS)."""

    beta_db: float
    alpha: float
    shadowing_std_db: float
    rician_k_db: float | None  # None: Rayleigh

    @property
    def k_linear(self):
        return 0.0 if self.rician_k_db is None else float(db_to_linear(self.rician_k_db))

    def mean_gain(self, distance_m):
        """Path loss ``beta d^-alpha`` (linear); shadowing and fading have unit mean in |g|^2."""
        return db_to_linear(self.beta_db) * np.power(distance_m, -self.alpha)

    def random_factor(self, z_shadow, z_real, z_imag):
        """Shadowing times fading from standard normals: ``xi * |g|^2``."""
        xi = db_to_linear(self.shadowing_std_db * z_shadow)
        return xi * fading_from_normals(z_real, z_imag, self.k_linear)

    def factor_coefficients(self):
        """``(c0, c1, c2)`` with ``random_factor = exp(c0 z0) ((c1 + c2 z1)^2 + (c2 z2)^2)``, for
        compiled loops."""
        return (np.log(10.0) / 10.0 * self.shadowing_std_db, *rician_coefficients(self.k_linear))


@dataclass(frozen=True)
class SegmentedChannel:
    """The true channel: LoS parameters when the segment is clear, NLoS ones otherwise."""

    tx_power_dbm: float
    noise_dbm: float
    los: LinkState
    nlos: LinkState

    @property
    def snr_scale(self):
        """P / sigma^2 (linear)."""
        return float(dbm_to_watt(self.tx_power_dbm) / dbm_to_watt(self.noise_dbm))

    def factor_coefficients(self):
        """Rows NLoS, LoS (index them by the LoS flag) of :meth:`LinkState.factor_coefficients`."""
        return np.array([self.nlos.factor_coefficients(), self.los.factor_coefficients()])

    def mean_snr(self, los, distance_m):
        """Received SNR without shadowing and fading, given LoS flags and 3D distances.

        Each link's path loss is evaluated in its own state only: the power function is most of
        the cost, and evaluating both states for every link (then choosing) does it twice.
        """
        los, distance_m = np.broadcast_arrays(np.asarray(los, bool), np.asarray(distance_m, float))
        gain = np.empty(distance_m.shape)
        gain[los] = self.los.mean_gain(distance_m[los])
        gain[~los] = self.nlos.mean_gain(distance_m[~los])
        return self.snr_scale * gain

    @classmethod
    def from_config(cls, cfg):
        """Build from the ``channel`` config section (see config/README.md)."""
        spread = cfg.get("shadowing_spread", "variance_db2")
        if spread not in ("variance_db2", "std_db"):
            raise ValueError(f"channel.shadowing_spread must be 'variance_db2' or 'std_db', got {spread!r}")

        def state(name):
            s = cfg[name]
            width = s["shadowing_db"]
            if width < 0:
                raise ValueError(f"channel.{name}.shadowing_db must be >= 0, got {width}")
            std = float(np.sqrt(width)) if spread == "variance_db2" else float(width)
            return LinkState(float(s["beta_db"]), float(s["alpha"]), std, s.get("rician_k_db"))

        return cls(float(cfg["tx_power_dbm"]), float(cfg["noise_dbm"]), state("los"), state("nlos"))


@dataclass(frozen=True)
class ExpertModel:
    """Average channel gain the UAV assumes before it has measured anything (paper eq. 2).

    ``h = (p_LoS + eta (1 - p_LoS)) beta d^-alpha``; the pure-LoS expert is p_LoS = 1.
    """

    kind: str  # "probabilistic_los" or "los"
    beta_db: float
    alpha: float
    C: float = 0.0
    D: float = 0.0
    eta: float = 1.0

    def __post_init__(self):
        if self.kind not in ("probabilistic_los", "los"):
            raise ValueError(f"expert kind must be 'probabilistic_los' or 'los', got {self.kind!r}")

    def mean_gain(self, horizontal_m, height_m):
        """Average power gain (linear) at horizontal distance `horizontal_m` for altitude `height_m`."""
        horizontal_m = np.asarray(horizontal_m, float)
        d = np.hypot(horizontal_m, height_m)
        path = db_to_linear(self.beta_db) * np.power(d, -self.alpha)
        if self.kind == "los":
            return path
        p = los_probability(elevation_deg(horizontal_m, height_m), self.C, self.D)
        return (p + self.eta * (1.0 - p)) * path

    @classmethod
    def from_config(cls, cfg):
        """Build from one entry of the ``experts`` config section."""
        kind = cfg.get("kind")
        if kind == "los":
            return cls("los", float(cfg["beta_db"]), float(cfg["alpha"]))
        if kind == "probabilistic_los":
            return cls(kind, float(cfg["beta_db"]), float(cfg["alpha"]), float(cfg["C"]), float(cfg["D"]), float(cfg["eta"]))
        raise ValueError(f"experts.*.kind must be 'probabilistic_los' or 'los', got {kind!r}")


def expert_rates(scenario, snr_scale, expert, slots, reward="sum_rate"):
    """Sum rate (or with ``reward="symmetric_rate"`` the symmetric rate) the expert model predicts
    for every state (cell, level), shape (len(slots), L * C), bps/Hz, level-major as the
    scenario's LoS table: each level's at its own altitude (the expert's elevation angle and
    distance depend on it). With one level, shape (len(slots), C)."""
    horizontal = scenario.horizontal_distances(slots)  # (T, K, C)
    if len(scenario.altitudes_m) == 1:
        gain = expert.mean_gain(horizontal, scenario.uav_height_m)  # (T, K, C)
    else:
        gain = np.concatenate([expert.mean_gain(horizontal, h) for h in scenario.altitudes_m], axis=-1)
    rate = {"sum_rate": sum_rate, "symmetric_rate": symmetric_rate}[reward]
    return rate(np.moveaxis(snr_scale * gain, 1, -1))
