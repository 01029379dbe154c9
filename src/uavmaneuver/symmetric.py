"""Compiled symmetric rates: one point's, and the Monte-Carlo mean of every (slot, cell)'s.

The fair oracle plans on E[symmetric rate] per (slot, cell); over every slot, cell and draw that
is tens of millions of small sorts, which numpy's batched sort along a short last axis makes
several times slower than a compiled loop. Only jobs that need it load this module.
"""

import numpy as np

from .jit import njit


@njit(cache=True)
def symmetric_point(snr):  # pragma: no cover (compiled)
    """:func:`~uavmaneuver.noma.symmetric_rate` of one point: ``min_j log2(1 + sum of the j weakest) / j``.

    Sorts `snr` (K,) in place (an insertion sort: K is a handful) and takes one logarithm, of the
    minimising j's capacity: ``a_i^(1/i) < a_j^(1/j)`` exactly when ``a_i^j < a_j^i`` (a = 1 + sum),
    compared in products (below overflow for any SNR under 1e50 with K <= 6).
    """
    for i in range(1, snr.shape[0]):
        x, j = snr[i], i - 1
        while j >= 0 and snr[j] > x:
            snr[j + 1] = snr[j]
            j -= 1
        snr[j + 1] = x
    total = snr[0]
    best, size = 1.0 + total, 1
    for j in range(2, snr.shape[0] + 1):
        total += snr[j - 1]
        a = 1.0 + total
        if _power(a, size) < _power(best, j):
            best, size = a, j
    return np.log2(best) / size


@njit(inline="always")
def _power(x, n):  # pragma: no cover (compiled)
    out = x
    for _ in range(n - 1):
        out *= x
    return out


@njit(cache=True)
def mean_symmetric(los, snr0, f_los, f_nlos, out):  # pragma: no cover (compiled)
    """Mean symmetric rate over the M draws of every (slot, cell) into `out` (T, C).

    los, snr0 : (T, C, K)  link states and SNRs without fading or shadowing
    f_los, f_nlos : (M, K)  each draw's shadowing x fading factor in either state
    """
    n_slots, n_cells, n_users = snr0.shape
    n_samples = f_los.shape[0]
    user = np.empty(n_users)
    for t in range(n_slots):
        for c in range(n_cells):
            total = 0.0
            for m in range(n_samples):
                for k in range(n_users):
                    user[k] = snr0[t, c, k] * (f_los[m, k] if los[t, c, k] else f_nlos[m, k])
                total += symmetric_point(user)
            out[t, c] = total / n_samples
