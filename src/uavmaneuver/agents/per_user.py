"""Every user's rate along a run's flown paths: the second pass each run makes over its own draws.

The sum rate hides who gets it. This pass regenerates every user's SNR along the flown cells from
the same name-keyed channel streams (:meth:`~uavmaneuver.physics.environment.Environment.chunks` draws each
seed's stream from its start), so it consumes no draw of any policy and changes no recorded
number. Per slot it takes each user's rate at the lexicographic max-min point
(:func:`~uavmaneuver.physics.noma.max_min_rates`) and under SIC decoding the strongest user first (both
compiled, :func:`~uavmaneuver.physics.symmetric.accumulate_user_rates`), and keeps per-user horizon
averages and the per-slot symmetric (minimum) rate, not a K-times larger array.

Every simulation job imports this module, so it stays light (numpy and the compiled pass only);
the fairness metrics, tables and claims, which need pandas and scipy, are in
:mod:`~uavmaneuver.analysis.fairness`.
"""

import numpy as np

from ..physics.symmetric import accumulate_user_rates
from .policies import path_snr

#: Per-run summaries of every user's rates the city ensemble keeps (see :func:`fair_summaries`).
FAIR_SUMMARIES = ("users", "users_sic", "symmetric")


def user_rates(env, cells):
    """Every user's rates along the cells a run flew, from the run's own channel draws.

    Parameters
    ----------
    env : :class:`~uavmaneuver.physics.environment.Environment`
        The environment the run was simulated in (same scenario, channel, seeds and streams).
    cells : ndarray of int, shape (S, N)
        The UAV's cell of every seed and slot (a run's ``cell`` record).

    Returns
    -------
    dict with ``user_rate`` (S, K) float64: each user's horizon-average rate at the max-min point,
    ``user_rate_sic`` (S, K) float64: the same under SIC with the strongest user decoded first,
    ``symmetric_rate`` (S, N) float32: the slot's symmetric rate (every user's at least), bps/Hz
    """
    cells = np.asarray(cells, dtype=np.intp)
    n_seeds, n_slots = cells.shape
    users = np.zeros((n_seeds, env.scenario.n_users))
    sic = np.zeros_like(users)
    symmetric = np.empty((n_slots, n_seeds))
    for chunk in env.chunks():
        window = slice(chunk.slot0, chunk.slot0 + chunk.n_slots)
        snr = np.ascontiguousarray(np.moveaxis(path_snr(chunk, cells[:, window].T)[0], 1, -1))  # (T, S, K)
        accumulate_user_rates(snr, users, sic, symmetric[window])
    symmetric = symmetric.T.astype(np.float32)
    return {"user_rate": users / n_slots, "user_rate_sic": sic / n_slots, "symmetric_rate": symmetric}


def fair_summaries(rates, block_slots):
    """The city ensemble's summaries of :func:`user_rates`: ``users`` and ``users_sic`` (S, K)
    float64, and ``symmetric`` (S, N / block) float32, the mean symmetric rate per block."""
    symmetric = rates["symmetric_rate"]
    blocks = symmetric.reshape(symmetric.shape[0], -1, block_slots).mean(axis=2, dtype=np.float64)
    return {"users": rates["user_rate"], "users_sic": rates["user_rate_sic"], "symmetric": blocks.astype(np.float32)}
