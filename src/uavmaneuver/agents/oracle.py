"""Clairvoyant references: expected rate of every (slot, cell) and finite-horizon DP over it.

The oracle knows every future user position and the channel statistics (not the realisations),
so the best it can do is maximise the expected sum of rates; no causal policy can do better in
expectation from the same start cell, which makes it an upper bound for regret.
"""

import numpy as np


def expected_rates(scenario, channel, rng, n_samples=64, chunk_slots=8, progress=None, mean_snr=None, stderr=True,
                   symmetric=False):
    """Monte-Carlo estimate of E[sum rate] per (slot, state) and its standard error; a state is a
    (cell, level) pair, level-major as the scenario's LoS table (with one level, the cell).

    The same `n_samples` shadowing/fading draws are used for every (slot, cell), which keeps the
    estimate smooth in space and time (common random numbers). Every (slot, cell) is computed the
    same way whatever `chunk_slots`; small chunks keep the (slots, cells, samples) temporaries in
    the processor's cache (8 slots take about two thirds of the time of 128).

    `mean_snr` (N, K, L * C), the links' SNR without fading and shadowing, may be passed when it is
    at hand (an :class:`~uavmaneuver.physics.environment.Environment` holds it); ``stderr=False`` skips
    the standard error (returned as None). Neither changes the mean.

    With `symmetric`, the same draws also give E[symmetric rate] per (slot, cell) (the fair
    oracle's table, :func:`~uavmaneuver.physics.noma.symmetric_rate`), returned third; the sum-rate
    estimate is computed exactly as without it.

    Returns
    -------
    mean, stderr : ndarray, shape (N, L * C), bps/Hz
    symmetric_mean : ndarray, shape (N, L * C), bps/Hz (only with `symmetric`)
    """
    k = scenario.n_users
    z = rng.standard_normal((3, n_samples, k))
    f_los = channel.los.random_factor(z[0], z[1], z[2])  # (M, K)
    f_nlos = channel.nlos.random_factor(z[0], z[1], z[2])
    mean = np.empty((scenario.n_slots, scenario.n_states))
    error = np.empty_like(mean) if stderr else None
    if symmetric:
        from ..physics.symmetric import mean_symmetric  # compiled: only the jobs that plan for fairness load it

        fair = np.empty_like(mean)
    for lo in range(0, scenario.n_slots, chunk_slots):
        slots = np.arange(lo, min(lo + chunk_slots, scenario.n_slots))
        los = np.moveaxis(scenario.los[slots], 1, -1)  # (T, C, K)
        snr0 = channel.mean_snr(scenario.los[slots], scenario.distances(slots)) if mean_snr is None else mean_snr[slots]
        snr0 = np.moveaxis(snr0, 1, -1)
        # sum_k snr0 * (f_los if LoS else f_nlos) as two matrix products over k: (T, C, M)
        total = np.where(los, snr0, 0.0) @ f_los.T
        total += np.where(los, 0.0, snr0) @ f_nlos.T
        total += 1.0
        rates = np.log2(total, out=total)  # in place: the (T, C, M) arrays are the bulk of the work
        rate_mean = rates.mean(axis=-1, keepdims=True)  # std would compute it again, the same way
        mean[slots] = rate_mean[..., 0]
        if stderr:
            error[slots] = rates.std(axis=-1, ddof=1, mean=rate_mean) / np.sqrt(n_samples)
        if symmetric:
            mean_symmetric(los, snr0, f_los, f_nlos, fair[slots[0]:slots[-1] + 1])
        if progress is not None:
            progress(slots[-1] + 1, scenario.n_slots)
    return (mean, error, fair) if symmetric else (mean, error)


def plan_oracle(expected, transitions):
    """Finite-horizon DP: the action maximising the expected total reward (sum rate, or symmetric
    rate for the fair oracle) to the end, per (slot, cell).

    ``V_n(c) = E r_n(c) + max_a V_{n+1}(next(c, a))`` with ``V_N = 0``, ties to the first action
    (compiled: :func:`~uavmaneuver.agents.backward_induction.backward_induction`).

    Returns
    -------
    policy : ndarray of int8, shape (N, C)
    value : ndarray, shape (C,)  expected total rate from slot 0 per start cell
    """
    from .backward_induction import backward_induction  # compiled: only the jobs that plan load it

    nxt, _ = transitions
    expected = np.ascontiguousarray(expected, dtype=float)
    policy = np.empty(expected.shape, dtype=np.int8)
    value = backward_induction(expected, np.ascontiguousarray(nxt, dtype=np.int64), policy)
    return policy, value


def best_static_cell(expected):
    """The cell with the largest expected total rate over the horizon."""
    return int(np.argmax(expected.sum(axis=0)))
