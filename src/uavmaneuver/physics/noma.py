"""Uplink NOMA rates with successive interference cancellation (SIC) at the UAV.

The sum rate is all the paper needs; each user's own rate depends on the decoding order. With time
sharing between orders the receiver can reach any point of the uplink capacity region, the
polymatroid ``sum over S of R_k <= f(S) = log2(1 + sum over S of snr_k)`` for every user subset S.
:func:`symmetric_rate` and :func:`max_min_rates` give its fairest points.
"""

import numpy as np

#: The decoding order named by a string: users sorted by SNR, the strongest decoded first.
STRONGEST_FIRST = "strongest_first"


def sum_rate(snr):
    """Sum rate ``log2(1 + sum_k snr_k)`` in bps/Hz over the last axis (paper eq. 1)."""
    return np.log2(1.0 + np.sum(snr, axis=-1))


def sic_rates(snr, order):
    """Per-user uplink rates (bps/Hz) when users are decoded in `order` (first decoded first).

    The user decoded i-th sees the not-yet-decoded users as noise:
    ``R = log2(1 + snr_i / (1 + sum of later snr))``. The rates add up to :func:`sum_rate` for
    every order, which is why the paper needs only the sum.

    Parameters
    ----------
    snr : ndarray, shape (..., K)
        Linear received SNRs.
    order : sequence of int, a permutation of range(K), or ``"strongest_first"``
        ``"strongest_first"`` decodes each point's users by decreasing SNR (ties: the lower index
        first), the usual uplink order: the strongest user, decoded against every other, gets
        the least and the weakest, decoded last without interference, the most it can.
    """
    snr = np.asarray(snr, float)
    k = snr.shape[-1]
    if isinstance(order, str):
        if order != STRONGEST_FIRST:
            raise ValueError(f"order must be a permutation of range({k}) or {STRONGEST_FIRST!r}, got {order!r}")
        order = np.argsort(-snr, axis=-1, kind="stable")  # (..., K), per point
    else:
        order = np.asarray(order)
        if k == 0 or sorted(order.tolist()) != list(range(k)):
            raise ValueError(f"order must be a permutation of range({k}), got {order.tolist()}")
        order = np.broadcast_to(order, snr.shape)
    ordered = np.take_along_axis(snr, order, axis=-1)
    later = np.cumsum(ordered[..., ::-1], axis=-1)[..., ::-1] - ordered  # interference still undecoded
    rates = np.empty_like(snr)
    np.put_along_axis(rates, order, np.log2(1.0 + ordered / (1.0 + later)), axis=-1)
    return rates


def _weakest_first(snr):
    """Users sorted by increasing SNR, (..., K), and the capacity ``F_j = log2(1 + sum of the j
    weakest)`` of each prefix, (..., K + 1) with ``F_0 = 0``."""
    snr = np.asarray(snr, float)
    if snr.shape[-1] == 0:
        raise ValueError("snr needs at least one user (last axis of length K >= 1)")
    order = np.argsort(snr, axis=-1, kind="stable")
    prefix = np.cumsum(np.take_along_axis(snr, order, axis=-1), axis=-1)
    capacity = np.concatenate([np.zeros(snr.shape[:-1] + (1,)), np.log2(1.0 + prefix)], axis=-1)
    return order, capacity


def symmetric_rate(snr):
    """The largest rate every user can get at once: ``min over non-empty S of f(S) / |S|``, bps/Hz.

    Among subsets of one size, f is smallest on the weakest users (it grows with the SNR sum), so
    the minimum over all ``2^K - 1`` subsets is the minimum over the K sets of the j weakest users,
    ``min_j F_j / j``: K logarithms per point rather than ``2^K - 1``.

    Parameters
    ----------
    snr : ndarray, shape (..., K)
        Linear received SNRs.

    Returns
    -------
    ndarray, shape (...)
    """
    snr = np.asarray(snr, float)
    if snr.shape[-1] == 0:
        raise ValueError("snr needs at least one user (last axis of length K >= 1)")
    prefix = np.cumsum(np.sort(snr, axis=-1), axis=-1)
    return np.min(np.log2(1.0 + prefix, out=prefix) / np.arange(1, snr.shape[-1] + 1), axis=-1)


def max_min_rates(snr):
    """The lexicographic max-min point of the uplink capacity region, per user, bps/Hz.

    Fujishige's construction: the subset S with the smallest ``f(S) / |S|`` gets that rate for each
    of its users, f is contracted to ``f'(T) = f(T + S) - f(S)`` on the users left, and so on. The
    contracted f again grows with the SNR sum, so each step's subset is the next few weakest users
    and the point is read off the users sorted by SNR: the rates are the slopes of the lower convex
    hull of ``(j, F_j)`` (:func:`symmetric_rate`), taken with the largest minimising subset at each
    step. They add up to :func:`sum_rate`, and a weaker user never gets more than a stronger one.

    Parameters
    ----------
    snr : ndarray, shape (..., K)
        Linear received SNRs.

    Returns
    -------
    ndarray, shape (..., K)
    """
    order, capacity = _weakest_first(snr)
    k = capacity.shape[-1] - 1
    sorted_rates = np.empty(capacity.shape[:-1] + (k,))
    done = np.zeros(capacity.shape[:-1], dtype=np.intp)  # users assigned so far (the weakest)
    sizes = np.arange(k + 1)
    while np.any(done < k):  # at most K rounds; every round assigns at least one user per point
        base = np.take_along_axis(capacity, done[..., None], axis=-1)
        step = sizes - done[..., None]  # size of the candidate subset of the next weakest users
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = np.where(step > 0, (capacity - base) / step, np.inf)
        rate = slope.min(axis=-1, keepdims=True)
        # the largest minimiser (ties within rounding), so equal rates come out in one round
        end = k - np.argmax((slope <= rate * (1 + 1e-12))[..., ::-1], axis=-1)
        users = (sizes[1:] > done[..., None]) & (sizes[1:] <= end[..., None])
        sorted_rates = np.where(users, rate, sorted_rates)
        done = np.where(done < k, end, done)
    rates = np.empty_like(sorted_rates)
    np.put_along_axis(rates, order, sorted_rates, axis=-1)
    return rates
