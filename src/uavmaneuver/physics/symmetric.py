"""Compiled symmetric rates: one point's, and the Monte-Carlo mean of every (slot, cell)'s.

The fair oracle plans on E[symmetric rate] per (slot, cell); over every slot, cell and draw that
is tens of millions of small sorts, which numpy's batched sort along a short last axis makes
several times slower than a compiled loop. Only jobs that need it load this module.
"""

import numpy as np

from ..core.jit import njit


@njit(cache=True)
def symmetric_point(snr):  # pragma: no cover (compiled)
    """:func:`~uavmaneuver.physics.noma.symmetric_rate` of one point: ``min_j log2(1 + sum of the j weakest) / j``.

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

    Three users (every scenario the fair oracle flies) take :func:`_mean_symmetric3`, the same
    numbers three times faster; other K a loop of :func:`symmetric_point`.
    """
    n_slots, n_cells, n_users = snr0.shape
    if n_users == 3:
        _mean_symmetric3(los, snr0, np.ascontiguousarray(f_los.T), np.ascontiguousarray(f_nlos.T), out)
        return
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


@njit(cache=True)
def _mean_symmetric3(los, snr0, f_los, f_nlos, out):  # pragma: no cover (compiled)
    """:func:`mean_symmetric` for K = 3, with the factors as (K, M) rows: :func:`symmetric_point`'s
    arithmetic bit for bit, in a form the compiler vectorises across the draws (the three users
    sorted by compare-exchanges, the powers spelled out, the logarithms in a loop of their own)."""
    n_slots, n_cells, _ = snr0.shape
    n_samples = f_los.shape[1]
    best, size = np.empty(n_samples), np.empty(n_samples)
    for t in range(n_slots):
        for c in range(n_cells):
            s0, s1, s2 = snr0[t, c, 0], snr0[t, c, 1], snr0[t, c, 2]
            g0 = f_los[0] if los[t, c, 0] else f_nlos[0]
            g1 = f_los[1] if los[t, c, 1] else f_nlos[1]
            g2 = f_los[2] if los[t, c, 2] else f_nlos[2]
            for m in range(n_samples):
                a, b, d = s0 * g0[m], s1 * g1[m], s2 * g2[m]
                low, high = min(a, b), max(a, b)
                middle, top = min(high, d), max(high, d)
                weakest, second = min(low, middle), max(low, middle)
                both = weakest + second
                one, two, three = 1.0 + weakest, 1.0 + both, 1.0 + (both + top)
                pair = two < one * one  # two^(1/2) < one
                best[m] = two if pair else one
                power = three * three if pair else three
                every = power < best[m] * best[m] * best[m]  # three^(1/3) < best^(1/size)
                best[m] = three if every else best[m]
                size[m] = 3.0 if every else (2.0 if pair else 1.0)
            total = 0.0
            for m in range(n_samples):
                total += np.log2(best[m]) / size[m]
            out[t, c] = total / n_samples


@njit(cache=True)
def accumulate_user_rates(snr, users, sic, symmetric):  # pragma: no cover (compiled)
    """Every user's rate at every point of `snr` (T, S, K): adds the max-min rates
    (:func:`~uavmaneuver.physics.noma.max_min_rates`) into `users` (S, K) and the strongest-first SIC
    rates (:func:`~uavmaneuver.physics.noma.sic_rates`) into `sic` (S, K), and writes each point's
    symmetric rate into `symmetric` (T, S).

    Per point the users are sorted by SNR once: strongest-first SIC gives the j-th weakest
    ``log2(1 + snr / (1 + the weaker users' sum))``, and the max-min rates are the slopes of the
    lower convex hull of the prefix capacities, as in :func:`~uavmaneuver.physics.noma.max_min_rates`.
    """
    n_slots, n_seeds, n_users = snr.shape
    order = np.empty(n_users, np.int64)
    capacity = np.empty(n_users + 1)
    capacity[0] = 0.0
    for t in range(n_slots):
        for s in range(n_seeds):
            x = snr[t, s]
            for k in range(n_users):  # insertion argsort, weakest first; among equals the later user
                order[k] = k  # first, so that strongest-first SIC decodes the earlier one first
            for i in range(1, n_users):
                o, j = order[i], i - 1
                while j >= 0 and x[order[j]] >= x[o]:
                    order[j + 1] = order[j]
                    j -= 1
                order[j + 1] = o
            total = 0.0
            for j in range(n_users):
                sic[s, order[j]] += np.log2(1.0 + x[order[j]] / (1.0 + total))
                total += x[order[j]]
                capacity[j + 1] = np.log2(1.0 + total)
            done = 0
            while done < n_users:
                rate = np.inf
                for e in range(done + 1, n_users + 1):
                    rate = min(rate, (capacity[e] - capacity[done]) / (e - done))
                end = done + 1
                for e in range(done + 1, n_users + 1):  # the largest minimiser, ties within rounding
                    if (capacity[e] - capacity[done]) / (e - done) <= rate * (1 + 1e-12):
                        end = e
                if done == 0:
                    symmetric[t, s] = rate
                for j in range(done, end):
                    users[s, order[j]] += rate
                done = end
