"""Statistics across designs over (city, seed) runs: the interquartile mean of a design's scores,
the probability that one design out-earns another, and performance profiles.

These are the summaries Agarwal et al. recommend for comparing RL methods over tasks and runs
("Deep RL at the edge of the statistical precipice", NeurIPS 2021), with cities as the tasks and
seeds as the runs; what is computed is registered in docs/preregistration.md (registration 6).
Pure numpy functions of one sample; their stratified bootstrap (cities, then seeds) is
:mod:`.design_comparison`'s. The statistics module re-exports the three
(``uavmaneuver.stats.iqm``, ``uavmaneuver.stats.probability_of_improvement``,
``uavmaneuver.stats.performance_profile``).
"""

import numpy as np


def _finite(values, what):
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        raise ValueError(f"{what}: needs at least one value, got shape {values.shape}")
    if not np.isfinite(values).all():
        raise ValueError(f"{what}: values must be finite (no NaN or inf)")
    return values


def trimmed_count(n):
    """How many of `n` values the interquartile mean cuts off each end: floor(n / 4), as
    ``scipy.stats.trim_mean(..., 0.25)`` cuts them (``int(0.25 * n)``)."""
    return int(n) // 4


def iqm(scores):
    """Interquartile mean of every element of `scores`: the mean of the middle half.

    The n values are sorted and floor(n / 4) are cut off each end (those of
    ``scipy.stats.trim_mean(scores.ravel(), 0.25)``); the rest are averaged. Robust to a few
    outlying runs like the median, yet it uses half the runs, so it varies less than the median.

    Parameters
    ----------
    scores : array_like, any shape
        For example a design's normalised scores, shape (cities, seeds); finite.

    Returns
    -------
    float
    """
    x = np.sort(_finite(scores, "iqm").ravel())
    cut = trimmed_count(x.size)
    return float(x[cut:x.size - cut].mean())


def comparisons(x, y):
    """Within each city, every run of X against every run of Y: 1 where X's is larger, 1/2 where
    they tie, 0 where Y's is larger.

    Parameters
    ----------
    x, y : ndarray, shape (cities, seeds)

    Returns
    -------
    ndarray, shape (cities, seeds, seeds)
        ``[c, i, j]`` compares X's seed i with Y's seed j in city c.
    """
    left, right = x[:, :, None], y[:, None, :]
    return (left > right) + 0.5 * (left == right)


def _pair(x, y, what):
    x, y = _finite(x, what), _finite(y, what)
    if x.ndim != 2 or x.shape != y.shape:
        raise ValueError(f"{what}: x and y must both be shaped (cities, seeds), got {x.shape} and {y.shape}")
    return x, y


def probability_of_improvement(x, y):
    """P(X > Y): the mean over cities of the within-city Mann-Whitney probability.

    In each city, each of X's S runs is compared with each of Y's S runs (ties count one half):
    the share of the S x S pairs that X wins is the probability that a random run of X out-earns
    a random run of Y on that city; the mean over cities weighs every city alike.
    ``probability_of_improvement(y, x) == 1 - probability_of_improvement(x, y)``.

    Parameters
    ----------
    x, y : array_like, shape (cities, seeds)
        Run values of two designs (e.g. average throughput, bps/Hz); finite.

    Returns
    -------
    float in [0, 1]
    """
    x, y = _pair(x, y, "probability_of_improvement")
    return float(comparisons(x, y).mean())


def performance_profile(scores, taus):
    """Share of the elements of `scores` strictly above each tau.

    Parameters
    ----------
    scores : array_like, any shape
        A design's normalised scores, e.g. (cities, seeds); finite.
    taus : array_like, shape (T,)
        Thresholds, in the scores' unit.

    Returns
    -------
    ndarray, shape (T,)
        Non-increasing in tau where `taus` increase; 0 at or above the largest score.
    """
    x = np.sort(_finite(scores, "performance_profile").ravel())
    taus = np.asarray(taus, dtype=float)
    return (x.size - np.searchsorted(x, taus, side="right")) / x.size
