"""Convergence slots of the learners in every city, their bootstrap, and their censoring.

A city's convergence slot is a statistic of its seed-mean curve (config ``claims``; the rule is
:func:`uavmaneuver.analysis.stats.convergence_slot`): no per-seed value exists, so a city's own interval
comes from a bootstrap over its seeds, and the pooled interval of claims 1-3 from a bootstrap over
cities (the spread of the city values carries each city's seed noise), or, for a level of few
cities, the t interval of the city values.

A slot is *censored* when the curve has not stayed within the tolerance for a whole final window
before the horizon (slot > horizon - final window): the rule's target level is itself measured
on that window, so such a curve has not been seen to converge by the censoring slot
``horizon - final window`` (docs/preregistration.md, "Censored convergence"). The registered verdicts
keep the slot as it is; :func:`survival_table` and :func:`censoring_readings` report the
censoring-aware readings beside them.
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..names import LEARNERS
from .stats import bootstrap, convergence_slot, moving_average
from .verdicts import above, inside, outside, refuted_beyond, verdict

LEVEL = 0.95
#: Columns of :func:`survival_table`.
SURVIVAL_COLUMNS = ("policy", "n_cities", "censoring_slot", "censored_share", "km_median_slot",
                    "km_median_ci_low", "km_median_ci_high", "converged_by_band_share", "converged_by_censoring_share",
                    "restricted_mean_slot", "restricted_mean_ci_low", "restricted_mean_ci_high")
#: Columns of :func:`censoring_readings`.
READING_COLUMNS = ("claim_id", "reading", "value", "ci_low", "ci_high", "verdict", "censored_share", "censoring_slot",
                   "n_cities")


def blocks_of(slots, block_slots, key):
    """How many stored blocks make `slots` slots (the config key `key` must be a whole number of them)."""
    if slots % block_slots:
        raise ValueError(f"{key} ({slots} slots) must be a multiple of block_slots ({block_slots})")
    return slots // block_slots


def percentile_ci(samples, axis=0):
    """Percentile interval along `axis` (the resamples); exact order statistics, so that infinite
    resamples (a median not reached) give infinite bounds rather than NaN."""
    return np.percentile(samples, [50 * (1 - LEVEL), 50 * (1 + LEVEL)], axis=axis, method="inverted_cdf")


@dataclass
class Convergence:
    """The learners' convergence slots in every city.

    ``point`` (3, B) slots of :data:`~uavmaneuver.names.LEARNERS`; ``seed_boot`` (R, 3, B) their
    seed bootstrap (the same seeds for every design and city: paired); ``city_draws`` (R, B) the
    cities each pooled resample draws (shared by every convergence quantity); ``censoring_slot``
    and ``band`` in slots.
    """

    point: np.ndarray
    seed_boot: np.ndarray
    city_draws: np.ndarray
    censoring_slot: int
    band: tuple

    @property
    def censored(self):
        """(3, B) True where a learner's slot is censored."""
        return self.point > self.censoring_slot

    def pooled_boot(self, city_values):
        """Resampled means over cities (R,) of one value per city (B,)."""
        return np.asarray(city_values, float)[self.city_draws].mean(axis=-1)


def measure(summaries, block_slots, cfg, pooling):
    """:class:`Convergence` of the ensemble's learners.

    Each city's curve is its seed-mean moving average divided by the oracle's: this removes the
    level changes caused by the users' walk, so "converged" means "as close to the best possible
    as it gets".

    Parameters
    ----------
    summaries : dict with ``blocks__<policy>`` (B, S, blocks), bps/Hz, for the learners and the oracle
    block_slots : int
    cfg : dict with ``moving_average_slots``, ``final_window_slots``, ``convergence_tolerance``,
        ``rl_convergence_band_slots``, ``bootstrap_resamples``
    pooling : uavmaneuver.analysis.pooling.Pooling
    """
    window = blocks_of(cfg["moving_average_slots"], block_slots, "moving_average_slots")
    final = blocks_of(cfg["final_window_slots"], block_slots, "final_window_slots")
    stack = np.stack([summaries[f"blocks__{p}"] for p in LEARNERS + ("oracle",)])  # (P, B, S, blocks)
    stack = np.ascontiguousarray(np.moveaxis(stack, 2, 0), dtype=float)  # (S, P, B, blocks)
    n_seeds, _, n_cities, n_blocks = stack.shape

    def slots(weights):  # (S,) seed weights summing to 1 -> (3, B) convergence slots
        ma = moving_average(np.tensordot(weights, stack, axes=1), window)  # (P, B, blocks)
        return convergence_slot(ma[:-1] / ma[-1], cfg["convergence_tolerance"], final) * block_slots

    point = slots(np.full(n_seeds, 1 / n_seeds))
    resamples = int(cfg["bootstrap_resamples"])
    seed_boot = bootstrap(lambda s: slots(np.bincount(s, minlength=n_seeds) / n_seeds), n_seeds, resamples,
                          pooling.stream("convergence", "seeds"))
    city_draws = pooling.stream("convergence", "cities").integers(0, n_cities, (resamples, n_cities))
    censoring = (n_blocks - final) * block_slots
    return Convergence(point, seed_boot, city_draws, censoring, tuple(cfg["rl_convergence_band_slots"]))


def claim_effects(conv):
    """The three convergence claims' effects: {claim id: (pooled point, city values (B,), city
    seed-bootstrap (R, B), pooled bootstrap (R,), censored (B,))}."""
    point, boot, censored = conv.point, conv.seed_boot, conv.censored
    means = np.stack([conv.pooled_boot(p) for p in point])  # (3, R)
    return {
        "1": (point[0].mean(), point[0], boot[:, 0], means[0], censored[0]),
        "2": ((point[0].mean() - point[1:].mean(axis=1)).min(), (point[0] - point[1:]).min(axis=0),
              (boot[:, :1] - boot[:, 1:]).min(axis=1), (means[0] - means[1:]).min(axis=0), censored.any(axis=0)),
        "3": ((point[2] - point[1]).mean(), point[2] - point[1], boot[:, 2] - boot[:, 1], means[2] - means[1],
              censored[1] | censored[2]),
    }


def rule(claim_id, band):
    """(holds(low, high), refuted(low, high), direction(value)) of a convergence claim: claim 1 is
    a band, claims 2 and 3 say the difference is above 0."""
    if claim_id == "1":
        return (lambda lo, hi: inside(lo, hi, band), lambda lo, hi: outside(lo, hi, band),
                lambda v: inside(v, v, band))
    return (lambda lo, hi: above(lo), lambda lo, hi: refuted_beyond(lo, hi, 0.0), lambda v: above(v))


def km_median(slots, censored):
    """Kaplan-Meier median of convergence slots (last axis: cities) censored at one common slot:
    the ceil(B / 2)-th smallest uncensored slot, or inf when at least half are censored (not
    reached). With one censoring slot for every city, KM's estimate is the empirical one."""
    times = np.where(censored, np.inf, np.asarray(slots, float))
    k = -(-times.shape[-1] // 2) - 1
    return np.sort(times, axis=-1)[..., k]


def survival_table(conv):
    """Per learner: censored share, KM median slot with a city-bootstrap CI, the share converged
    by the band's upper end and by the censoring slot, and the restricted mean slot (mean of
    min(slot, censoring slot)) with its CI. Columns :data:`SURVIVAL_COLUMNS`."""
    rows = []
    for i, policy in enumerate(LEARNERS):
        slots, censored = conv.point[i], conv.censored[i]
        drawn = conv.city_draws
        med_low, med_high = percentile_ci(km_median(slots[drawn], censored[drawn]))
        restricted = np.minimum(slots, conv.censoring_slot)
        rm_low, rm_high = percentile_ci(conv.pooled_boot(restricted))
        rows.append((policy, len(slots), conv.censoring_slot, censored.mean(), km_median(slots, censored),
                     med_low, med_high, ((slots <= conv.band[1]) & ~censored).mean(), (~censored).mean(),
                     restricted.mean(), rm_low, rm_high))
    return pd.DataFrame(rows, columns=list(SURVIVAL_COLUMNS))


def censoring_readings(conv):
    """The censoring-aware readings of claims 1-3, beside their registered verdicts: claim 1 by
    rl's KM median (holds if its CI lies in the band), claims 2 and 3 by the paired difference of
    restricted mean slots (holds if its CI is above 0). Columns :data:`READING_COLUMNS`."""
    drawn, tau = conv.city_draws, conv.censoring_slot
    censored = conv.censored
    median = km_median(conv.point[0], censored[0])
    low, high = percentile_ci(km_median(conv.point[0][drawn], censored[0][drawn]))
    rows = [("1", "Kaplan-Meier median convergence slot of rl", median, low, high,
             verdict(inside(low, high, conv.band), outside(low, high, conv.band)), censored[0].mean())]
    restricted = np.minimum(conv.point, tau)  # (3, B)
    for cid, text, diff, cens in (
            ("2", "min over enhanced designs of the restricted mean slot of rl minus the design's",
             (restricted[0] - restricted[1:]), censored.any(axis=0)),
            ("3", "restricted mean slot of enhanced_los minus that of enhanced_plos", restricted[2:] - restricted[1:2],
             censored[1] | censored[2])):
        boot = np.stack([conv.pooled_boot(d) for d in diff]).min(axis=0)  # (R,)
        low, high = percentile_ci(boot)
        rows.append((cid, text, diff.mean(axis=1).min(), low, high,
                     verdict(above(low), refuted_beyond(low, high, 0.0)), cens.mean()))
    return pd.DataFrame([(*r, tau, conv.point.shape[1]) for r in rows], columns=list(READING_COLUMNS))
