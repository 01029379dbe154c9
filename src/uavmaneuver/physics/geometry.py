"""Buildings, the UAV grid and exact line-of-sight by the slab method.

LoS is decided analytically (segment against axis-aligned boxes), never by sampling points along
the segment, so a link that grazes a wall is classified the same way every time.
"""

from dataclasses import dataclass

import numpy as np

#: Action order of the paper (Section II): hover, left, right, forward, backward.
ACTIONS = ("hover", "left", "right", "forward", "backward")
ACTION_STEPS = np.array([(0, 0), (-1, 0), (1, 0), (0, 1), (0, -1)])  # (A, 2) in cells
N_ACTIONS = len(ACTIONS)


def check_buildings(buildings):
    """Return `buildings` as a float (B, 5) array or raise a ValueError saying what is wrong."""
    arr = np.asarray(buildings, dtype=float)
    if arr.size == 0:
        return np.zeros((0, 5))
    if arr.ndim != 2 or arr.shape[1] != 5:
        raise ValueError(
            f"buildings must have shape (B, 5) with columns xmin, ymin, xmax, ymax, height_m; "
            f"got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError("buildings must be finite numbers")
    if np.any(arr[:, 4] < 0):
        raise ValueError("buildings: height_m (column 5) must be >= 0")
    if np.any(arr[:, 2] < arr[:, 0]) or np.any(arr[:, 3] < arr[:, 1]):
        raise ValueError("buildings: each box needs xmin <= xmax and ymin <= ymax")
    return arr


def check_uav_height(uav_height_m):
    """Return `uav_height_m` as a float or raise a ValueError if it is not > 0."""
    if not uav_height_m > 0:
        raise ValueError(f"uav_height_m must be > 0, got {uav_height_m}")
    return float(uav_height_m)


def _axis_interval(s, d, lo, hi):
    """Parameter interval [near, far] where s + t d lies in [lo, hi] (whole line if d == 0 inside)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t_lo = (lo - s) / d
        t_hi = (hi - s) / d
    moving = d != 0
    inside = (s >= lo) & (s <= hi)
    near = np.where(moving, np.minimum(t_lo, t_hi), np.where(inside, -np.inf, np.inf))
    far = np.where(moving, np.maximum(t_lo, t_hi), np.where(inside, np.inf, -np.inf))
    return near, far


def _blocked(start, delta, boxes, z_near, z_far):
    """Slab test in x and y for every box, given each box's admissible t-range from the z-slab.

    Loops over boxes (few) rather than broadcasting them, so temporaries stay the size of the
    segment batch. When no segment is parallel to an axis (the usual case) the slabs need no
    special cases, which is about twice as fast as the general path and gives the same answer.
    """
    shape = np.broadcast_shapes(start.shape[:-1], delta.shape[:-1])
    blocked = np.zeros(shape, dtype=bool)
    sx, sy, dx, dy = start[..., 0], start[..., 1], delta[..., 0], delta[..., 1]
    oblique = bool(np.all(dx != 0) and np.all(dy != 0))
    for b, (xmin, ymin, xmax, ymax, _) in enumerate(boxes):
        if oblique:
            ax, bx = (xmin - sx) / dx, (xmax - sx) / dx
            ay, by = (ymin - sy) / dy, (ymax - sy) / dy
            near_x, far_x = np.minimum(ax, bx), np.maximum(ax, bx)
            near_y, far_y = np.minimum(ay, by), np.maximum(ay, by)
        else:
            near_x, far_x = _axis_interval(sx, dx, xmin, xmax)
            near_y, far_y = _axis_interval(sy, dy, ymin, ymax)
        enter = np.maximum(np.maximum(near_x, near_y), np.maximum(z_near[..., b], 0.0))
        leave = np.minimum(np.minimum(far_x, far_y), np.minimum(z_far[..., b], 1.0))
        blocked |= enter <= leave
    return blocked


def segment_blocked(start, end, buildings):
    """True where the 3D segment start -> end touches a box (closed) standing on the ground.

    Parameters
    ----------
    start, end : ndarray, shape (..., 3)
        Segment end points in metres; they broadcast against each other.
    buildings : ndarray, shape (B, 5)
        ``xmin, ymin, xmax, ymax, height_m`` of boxes occupying ``[0, height_m]`` in z.

    Returns
    -------
    ndarray of bool, shape (...)
    """
    start, end = np.broadcast_arrays(np.asarray(start, float), np.asarray(end, float))
    boxes = check_buildings(buildings)
    z_near, z_far = _axis_interval(start[..., 2:3], end[..., 2:3] - start[..., 2:3], 0.0, boxes[:, 4])
    return _blocked(start, end - start, boxes, z_near, z_far)


def line_of_sight(users_xy, uav_xy, buildings, uav_height_m):
    """True where the segment from a ground user (z = 0) to the UAV touches no building.

    Parameters
    ----------
    users_xy, uav_xy : ndarray, shape (..., 2)
        Horizontal positions in metres; they broadcast against each other.
    buildings : ndarray, shape (B, 5)
        ``xmin, ymin, xmax, ymax, height_m``.
    uav_height_m : float
        UAV altitude, > 0.
    """
    uav_height_m = check_uav_height(uav_height_m)
    boxes = check_buildings(buildings)
    users_xy = np.asarray(users_xy, float)
    delta = np.asarray(uav_xy, float) - users_xy
    # The segment rises linearly from z = 0 to z = H, so it is below a roof for t <= height / H.
    return ~_blocked(users_xy, delta, boxes, np.zeros(len(boxes)), boxes[:, 4] / uav_height_m)


def inside_footprints(points_xy, buildings):
    """True where a ground point lies in (or on the wall of) a building footprint of height > 0."""
    boxes = check_buildings(buildings)
    boxes = boxes[boxes[:, 4] > 0]
    p = np.asarray(points_xy, float)[..., None, :]  # (..., 1, 2)
    inside = (p[..., 0] >= boxes[:, 0]) & (p[..., 0] <= boxes[:, 2])
    inside &= (p[..., 1] >= boxes[:, 1]) & (p[..., 1] <= boxes[:, 3])
    return inside.any(axis=-1)


@dataclass(frozen=True)
class Grid:
    """Square service area centred at the origin, split into n x n cells the UAV hovers over.

    Cell index c = iy * n + ix; the UAV sits on cell centres and moves ``step_cells`` cells per
    slot. Moves that would leave the grid keep the UAV in place and are flagged ``off_grid``.
    """

    area_m: float
    n: int
    step_cells: int = 1

    def __post_init__(self):
        if not self.area_m > 0:
            raise ValueError(f"area_m must be > 0, got {self.area_m}")
        if int(self.n) != self.n or self.n < 1:
            raise ValueError(f"grid_cells must be a positive integer, got {self.n}")
        if int(self.step_cells) != self.step_cells or self.step_cells < 1:
            raise ValueError(f"step_m must be a positive multiple of the cell size, got {self.step_cells} cells")

    @property
    def cell_m(self):
        return self.area_m / self.n

    @property
    def n_cells(self):
        return self.n * self.n

    @property
    def centres(self):
        """ndarray, shape (C, 2): cell centres in metres."""
        axis = -self.area_m / 2 + self.cell_m * (np.arange(self.n) + 0.5)
        ix, iy = np.meshgrid(np.arange(self.n), np.arange(self.n))
        return np.stack([axis[ix.ravel()], axis[iy.ravel()]], axis=1)

    def cell_of(self, xy, name="position"):
        """Index of the cell whose centre is `xy`; raises if `xy` is not a cell centre."""
        xy = np.asarray(xy, float)
        ixy = (xy + self.area_m / 2) / self.cell_m - 0.5
        if np.any(np.abs(ixy - np.round(ixy)) > 1e-9) or np.any(ixy < -1e-9) or np.any(ixy > self.n - 1 + 1e-9):
            raise ValueError(
                f"{name} {xy.tolist()} is not a cell centre of the {self.n} x {self.n} grid over "
                f"[{-self.area_m / 2}, {self.area_m / 2}] m"
            )
        ix, iy = np.round(ixy).astype(int)
        return int(iy * self.n + ix)

    def transitions(self):
        """Next cell and off-grid flag for every (cell, action): two (C, A) arrays."""
        ix, iy = np.arange(self.n_cells) % self.n, np.arange(self.n_cells) // self.n
        tx = ix[:, None] + self.step_cells * ACTION_STEPS[None, :, 0]
        ty = iy[:, None] + self.step_cells * ACTION_STEPS[None, :, 1]
        off = (tx < 0) | (tx >= self.n) | (ty < 0) | (ty >= self.n)
        nxt = np.where(off, np.arange(self.n_cells)[:, None], ty * self.n + tx)
        return nxt, off


def manhattan_layout(rng, area_m, block_m, street_m, height_m, fill_probability=1.0, height_std_m=0.0):
    """A seeded Manhattan-style city: square blocks separated by streets, some left empty.

    Streets of width `street_m` run along both axes with a half street at the border; each block
    gets a building with probability `fill_probability`, of height N(height_m, height_std_m)
    clipped at >= 1 m.

    Returns
    -------
    ndarray, shape (B, 5)
    """
    if not 0 <= fill_probability <= 1:
        raise ValueError(f"fill_probability must be in [0, 1], got {fill_probability}")
    if block_m <= 0 or street_m < 0:
        raise ValueError("block_m must be > 0 and street_m >= 0")
    pitch = block_m + street_m
    n_blocks = int(np.floor((area_m + 1e-9) / pitch))
    if n_blocks < 1:
        raise ValueError(f"block_m + street_m = {pitch} m does not fit in area_m = {area_m} m")
    margin = (area_m - n_blocks * pitch) / 2 + street_m / 2
    starts = -area_m / 2 + margin + pitch * np.arange(n_blocks)
    x0, y0 = np.meshgrid(starts, starts)
    x0, y0 = x0.ravel(), y0.ravel()
    keep = rng.random(x0.size) < fill_probability
    heights = np.maximum(1.0, height_m + height_std_m * rng.standard_normal(x0.size))
    boxes = np.stack([x0, y0, x0 + block_m, y0 + block_m, heights], axis=1)
    return boxes[keep]


#: Pieces of border-crossing buildings thinner than this (m) are dropped after clipping.
SLIVER_M = 1.0


def _check_itu(area_m, alpha, beta_per_km2, height_m, gamma_m, jitter):
    """Raise a ValueError naming the first of :func:`itu_city`'s arguments out of range."""
    if not area_m > 0:
        raise ValueError(f"area_m must be > 0, got {area_m}")
    if not 0 < alpha < 1:
        raise ValueError(f"alpha (built-up share) must be in (0, 1), got {alpha}")
    if not beta_per_km2 > 0:
        raise ValueError(f"beta_per_km2 (buildings per km^2) must be > 0, got {beta_per_km2}")
    if (height_m is None) == (gamma_m is None):
        raise ValueError("give exactly one of height_m (fixed heights) and gamma_m (Rayleigh scale)")
    if not (height_m if gamma_m is None else gamma_m) > 0:
        name, value = ("height_m", height_m) if gamma_m is None else ("gamma_m", gamma_m)
        raise ValueError(f"{name} must be > 0, got {value}")
    if not 0 <= jitter <= 1:
        raise ValueError(f"jitter must be in [0, 1], got {jitter}")


def itu_city(rng, area_m, alpha, beta_per_km2, height_m=None, gamma_m=None, *, jitter=0.5):
    """A seeded ITU-R P.1410 built-up area: square buildings on a randomly shifted square lattice.

    ITU-R P.1410 describes a built-up area by three numbers only: the share of land covered by
    buildings (`alpha`), the number of buildings per km^2 (`beta_per_km2`) and the scale of their
    Rayleigh-distributed heights (`gamma_m`). Its usual realisation puts square buildings of side
    ``W = 1000 sqrt(alpha / beta)`` m on a square lattice of pitch ``P = 1000 / sqrt(beta)`` m, so
    streets are ``S = P - W`` wide. That is a single city; to draw many different cities from one
    parameter set we add two choices of our own, which the ITU text does not prescribe: a uniform
    random lattice phase, and for each building a uniform random shift of at most
    ``jitter * S / 2`` in x and in y from the centre of its lattice cell. Buildings stay inside their
    cells, so they never overlap and every street between two neighbours is at least
    ``(1 - jitter) S`` wide; the lines between cells are always free. Because of the random phase,
    every ground point is built on with probability exactly alpha, whatever the jitter.

    Buildings crossing the border of the area are clipped to it, and clipped pieces thinner than
    :data:`SLIVER_M` (1 m) in x or y are dropped: they would be walls, not buildings. This lowers
    the expected built-up share by about ``2 W SLIVER_M / (P^2 area_m)`` (1.2e-4 for dense urban
    in 200 m).

    Parameters
    ----------
    rng : numpy.random.Generator
        Consumes, in this order: 2 uniforms (phase), ``2 n^2`` uniforms (shifts) and, for Rayleigh
        heights, ``n^2`` Rayleigh draws, with ``n = ceil(area_m / P) + 1`` lattice cells per axis
        (cells are drawn before clipping, so the count does not depend on the outcome).
    area_m : float
        Side of the square area centred at the origin, m.
    alpha : float
        Built-up share of the land, in (0, 1).
    beta_per_km2 : float
        Buildings per km^2, > 0.
    height_m, gamma_m : float, optional
        Exactly one: a fixed building height (m, > 0), or the scale of Rayleigh heights (m, > 0;
        mean ``gamma_m sqrt(pi / 2)``).
    jitter : float, keyword-only
        Shift range as a share of the street width, in [0, 1]; 0 is the regular lattice (random
        phase only), 1 lets buildings reach the edges of their cells.

    Returns
    -------
    ndarray, shape (B, 5)
        ``xmin, ymin, xmax, ymax, height_m`` in metres, inside ``[-area_m / 2, area_m / 2]^2``.
    """
    _check_itu(area_m, alpha, beta_per_km2, height_m, gamma_m, jitter)
    pitch = 1000.0 / np.sqrt(beta_per_km2)
    side = np.sqrt(alpha) * pitch
    street = pitch - side  # width of the streets, m
    half, n = area_m / 2, int(np.ceil(area_m / pitch)) + 1
    phase = rng.uniform(0.0, pitch, size=2)
    shift = rng.uniform(-1.0, 1.0, size=(n * n, 2))
    heights = np.full(n * n, float(height_m)) if gamma_m is None else rng.rayleigh(gamma_m, size=n * n)
    ix, iy = np.divmod(np.arange(n * n), n)
    cells = -half - phase + pitch * np.stack([ix, iy], axis=1)  # (n^2, 2) lower cell corners
    lo = cells + street / 2 * (1.0 + jitter * shift)
    hi = lo + side
    lo_clip, hi_clip = np.maximum(lo, -half), np.minimum(hi, half)
    clipped = (lo < -half) | (hi > half)
    keep = np.all(~clipped | (hi_clip - lo_clip >= SLIVER_M), axis=1)
    return np.column_stack([lo_clip, hi_clip, heights])[keep]
