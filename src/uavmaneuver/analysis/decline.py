"""The late decline: where each design's ensemble curve peaks, how far it falls by the end, and a
test of why (docs/preregistration.md, "The late decline").

The curve is the one :func:`~uavmaneuver.analysis.aggregate.ensemble_convergence_table` draws: a trailing
moving average over ``window`` slots of the stored block means ``blocks__<policy>`` (B, S, N /
block) of a city batch (:mod:`uavmaneuver.analysis.ensemble_claims`), pooled over cities and seeds. The
peak is its largest value where the window is full; the final level is the mean rate over the last
``final`` slots; the decline is the peak minus the final level.

**The peak's selection.** The peak slot is picked on the pooled curve, and every (city, seed) is
then measured at that fixed slot, so the nested interval over cities and seeds is an interval for
the drop from *that* slot, given it. It does not carry the choice of the slot: picking the largest
of many noisy points biases the peak, hence the decline, upward, most where cities disagree on
when they peak. The ``heldout`` columns remove that bias: each half of the cities (the first and
the second half in city order) is measured at the peak slot of the other half's pooled curve, so
no value is measured at a slot its own city picked. That slot is not the ensemble's true peak
either, so the held-out decline errs low where the fixed-slot one errs high: in expectation the
two bracket the decline from the ensemble's own peak. The mechanism test measures its test cities at slots picked on the headline's
other cities in the same way.

**Beyond the oracle.** The users' walk changes what any design can reach, the oracle's included:
a design's decline "beyond the oracle's" subtracts, per city and seed, the oracle's own change over
the same span (from the design's slot to the end), paired by the common random numbers. It is 0
for the oracle itself.
"""

import numpy as np
import pandas as pd

from .stats import moving_average, nested_mean_ci
from .verdicts import holds_beyond, refuted_beyond, verdict

__all__ = ["COLUMNS", "MECHANISM_COLUMNS", "PREDICTION_COLUMNS", "city_subset", "decline_table",
           "drops", "heldout_points", "mechanism_tables", "peak_point"]

LEVEL = 0.95
REFERENCE = "oracle"
COLUMNS = ("policy", "peak_bps_hz", "peak_slot", "final_bps_hz", "decline_bps_hz", "ci_low", "ci_high",
           "beyond_oracle_bps_hz", "beyond_ci_low", "beyond_ci_high", "heldout_beyond_bps_hz", "heldout_ci_low",
           "heldout_ci_high", "n_cities", "n_seeds")
#: The mechanism table: each variant's own curve (as in COLUMNS), then the drop from the slot picked
#: on the selection cities (``from_slot``), beyond the oracle's.
MECHANISM_COLUMNS = ("variant", *COLUMNS[:10], "from_slot", "drop_beyond_bps_hz", "drop_ci_low", "drop_ci_high",
                     "n_cities", "n_seeds")
PREDICTION_COLUMNS = ("prediction", "policy", "statement", "value_bps_hz", "ci_low", "ci_high", "threshold_bps_hz",
                      "verdict", "n_cities", "n_seeds")
#: The registered variants (docs/preregistration.md, "The late decline") and the learners predicted on.
PREREGISTERED, STILL, FLOOR = "preregistered", "users_still", "exploration_floor"
TESTED = ("rl", "enhanced_plos")
#: Prediction -> (variant, kind, statement): "below" D_v < bound, "shrinks" D_pre - D_v > 0.
PREDICTIONS = {"W1": (STILL, "below", "its decline beyond the oracle's, with users standing still, is below {bound} bps/Hz"),
               "W2": (STILL, "shrinks", "users standing still reduce its decline beyond the oracle's"),
               "E1": (FLOOR, "shrinks", "an exploration floor reduces its decline beyond the oracle's")}


def _blocks(slots, block_slots, key):
    if int(slots) != slots or slots <= 0 or slots % block_slots:
        raise ValueError(f"{key} ({slots} slots) must be a positive multiple of cities.block_slots ({block_slots})")
    return int(slots) // int(block_slots)


def peak_point(ma, window):
    """Index of the largest point of the pooled curve among the points with a full window.

    Parameters
    ----------
    ma : ndarray, shape (B, S, P)
        Moving averages over `window` blocks, bps/Hz.
    window : int
        Blocks in the window; the first ``window - 1`` points average fewer and are not peaks.
    """
    pooled = ma.mean(axis=(0, 1))  # (P,)
    first = min(int(window), pooled.size) - 1
    return first + int(np.argmax(pooled[first:]))


def drops(ma, blocks, point, final):
    """Per city and seed, the moving average at `point` minus the mean of the last `final` blocks.

    Parameters
    ----------
    ma, blocks : ndarray, shape (B, S, P), bps/Hz
    point : int, or ndarray of int, shape (B,), one point per city
    final : int
        Blocks in the final window.

    Returns
    -------
    ndarray, shape (B, S), bps/Hz
    """
    at = np.broadcast_to(np.asarray(point), ma.shape[:1])[:, None, None]  # (B, 1, 1)
    peak = np.take_along_axis(ma, np.broadcast_to(at, (*ma.shape[:2], 1)), axis=-1)[..., 0]
    return peak - blocks[..., -int(final):].mean(axis=-1)


def heldout_points(ma, window):
    """Per city, the peak point of the other half of the cities' pooled curve, shape (B,): the
    first ``B // 2`` cities take the second half's peak and the others the first half's."""
    half = ma.shape[0] // 2
    if half < 1:
        raise ValueError(f"heldout_points: needs at least 2 cities, got {ma.shape[0]}")
    points = np.empty(ma.shape[0], dtype=np.int64)
    points[:half], points[half:] = peak_point(ma[half:], window), peak_point(ma[:half], window)
    return points


def _ci(values, resamples, rng):
    return nested_mean_ci(values, LEVEL, resamples, rng)  # (mean, low, high)


def _curves(summaries, policy, window):
    blocks = np.asarray(summaries[f"blocks__{policy}"], dtype=float)  # (B, S, P)
    return moving_average(blocks, window, axis=-1), blocks


def _own_row(policy, own, ref, window, final, block_slots, resamples, rng):
    """The COLUMNS up to ``beyond_ci_high`` of `policy` on its own pooled curve. `own` and `ref`
    are (moving averages, blocks) of the design and of the oracle."""
    point = peak_point(own[0], window)
    decline = drops(*own, point, final)
    beyond = decline - drops(*ref, point, final)
    row = {"policy": policy, "peak_bps_hz": float(own[0][..., point].mean()),
           "peak_slot": (point + 1) * int(block_slots) - 1,
           "final_bps_hz": float(own[1][..., -final:].mean())}
    row.update(zip(("decline_bps_hz", "ci_low", "ci_high"), _ci(decline, resamples, rng)))
    row.update(zip(("beyond_oracle_bps_hz", "beyond_ci_low", "beyond_ci_high"), _ci(beyond, resamples, rng)))
    return row


def decline_table(summaries, policies, window_slots, final_window_slots, block_slots, resamples, rng):
    """Each design's peak, its slot, the final level and the decline, with nested 95% CIs.

    Parameters
    ----------
    summaries : dict with ``blocks__<policy>`` (B, S, N / block), bps/Hz, for every policy and the oracle
    policies : sequence of str
    window_slots, final_window_slots, block_slots : int
        The moving average's window, the final window and the block, slots.
    resamples : int
        Bootstrap resamples of every interval.
    rng : numpy.random.Generator
        One generator for the whole table, drawn policy after policy (decline, beyond, held out).

    Returns
    -------
    DataFrame with :data:`COLUMNS` (``peak_slot`` is the last slot of the peak's window; with one
    city the held-out columns are NaN)
    """
    window = _blocks(window_slots, block_slots, "figures.moving_average_slots")
    final = _blocks(final_window_slots, block_slots, "claims.final_window_slots")
    ref = _curves(summaries, REFERENCE, window)
    n_cities, n_seeds = ref[1].shape[:2]
    rows = []
    for policy in policies:
        own = _curves(summaries, policy, window)
        row = _own_row(policy, own, ref, window, final, block_slots, resamples, rng)
        held = (np.nan,) * 3
        if n_cities >= 2:
            points = heldout_points(own[0], window)
            held = _ci(drops(*own, points, final) - drops(*ref, points, final), resamples, rng)
        row.update(zip(("heldout_beyond_bps_hz", "heldout_ci_low", "heldout_ci_high"), held))
        rows.append({**row, "n_cities": n_cities, "n_seeds": n_seeds})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def city_subset(summaries, indices):
    """The merged city summaries (:func:`~uavmaneuver.ensembles.ensemble.merge_batches`) of the cities whose
    index is in `indices`, in city order; the arrays that describe the whole batch as they are."""
    from ..ensembles.ensemble import SHARED_KEYS

    keep = np.isin(summaries["cities"], list(indices))
    if not keep.any():
        raise ValueError(f"city_subset: none of the cities {summaries['cities'].tolist()} is in {list(indices)}")
    return {k: v if k in SHARED_KEYS else v[keep] for k, v in summaries.items()}


def mechanism_tables(variants, selection, policies, window_slots, final_window_slots, block_slots, bound,
                     resamples, rng):
    """The registered test of the decline's explanation: every variant's decline on the test
    cities, and the verdict of each prediction (docs/preregistration.md, "The late decline").

    Parameters
    ----------
    variants : dict name -> summaries
        The test cities' summaries (``blocks__<policy>`` (B, S, N / block)) under each variant, the
        ``preregistered`` settings first; the predictions need ``users_still`` and
        ``exploration_floor`` too. Cities and seeds agree across variants (paired).
    selection : dict
        Summaries of the other cities under the preregistered settings, where each design's
        slot ``from_slot`` is picked (its pooled curve's peak).
    policies : sequence of str
        With the oracle and the learners of :data:`TESTED`.
    window_slots, final_window_slots, block_slots, resamples, rng
        As for :func:`decline_table`; one generator for both tables, variant after variant.
    bound : float
        W1's bound B, bps/Hz.

    Returns
    -------
    mechanism : DataFrame with :data:`MECHANISM_COLUMNS`
    predictions : DataFrame with :data:`PREDICTION_COLUMNS`, one row per prediction and learner
    """
    missing = [v for v in (PREREGISTERED, STILL, FLOOR) if v not in variants]
    missing += [p for p in (REFERENCE, *TESTED) if p not in policies]
    if missing:
        raise ValueError(f"decline: the registered test needs variants {PREREGISTERED}, {STILL}, {FLOOR} and "
                         f"policies {REFERENCE}, {', '.join(TESTED)}; missing {missing}")
    window = _blocks(window_slots, block_slots, "figures.moving_average_slots")
    final = _blocks(final_window_slots, block_slots, "claims.final_window_slots")
    slots = {p: peak_point(_curves(selection, p, window)[0], window) for p in policies}
    rows, beyond = [], {}
    for name, summaries in variants.items():
        ref = _curves(summaries, REFERENCE, window)
        for policy in policies:
            own = _curves(summaries, policy, window)
            row = _own_row(policy, own, ref, window, final, block_slots, resamples, rng)
            beyond[name, policy] = drops(*own, slots[policy], final) - drops(*ref, slots[policy], final)  # (B, S)
            drop = _ci(beyond[name, policy], resamples, rng)
            rows.append({"variant": name, **row, "from_slot": (slots[policy] + 1) * int(block_slots) - 1,
                         **dict(zip(("drop_beyond_bps_hz", "drop_ci_low", "drop_ci_high"), drop)),
                         "n_cities": ref[1].shape[0], "n_seeds": ref[1].shape[1]})
    verdicts = []
    for prediction, (name, kind, statement) in PREDICTIONS.items():
        for learner in TESTED:
            values = beyond[name, learner] if kind == "below" else beyond[PREREGISTERED, learner] - beyond[name, learner]
            mean, low, high = _ci(values, resamples, rng)
            threshold = float(bound) if kind == "below" else 0.0
            side, bound_ = ("below", threshold) if kind == "below" else ("above", 0.0)
            word = verdict(holds_beyond(low, high, bound_, side), refuted_beyond(low, high, bound_, side))
            verdicts.append({"prediction": prediction, "policy": learner, "statement": statement.format(bound=bound),
                             "value_bps_hz": mean, "ci_low": low, "ci_high": high, "threshold_bps_hz": threshold,
                             "verdict": word, "n_cities": values.shape[0], "n_seeds": values.shape[1]})
    return (pd.DataFrame(rows, columns=list(MECHANISM_COLUMNS)),
            pd.DataFrame(verdicts, columns=list(PREDICTION_COLUMNS)))
