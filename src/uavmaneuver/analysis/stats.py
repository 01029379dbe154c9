"""Statistics over seeds: t-based confidence intervals, moving averages, convergence slots.

The statistics across designs (interquartile mean, probability of improvement, performance
profiles) live in :mod:`.design_scores` and are re-exported here, so that
``uavmaneuver.stats.iqm`` is :func:`.design_scores.iqm`.
"""

import numpy as np

from .design_scores import iqm, performance_profile, probability_of_improvement  # noqa: F401  (re-exported)


def mean_ci(x, axis=0, level=0.95):
    """Mean over `axis` with a two-sided t confidence interval: (mean, low, high, n)."""
    x = np.asarray(x, float)
    n = x.shape[axis]
    mean = x.mean(axis=axis)
    if n < 2:
        return mean, mean * np.nan, mean * np.nan, n
    from scipy.stats import t  # here, not at the top: the workflow imports this module while it builds the DAG

    half = t.ppf(0.5 + level / 2, n - 1) * x.std(axis=axis, ddof=1) / np.sqrt(n)
    return mean, mean - half, mean + half, n


def moving_average(x, window, axis=-1):
    """Trailing moving average; the first ``window - 1`` entries average what exists so far."""
    x = np.moveaxis(np.asarray(x, float), axis, -1)
    csum = np.cumsum(x, axis=-1)
    out = np.empty_like(csum)
    w = min(int(window), x.shape[-1])
    out[..., :w] = csum[..., :w] / np.arange(1, w + 1)
    out[..., w:] = (csum[..., w:] - csum[..., :-w]) / w
    return np.moveaxis(out, -1, axis)


def convergence_slot(curve, tolerance, final_window):
    """First slot after which `curve` stays within ``tolerance * |final|`` of its final level.

    The final level is the mean of the last `final_window` entries. This is the definition used
    for every convergence claim (config ``claims``). `curve` may carry leading axes (e.g. cities,
    bootstrap resamples), the slots being the last: many curves are then judged at once.

    Returns
    -------
    int for a 1-D curve, else an int array of the leading shape
    """
    curve = np.asarray(curve, float)
    final = curve[..., -int(final_window):].mean(axis=-1, keepdims=True)
    outside = np.abs(curve - final) > tolerance * np.abs(final)
    after_last_exit = curve.shape[-1] - np.argmax(outside[..., ::-1], axis=-1)
    slot = np.where(outside.any(axis=-1), after_last_exit, 0)
    return int(slot) if curve.ndim == 1 else slot


def bootstrap(statistic, n_seeds, n_resamples, rng):
    """Bootstrap values of ``statistic(seed_indices)`` over resampled seed sets (same draw for
    every policy: paired)."""
    return np.array([statistic(rng.integers(0, n_seeds, n_seeds)) for _ in range(n_resamples)])


def percentile_ci(samples, level=0.95):
    lo, hi = np.percentile(samples, [50 * (1 - level), 50 * (1 + level)])
    return float(lo), float(hi)


# -- the city ensemble ------------------------------------------------------------------------------

NESTED_BOOTSTRAP_SEED = 20240607
"""Seed of the stream :func:`nested_mean_ci` uses when given no generator (SFC64, as everywhere)."""

_BLOCK_ELEMENTS = 1 << 22  # gathered values per block of resamples: bounds memory, fixes the draw order


def _default_stream():
    # Built here, not with streams.stream: that module imports numba, which table steps avoid.
    return np.random.Generator(np.random.SFC64(np.random.SeedSequence(NESTED_BOOTSTRAP_SEED)))


def nested_mean_ci(values, confidence=0.95, resamples=2000, rng=None):
    """Grand mean over cities and seeds with a two-stage (cluster) percentile bootstrap CI.

    Seeds of one city share its buildings, so they are not independent draws of the ensemble:
    treating all ``cities * seeds`` values as one sample makes the CI far too narrow when cities
    differ. Each resample therefore draws cities with replacement, then seeds with replacement
    within every drawn city, and takes the mean; the CI is the percentile interval of those
    means. With one city the first stage always draws that city, and this is a plain percentile
    bootstrap over seeds.

    Parameters
    ----------
    values : array_like, shape (cities, seeds)
        One value per city and seed (e.g. a per-seed average throughput, bps/Hz); finite.
    confidence : float
        Two-sided level of the interval, in (0, 1).
    resamples : int
        Number of bootstrap resamples.
    rng : numpy.random.Generator, optional
        Source of the resampling indices. ``None`` uses a fresh SFC64 stream seeded with
        :data:`NESTED_BOOTSTRAP_SEED`, so repeated calls give the same interval.

    Returns
    -------
    mean, low, high : float
        Mean of all values (equal to the mean of the city means, every city having as many
        seeds) and the bounds of the interval.

    Notes
    -----
    The percentile interval of a mean over ``C`` clusters is narrower than the t interval by a
    factor of about ``sqrt((C - 1) / C)`` and uses a normal rather than a t quantile, so it
    undercovers slightly when cities are few (about 0.93 at 95% with 20 cities); the second
    stage adds back the seed noise once more, a small widening of order ``1 / seeds`` of the
    seed variance.
    """
    values = _nested_values(values, 2, "a non-empty (cities, seeds)", confidence, resamples)
    means = np.empty(int(resamples))
    for start, cities, seeds in _nested_draws(rng, *values.shape, int(resamples)):
        means[start:start + len(cities)] = values[cities[..., None], seeds].mean(axis=(1, 2))
    low, high = percentile_ci(means, confidence)
    return float(values.mean()), low, high


def nested_mean_ci_curve(values, confidence=0.95, resamples=2000, rng=None):
    """:func:`nested_mean_ci` at every point of a curve at once, from the same resamples.

    Point ``p`` gets exactly the resamples :func:`nested_mean_ci` would draw for ``values[:, :,
    p]`` from the same generator state, so each point's interval equals what that function gives
    it (to rounding); a resample's means over all points are one matrix product of how often it
    drew each (city, seed) with the values: about 0.3 s of CPU for 1000 points of 32 cities x 16
    seeds at 2000 resamples, where a call per point gathers every resample's values again.

    Parameters
    ----------
    values : array_like, shape (cities, seeds, points)
    confidence, resamples, rng : as in :func:`nested_mean_ci`

    Returns
    -------
    mean, low, high : ndarray, shape (points,)
    """
    values = _nested_values(values, 3, "a non-empty (cities, seeds, points)", confidence, resamples)
    n_cities, n_seeds, n_points = values.shape
    flat = values.reshape(n_cities * n_seeds, n_points)  # (cities * seeds, points)
    means = np.empty((int(resamples), n_points))
    for start, cities, seeds in _nested_draws(rng, n_cities, n_seeds, int(resamples)):
        r = len(cities)
        drawn = (np.arange(r)[:, None, None] * n_cities + cities[..., None]) * n_seeds + seeds  # (r, cities, seeds)
        counts = np.bincount(drawn.ravel(), minlength=r * n_cities * n_seeds).reshape(r, -1)
        means[start:start + r] = counts @ flat / (n_cities * n_seeds)
    low, high = np.percentile(means, [50 * (1 - confidence), 50 * (1 + confidence)], axis=0)
    return values.mean(axis=(0, 1)), low, high


def _nested_values(values, ndim, shape, confidence, resamples):
    """`values` as a float array, after checking it and the bootstrap's settings."""
    values = np.asarray(values, dtype=float)
    if values.ndim != ndim or 0 in values.shape:
        raise ValueError(f"nested_mean_ci needs {shape} array, got shape {values.shape}")
    if not np.isfinite(values).all():
        raise ValueError("nested_mean_ci: values must be finite (no NaN or inf)")
    if not 0 < confidence < 1:
        raise ValueError(f"nested_mean_ci: confidence must lie in (0, 1), got {confidence}")
    if int(resamples) != resamples or resamples < 1:
        raise ValueError(f"nested_mean_ci: resamples must be a positive integer, got {resamples}")
    return values


def _nested_draws(rng, n_cities, n_seeds, resamples):
    """The two-stage resamples in blocks: (first resample, (r, cities) city draws, (r, cities,
    seeds) seed draws within them). One order of draws, so every nested bootstrap agrees."""
    rng = _default_stream() if rng is None else rng
    block = max(1, _BLOCK_ELEMENTS // (n_cities * n_seeds))
    for start in range(0, resamples, block):
        r = min(block, resamples - start)
        cities = rng.integers(0, n_cities, (r, n_cities))  # (resamples, cities)
        yield start, cities, rng.integers(0, n_seeds, (r, n_cities, n_seeds))  # (resamples, cities, seeds)


def share_ci(successes, n, confidence=0.95):
    """Share of cities in which a claim holds, with a Wilson score interval.

    Wilson rather than Clopper-Pearson: with the few cities of an ensemble (a handful to a few
    tens) Clopper-Pearson's guaranteed coverage costs a much wider interval (its actual coverage
    is often near 0.99 at a nominal 0.95), while Wilson's coverage stays close to nominal on
    average. Unlike the Wald interval it never collapses to a point at 0 or ``n`` successes, and
    it is closed-form.

    Parameters
    ----------
    successes : int
        Number of cities in which the claim holds, ``0 <= successes <= n``.
    n : int
        Number of cities, at least 1.
    confidence : float
        Two-sided level of the interval, in (0, 1).

    Returns
    -------
    share, low, high : float
        ``successes / n`` and the interval bounds, inside [0, 1].
    """
    if int(n) != n or n < 1:
        raise ValueError(f"share_ci: n must be a positive integer, got {n}")
    if int(successes) != successes or not 0 <= successes <= n:
        raise ValueError(f"share_ci: successes must be an integer in [0, {n}], got {successes}")
    if not 0 < confidence < 1:
        raise ValueError(f"share_ci: confidence must lie in (0, 1), got {confidence}")
    k, n = int(successes), int(n)
    from scipy.stats import norm  # as in mean_ci: importing scipy.stats takes seconds

    z = float(norm.ppf(0.5 + confidence / 2))
    p = k / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    low = 0.0 if k == 0 else max(0.0, centre - half)
    high = 1.0 if k == n else min(1.0, centre + half)
    return p, float(low), float(high)


def jain_index(x, axis=-1):
    """Jain's fairness index ``(sum x)^2 / (K sum x^2)`` of K non-negative values along `axis`.

    1 when every value is equal, ``1 / K`` when one value holds everything; NaN when all are 0.
    """
    x = np.asarray(x, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return x.sum(axis=axis) ** 2 / (x.shape[axis] * (x * x).sum(axis=axis))
