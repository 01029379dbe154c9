"""The summaries kept of every run of a city (:mod:`uavmaneuver.ensembles.ensemble` lists them):
what a run's per-slot records are reduced to before they are dropped."""

import numpy as np

from ..agents.per_user import FAIR_SUMMARIES

SUMMARIES = ("prefix", "blocks", "majority")
#: Kept where the UAV flies several altitude levels: ``altitude`` (S, N / block) float32, the
#: UAV's mean altitude over each block, m (:func:`altitude_blocks`).
SPACE_SUMMARIES = ("altitude",)
#: Per-city scalars, each a (B,) array: city index, :func:`~uavmaneuver.physics.cities.city_properties`,
#: and the (C, D) fitted to the building map.
CITY_KEYS = ("cities", "built_share", "n_boxes", "los_share", "heuristic_no_los_share", "fit_C", "fit_D")


def summary_parts(spec):
    """The summaries kept of every run of `spec`: the per-user ones too where it decides fairness,
    the altitude too where it flies several levels."""
    layered = len(spec.scenario.get("altitudes_m") or ()) > 1
    return SUMMARIES + (FAIR_SUMMARIES if spec.fairness else ()) + (SPACE_SUMMARIES if layered else ())


def summarise(rate, los_users, durations, block_slots, n_users):
    """Summaries of one run (see :mod:`uavmaneuver.ensembles.ensemble`).

    Parameters
    ----------
    rate : ndarray, shape (S, N), bps/Hz
    los_users : ndarray of int, shape (S, N)
    durations : sequence of int, each in 1..N
    block_slots : int, dividing N
    n_users : int, K

    Returns
    -------
    dict with ``prefix`` (S, D) float64, ``blocks`` and ``majority`` (S, N / block) float32
    """
    n_seeds, n_slots = rate.shape
    durations = np.asarray(durations, dtype=np.int64)
    if n_slots % block_slots or np.any((durations < 1) | (durations > n_slots)):
        raise ValueError(f"cities: block_slots ({block_slots}) must divide and durations {durations.tolist()} "
                         f"lie within the horizon ({n_slots} slots)")
    csum = np.cumsum(rate.astype(float), axis=1)
    return {
        "prefix": csum[:, durations - 1] / durations,
        "blocks": block_means(rate, block_slots),
        "majority": block_means(los_users >= n_users // 2 + 1, block_slots),
    }


def block_means(values, block_slots):
    """Mean of `values` (S, N) over each block of `block_slots` slots (which divides N), computed in
    float64 and kept as float32: (S, N / block), the resolution every block summary keeps."""
    n_seeds, n_slots = values.shape
    blocks = values.reshape(n_seeds, n_slots // block_slots, block_slots)
    return blocks.mean(axis=2, dtype=np.float64).astype(np.float32)


def altitude_blocks(states, space, block_slots):
    """The UAV's mean altitude per block of `block_slots` slots, (S, N / block) float32 in m, from
    its states (S, N) (numbered as :class:`~uavmaneuver.physics.maneuvers.StateSpace` does): how
    high a design chooses to fly, and when."""
    return block_means(space.state_altitudes()[np.asarray(states)], block_slots)
