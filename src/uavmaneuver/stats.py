"""Statistics over seeds: t-based confidence intervals, moving averages, convergence slots."""

import numpy as np
from scipy import stats as _st


def mean_ci(x, axis=0, level=0.95):
    """Mean over `axis` with a two-sided t confidence interval: (mean, low, high, n)."""
    x = np.asarray(x, float)
    n = x.shape[axis]
    mean = x.mean(axis=axis)
    if n < 2:
        return mean, mean * np.nan, mean * np.nan, n
    half = _st.t.ppf(0.5 + level / 2, n - 1) * x.std(axis=axis, ddof=1) / np.sqrt(n)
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
    for every convergence claim (config ``claims``).
    """
    curve = np.asarray(curve, float)
    final = curve[-int(final_window):].mean()
    outside = np.abs(curve - final) > tolerance * abs(final)
    if not outside.any():
        return 0
    return int(np.flatnonzero(outside)[-1] + 1)


def bootstrap(statistic, n_seeds, n_resamples, rng):
    """Bootstrap values of ``statistic(seed_indices)`` over resampled seed sets (same draw for
    every policy: paired)."""
    return np.array([statistic(rng.integers(0, n_seeds, n_seeds)) for _ in range(n_resamples)])


def percentile_ci(samples, level=0.95):
    lo, hi = np.percentile(samples, [50 * (1 - level), 50 * (1 + level)])
    return float(lo), float(hi)
