"""The oracle's finite-horizon DP as a compiled loop (:func:`~uavmaneuver.agents.oracle.plan_oracle`).

numpy makes a few passes over a (cells, actions) array per slot: 0.23 to 0.35 CPU-s for 10,000
slots, once per city and channel; this loop takes a quarter to a sixth of that
(``benchmarks/bench_compiled_starts.py``). It makes the same additions and picks the same (first)
maximising action as numpy's ``argmax``, so the plan and the values are bit for bit those of the
numpy recursion. Only jobs that plan load it.
"""

import numpy as np

from ..core.jit import njit


@njit(cache=True)
def backward_induction(expected, nxt, policy):  # pragma: no cover (compiled)
    """Fill `policy` (N, C) int8 with the best action per (slot, cell); return V_0 (C,).

    ``V_n(c) = expected[n, c] + max_a V_{n+1}(nxt[c, a])``, ``V_N = 0``; ties go to the first
    action, as ``argmax`` does (the rates are finite: no NaN to order).
    """
    n_slots, n_cells = expected.shape
    n_actions = nxt.shape[1]
    value, ahead = np.zeros(n_cells), np.empty(n_cells)
    for n in range(n_slots - 1, -1, -1):
        for c in range(n_cells):
            best, best_a = value[nxt[c, 0]], 0
            for a in range(1, n_actions):
                v = value[nxt[c, a]]
                if v > best:
                    best, best_a = v, a
            policy[n, c] = best_a
            ahead[c] = expected[n, c] + best
        value, ahead = ahead, value
    return value
