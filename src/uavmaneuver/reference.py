"""A plain per-seed, per-slot Python implementation of the online Q-learner.

It exists to check the vectorised learner (same random numbers, same result) and to measure how
much the vectorisation buys (benchmarks/bench_online.py). It reads top to bottom like the paper's
algorithm and is deliberately not optimised.
"""


import numpy as np

from .learning import N_ACTIONS
from .streams import stream


def plain_online_q_learning(env, q0, params, policy_key, n_slots=None):
    """Run zero-init or pre-trained online Q-learning seed by seed with Python scalars.

    Consumes exactly the random numbers of :class:`~uavmaneuver.learning.OnlineQLearner` run in
    :func:`~uavmaneuver.policies.simulate`, so both give the same rates and cells.

    Returns
    -------
    rate : ndarray, shape (S, n_slots)
    cell : ndarray, shape (S, n_slots)
    """
    sc = env.scenario
    n_slots = sc.n_slots if n_slots is None else n_slots
    nxt, off = sc.grid.transitions()
    chunks = [c for c in env.chunks() if c.slot0 < n_slots]
    rates = np.zeros((len(env.seeds), n_slots))
    cells = np.zeros((len(env.seeds), n_slots), dtype=int)
    for i, seed in enumerate(env.seeds):
        rng = stream(env.root_seed, env.scenario_name, policy_key, int(seed))
        q = [list(row) for row in np.asarray(q0, float)]
        s, prev = sc.start_cell, None
        for chunk in chunks:
            u = rng.random((chunk.n_slots, 2 + N_ACTIONS))
            for t in range(chunk.n_slots):
                n = chunk.slot0 + t
                if n >= n_slots:
                    break
                snr = 0.0
                for k in range(sc.n_users):
                    factor = chunk.factor_los[t, k, i] if chunk.los[t, k, s] else chunk.factor_nlos[t, k, i]
                    snr += chunk.mean_snr[t, k, s] * factor
                r = float(np.log2(1.0 + snr))
                rates[i, n], cells[i, n] = r, s
                if prev is not None:
                    ps, pa, penalty = prev
                    q[ps][pa] += params.alpha * (r + penalty + params.gamma * max(q[s]) - q[ps][pa])
                best = max(q[s])
                ties = [a for a in range(N_ACTIONS) if q[s][a] == best]
                greedy = max(ties, key=lambda a: u[t, 2 + a])
                epsilon = float(params.epsilon_at(n))
                a = int(u[t, 1] * N_ACTIONS) if u[t, 0] < epsilon else greedy
                prev = (s, a, -params.offgrid_penalty if off[s, a] else 0.0)
                s = int(nxt[s, a])
    return rates, cells
