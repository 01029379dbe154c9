"""What the environments observe: the UAV's state, or its cell and altitude with the users and the
last rate, or all of it as one vector in [0, 1] for networks.

With one altitude level (the paper's) the UAV's state is its cell and the altitude is H, so
nothing of the altitude is observed; with several levels (``scenario.altitudes_m``) every kind
of observation includes it, as below.
"""

import numpy as np
from gymnasium import spaces

OBSERVATIONS = ("cell", "rich", "flat")
RATE_HALF_BPS = 10.0
"""The rate (bps/Hz) that the flat observation maps to 0.5: ``rate / (rate + RATE_HALF_BPS)``."""


def layered(scenario):
    """True if the scenario has more than one altitude level: then the observations include it."""
    return len(scenario.altitudes_m) > 1


def observation_space(kind, scenario):
    """The space of one seed's observation of `kind`.

    - ``"cell"``: ``Discrete(L * C)``, the UAV's state ``level * C + cell`` (the indices of
      ``scenario.transitions()`` and of the pipeline's Q-tables); with one level, ``Discrete(C)``,
      the cell.
    - ``"rich"``: a ``Dict`` of the UAV's ``"cell"`` (``Discrete(C)``), the users' current
      positions ``"users_xy"`` (K, 2) in metres and the rate just measured ``"rate"`` (1,) in
      bps/Hz, which is unbounded above (shadowing and fading are); with several levels also the
      UAV's altitude ``"altitude_m"`` (1,) in metres, in ``[altitudes_m[0], altitudes_m[-1]]``.
    - ``"flat"``: ``Box(0, 1, (4 + 2K,))``, with several levels ``(5 + 2K,)``: see :func:`flat`.
    """
    if kind not in OBSERVATIONS:
        raise ValueError(f"observation must be one of {OBSERVATIONS}, got {kind!r}")
    if kind == "cell":
        return spaces.Discrete(scenario.n_states)
    if kind == "flat":
        return spaces.Box(0.0, 1.0, (4 + 2 * scenario.n_users + layered(scenario),), np.float32)
    half = scenario.grid.area_m / 2
    rich = {
        "cell": spaces.Discrete(scenario.grid.n_cells),
        "users_xy": spaces.Box(-half, half, (scenario.n_users, 2), np.float32),
        "rate": spaces.Box(0.0, np.inf, (1,), np.float32),
    }
    if layered(scenario):
        levels = scenario.altitudes_m
        rich["altitude_m"] = spaces.Box(levels[0], levels[-1], (1,), np.float32)
    return spaces.Dict(rich)


def altitudes(flight):
    """The UAV's altitude per seed, shape (S,), m."""
    return np.asarray(flight.scenario.altitudes_m)[flight.levels]


def flat(flight, rate):
    """The rich observation as one vector in [0, 1] per seed, for networks: shape (S, 4 + 2K), or
    (S, 5 + 2K) with several altitude levels.

    Columns: the UAV's x and y as fractions of the area (0 at the west or south edge), the slot as
    a fraction of the horizon (0 at slot 0, 1 at slot N - 1), the rate just measured squashed to
    ``rate / (rate + RATE_HALF_BPS)`` (monotone, so nothing is lost; bounded, so the space is
    finite), then every user's x and y as fractions of the area; with several levels, last, the
    UAV's altitude as a fraction of the levels' span (0 at the first level, H, 1 at the top).
    """
    grid, scenario = flight.scenario.grid, flight.scenario
    origin, n_seeds = -grid.area_m / 2, len(flight.states)
    uav = (grid.centres[flight.cells] - origin) / grid.area_m  # (S, 2)
    users = (scenario.users_xy[flight.slot].ravel() - origin) / grid.area_m  # (2K,)
    slot = flight.slot / (scenario.n_slots - 1)
    squashed = rate / (rate + RATE_HALF_BPS)  # (S,)
    columns = [uav, np.full(n_seeds, slot), squashed, np.broadcast_to(users, (n_seeds, users.size))]
    if layered(scenario):
        low, high = scenario.altitudes_m[0], scenario.altitudes_m[-1]
        columns.append((altitudes(flight) - low) / (high - low))
    return np.column_stack(columns).astype(np.float32)


def observe(kind, flight, rate):
    """The batched observation of every seed: states (S,), the rich dict with (S,), (S, K, 2),
    (S, 1) and with several levels (S, 1), or the flat (S, 4 + 2K) or (S, 5 + 2K)."""
    if kind == "cell":
        return flight.states.astype(np.int64)
    if kind == "flat":
        return flat(flight, rate)
    cells = flight.cells.astype(np.int64)
    users = flight.scenario.users_xy[flight.slot].astype(np.float32)
    rich = {"cell": cells, "users_xy": np.broadcast_to(users, (len(cells), *users.shape)).copy(),
            "rate": rate.astype(np.float32)[:, None]}
    if layered(flight.scenario):
        rich["altitude_m"] = altitudes(flight).astype(np.float32)[:, None]
    return rich
