"""A plain per-seed, per-slot Python implementation of the online Q-learner.

It exists to check the vectorised learner (same random numbers, same result) and to measure how
much the vectorisation buys (benchmarks/bench_online.py). It reads top to bottom like the paper's
algorithm, does every computation slot by slot with Python scalars, and is deliberately not
optimised; only the scenario's LoS flags (a property of the city, not of the learner) are looked up.
"""

import math

import numpy as np

from ..core.streams import stream


def plain_online_q_learning(scenario, channel, seeds, root_seed, scenario_name, q0, params, policy_key, n_slots=None):
    """Run online Q-learning seed by seed, slot by slot.

    Draws exactly the random numbers of :class:`~uavmaneuver.agents.online.OnlineQLearner` run in
    :func:`~uavmaneuver.agents.policies.simulate` (the streams are sequential, so one draw per slot equals
    one draw per chunk), hence gives the same cells and, up to rounding, the same rates; over the
    scenario's states (cell, level) and moves, each at its cell's centre and its level's altitude.

    Returns
    -------
    rate : ndarray, shape (S, n_slots)
    cell : ndarray, shape (S, n_slots)  the UAV's state ``level * C + cell`` (one level: its cell)
    """
    sc = scenario
    n_slots = sc.n_slots if n_slots is None else n_slots
    nxt, off = sc.transitions()
    nxt, off, n_actions = nxt.tolist(), off.tolist(), nxt.shape[1]
    centres = sc.grid.centres.tolist()
    n_cells = len(centres)
    states = {True: channel.los, False: channel.nlos}
    beta = {s: 10 ** (st.beta_db / 10) for s, st in states.items()}
    k_factor = {s: st.k_linear for s, st in states.items()}
    snr_scale = channel.snr_scale
    rates = np.zeros((len(seeds), n_slots))
    cells = np.zeros((len(seeds), n_slots), dtype=int)
    for i, seed in enumerate(seeds):
        channel_rng = stream(root_seed, scenario_name, "channel", int(seed))
        policy_rng = stream(root_seed, scenario_name, policy_key, int(seed))
        q = [list(row) for row in np.asarray(q0, float)]
        s, prev = sc.start_cell, None
        for n in range(n_slots):
            z = channel_rng.standard_normal((sc.n_users, 3)).tolist()
            u = policy_rng.random(2).tolist()
            snr = 0.0
            for k in range(sc.n_users):
                ux, uy = sc.users_xy[n, k]
                (cx, cy), height = centres[s % n_cells], sc.altitudes_m[s // n_cells]
                d = math.sqrt((ux - cx) ** 2 + (uy - cy) ** 2 + height**2)
                los = bool(sc.los[n, k, s])
                st = states[los]
                xi = 10 ** (st.shadowing_std_db * z[k][0] / 10)
                scatter = math.sqrt(1 / (2 * (k_factor[los] + 1)))
                g2 = (math.sqrt(k_factor[los] / (k_factor[los] + 1)) + scatter * z[k][1]) ** 2 + (scatter * z[k][2]) ** 2
                snr += snr_scale * beta[los] * d ** (-st.alpha) * xi * g2
            r = math.log2(1.0 + snr)
            rates[i, n], cells[i, n] = r, s
            if prev is not None:
                ps, pa, penalty = prev
                q[ps][pa] += params.alpha * (r + penalty + params.gamma * max(q[s]) - q[ps][pa])
            best = max(q[s])
            ties = [a for a in range(n_actions) if q[s][a] == best]
            # decayed exploration, never below its floor (eq. of QLearningParams, in scalars)
            epsilon = max(params.epsilon * math.exp(-params.epsilon_decay_per_slot * n), params.epsilon_min)
            if u[0] < epsilon:
                a = min(int(u[0] / epsilon * n_actions), n_actions - 1)
            else:
                a = ties[int(u[1] * len(ties))]
            prev = (s, a, -params.offgrid_penalty if off[s][a] else 0.0)
            s = nxt[s][a]
    return rates, cells
