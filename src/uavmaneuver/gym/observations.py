"""What the environments observe: the UAV's cell, or with the users and the last rate, or all of
it as one vector in [0, 1] for networks."""

import numpy as np
from gymnasium import spaces

OBSERVATIONS = ("cell", "rich", "flat")
RATE_HALF_BPS = 10.0
"""The rate (bps/Hz) that the flat observation maps to 0.5: ``rate / (rate + RATE_HALF_BPS)``."""


def observation_space(kind, scenario):
    """``Discrete(C)`` (the UAV's cell) for ``"cell"``; for ``"rich"`` a ``Dict`` that adds the users'
    current positions (K, 2) in metres and the rate just measured (1,) in bps/Hz, which is unbounded
    above (shadowing and fading are); for ``"flat"`` a ``Box(0, 1, (4 + 2K,))``, see :func:`flat`."""
    if kind not in OBSERVATIONS:
        raise ValueError(f"observation must be one of {OBSERVATIONS}, got {kind!r}")
    cell = spaces.Discrete(scenario.grid.n_cells)
    if kind == "cell":
        return cell
    if kind == "flat":
        return spaces.Box(0.0, 1.0, (4 + 2 * scenario.n_users,), np.float32)
    half = scenario.grid.area_m / 2
    return spaces.Dict({
        "cell": cell,
        "users_xy": spaces.Box(-half, half, (scenario.n_users, 2), np.float32),
        "rate": spaces.Box(0.0, np.inf, (1,), np.float32),
    })


def flat(flight, rate):
    """The rich observation as one vector in [0, 1] per seed, for networks: shape (S, 4 + 2K).

    Columns: the UAV's x and y as fractions of the area (0 at the west or south edge), the slot as
    a fraction of the horizon (0 at slot 0, 1 at slot N - 1), the rate just measured squashed to
    ``rate / (rate + RATE_HALF_BPS)`` (monotone, so nothing is lost; bounded, so the space is
    finite), then every user's x and y as fractions of the area.
    """
    grid, scenario = flight.scenario.grid, flight.scenario
    origin, n_seeds = -grid.area_m / 2, len(flight.cells)
    uav = (grid.centres[flight.cells] - origin) / grid.area_m  # (S, 2)
    users = (scenario.users_xy[flight.slot].ravel() - origin) / grid.area_m  # (2K,)
    slot = flight.slot / (scenario.n_slots - 1)
    squashed = rate / (rate + RATE_HALF_BPS)  # (S,)
    return np.column_stack([uav, np.full(n_seeds, slot), squashed,
                            np.broadcast_to(users, (n_seeds, users.size))]).astype(np.float32)


def observe(kind, flight, rate):
    """The batched observation of every seed: cells (S,), the rich dict with (S, K, 2) and (S, 1), or
    the flat (S, 4 + 2K)."""
    cells = flight.cells.astype(np.int64)
    if kind == "cell":
        return cells
    if kind == "flat":
        return flat(flight, rate)
    users = flight.scenario.users_xy[flight.slot].astype(np.float32)
    return {"cell": cells, "users_xy": np.broadcast_to(users, (len(cells), *users.shape)).copy(),
            "rate": rate.astype(np.float32)[:, None]}
