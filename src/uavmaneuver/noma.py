"""Uplink NOMA rates with successive interference cancellation (SIC) at the UAV."""

import numpy as np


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
    order : sequence of int, a permutation of range(K)
    """
    snr = np.asarray(snr, float)
    k = snr.shape[-1]
    order = np.asarray(order)
    if k == 0 or sorted(order.tolist()) != list(range(k)):
        raise ValueError(f"order must be a permutation of range({k}), got {order.tolist()}")
    ordered = snr[..., order]
    later = np.cumsum(ordered[..., ::-1], axis=-1)[..., ::-1] - ordered  # interference still undecoded
    rates = np.empty_like(snr)
    rates[..., order] = np.log2(1.0 + ordered / (1.0 + later))
    return rates
