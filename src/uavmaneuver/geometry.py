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
    if not uav_height_m > 0:
        raise ValueError(f"uav_height_m must be > 0, got {uav_height_m}")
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
