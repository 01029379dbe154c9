"""Compiled LoS flags of every (slot, user, cell) link: the scenario's table, link by link.

:func:`~uavmaneuver.physics.geometry.line_of_sight` tests every segment of a batch against every box in
numpy. Here each link tests its boxes one after the other and stops at the first that blocks it,
trying first the box that blocked the latest blocked link: neighbouring cells are usually hidden by
the same building. A box is dismissed at the first slab comparison that fails, before the quotients
the others need are computed. On the paper's scenario (73% of the links blocked) the table takes a
tenth of numpy's time. The comparisons are those of ``line_of_sight`` on the same quotients, so the
flags are identical (tests check this on grazing and degenerate cases). Only
:func:`~uavmaneuver.physics.scenario.compute_los` imports this module, at run time, so that building the
workflow's DAG loads no compiler.
"""

import numpy as np

from ..core.jit import njit


@njit(inline="always")
def _touches(sx, sy, dx, dy, xmin, ymin, xmax, ymax, roof_t):  # pragma: no cover (compiled)
    """Whether ``(sx, sy) + t (dx, dy)``, 0 <= t <= `roof_t`, meets the closed footprint.

    ``line_of_sight`` asks ``max(near_x, near_y, 0) <= min(far_x, far_y, roof_t)``; that is the
    conjunction of the pairwise comparisons, which are asked here one at a time, cheapest
    rejections first, on the same quotients (``(lo - s) / d``; a slab with d == 0 is all or nothing).
    Comparisons are written as ``not a <= b`` so that a NaN rejects, as it does in numpy.
    """
    if dx != 0:
        near_x = (xmin - sx) / dx if dx > 0 else (xmax - sx) / dx
        if not near_x <= roof_t:
            return False
        far_x = (xmax - sx) / dx if dx > 0 else (xmin - sx) / dx
        if not 0.0 <= far_x:
            return False
    elif sx < xmin or sx > xmax:
        return False
    else:
        near_x, far_x = -np.inf, np.inf
    if dy != 0:
        near_y = (ymin - sy) / dy if dy > 0 else (ymax - sy) / dy
        if not near_y <= roof_t:
            return False
        far_y = (ymax - sy) / dy if dy > 0 else (ymin - sy) / dy
        if not 0.0 <= far_y:
            return False
    elif sy < ymin or sy > ymax:
        return False
    else:
        near_y, far_y = -np.inf, np.inf
    return near_x <= far_y and near_y <= far_x


@njit(cache=True, error_model="numpy")
def los_flags(users_xy, cells_xy, boxes, uav_height_m, out):  # pragma: no cover (compiled)
    """Fill `out` (T, K, C) with the LoS flags of users `users_xy` (T, K, 2) to a UAV over the
    cells `cells_xy` (C, 2) at `uav_height_m`; `boxes` (B, 5) as checked by ``check_buildings``."""
    n_boxes = boxes.shape[0]
    roof_t = np.empty(n_boxes)  # the segment is below box b's roof for t <= roof_t[b]
    for b in range(n_boxes):
        roof_t[b] = min(boxes[b, 4] / uav_height_m, 1.0)
    last = 0  # the box that blocked the latest blocked link
    for n in range(users_xy.shape[0]):
        for k in range(users_xy.shape[1]):
            sx, sy = users_xy[n, k, 0], users_xy[n, k, 1]
            for c in range(cells_xy.shape[0]):
                dx, dy = cells_xy[c, 0] - sx, cells_xy[c, 1] - sy
                clear = True
                for i in range(n_boxes):
                    b = last + i if last + i < n_boxes else last + i - n_boxes
                    if _touches(sx, sy, dx, dy, boxes[b, 0], boxes[b, 1], boxes[b, 2], boxes[b, 3], roof_t[b]):
                        clear, last = False, b
                        break
                out[n, k, c] = clear
