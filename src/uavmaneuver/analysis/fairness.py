"""Fairness metrics per design and their tables (the fairness claims F1-F3 are
:mod:`~uavmaneuver.analysis.fairness_claims`'s).

They read every user's rates that each run records (:mod:`~uavmaneuver.agents.per_user`).
"""

import numpy as np
import pandas as pd

from ..names import FAIR_ORACLE
from .pooling import Pooling
from .stats import jain_index, mean_ci

LEVEL = 0.95
#: Columns of :func:`fairness_table`.
TABLE_COLUMNS = ("policy", "metric", "user", "value", "ci_low", "ci_high", "unit", "n_cities", "n_seeds")


def metrics(users, total, symmetric):
    """Fairness metrics of one design, per seed (any leading axes, e.g. (B, S) or (S,)): average
    sum rate, worst user's average rate, its share of an equal split, Jain's index of the users'
    averages, average symmetric rate (bps/Hz except the two ratios).

    users : (..., K) every user's average rate; total : (...) average sum rate; symmetric : (...)
    """
    worst = users.min(axis=-1)
    return {"sum_rate": total, "worst_user_rate": worst, "equal_share_ratio": worst / (total / users.shape[-1]),
            "jain_index": jain_index(users), "symmetric_rate": symmetric}


def design_metrics(summaries, policy):
    """:func:`metrics` per (city, seed) of one design from the ensemble summaries, each (B, S); the
    sum rate is the horizon average of the recorded rate."""
    return metrics(summaries[f"users__{policy}"], summaries[f"prefix__{policy}"][..., -1],
                   summaries[f"symmetric__{policy}"].mean(axis=-1))


UNITS = {"equal_share_ratio": "ratio", "jain_index": "index"}


def _table(designs, ci, n_cities, n_seeds):
    """Tidy rows (:data:`TABLE_COLUMNS`) from {policy: (metrics, users, users_sic)}, `ci(values,
    *key)` giving (mean, low, high) over the seed axes of the quantity named `key` (the sum-rate
    regret is the claims table's gain of the oracle over the design over the horizon)."""
    rows = []

    def add(policy, metric, values, user=-1, key=None):
        key = key or ("fairness", metric, policy) + ((user,) if user >= 0 else ())
        rows.append((policy, metric, user, *ci(values, *key), UNITS.get(metric, "bps/Hz"), n_cities, n_seeds))

    for policy, (values, users, users_sic) in designs.items():
        for metric, v in values.items():
            add(policy, metric, v)
        for metric, per_user in (("user_rate", users), ("user_rate_sic", users_sic)):
            for k in range(per_user.shape[-1]):
                add(policy, metric, per_user[..., k], k)
        rows.append((policy, "p5_user_rate", -1, float(np.percentile(users, 5)), np.nan, np.nan, "bps/Hz",
                     n_cities, n_seeds))
        for ref, metric, objective in (("oracle", "regret_sum_rate", "sum_rate"),
                                       (FAIR_ORACLE, "regret_symmetric_rate", "symmetric_rate")):
            if ref != policy and ref in designs:
                key = ("gain", ref, policy, "horizon") if objective == "sum_rate" else None
                add(policy, metric, designs[ref][0][objective] - values[objective], key=key)
    return pd.DataFrame(rows, columns=list(TABLE_COLUMNS))


def fairness_table(summaries, policies, resamples, rng):
    """Tidy fairness metrics per design over a city ensemble, with nested 95% CIs.

    Parameters
    ----------
    summaries : dict of ndarray
        Merged city batches (module docstring).
    policies : sequence of str
        Designs to tabulate; each needs ``users__``, ``prefix__`` and ``symmetric__`` summaries.
    resamples : int
    rng : numpy.random.Generator
        Parent of every quantity's stream: the claims table's, so that a quantity both show (the
        worst user's share of F1, the sum-rate regret) has one interval.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`TABLE_COLUMNS`: per design the :func:`metrics`, each user's average rate
        at the max-min point and under strongest-first SIC (``user`` 0..K-1), the 5th percentile
        of the users' averages over users, cities and seeds (no CI), and the regrets against the
        oracle (sum rate) and the fair oracle (symmetric rate) when present.
    """
    designs = {p: (design_metrics(summaries, p), summaries[f"users__{p}"], summaries[f"users_sic__{p}"])
               for p in policies}
    n_cities, n_seeds = summaries[f"users__{policies[0]}"].shape[:2]
    return _table(designs, Pooling(rng, int(resamples)).interval, n_cities, n_seeds)


def illustrative_table(runs):
    """:func:`fairness_table` for the runs of one scenario (the illustrative city), with t-based
    95% CIs over seeds; `runs` maps policy -> run dict with ``rate``, ``user_rate``,
    ``user_rate_sic`` and ``symmetric_rate`` (:func:`~uavmaneuver.core.artifacts.load_runs`)."""
    designs = {p: (metrics(r["user_rate"], r["rate"].mean(axis=1, dtype=np.float64),
                           r["symmetric_rate"].mean(axis=1, dtype=np.float64)), r["user_rate"], r["user_rate_sic"])
               for p, r in runs.items()}
    n_seeds = len(next(iter(runs.values()))["rate"])
    return _table(designs, lambda v, *key: mean_ci(v, axis=0, level=LEVEL)[:3], 1, n_seeds)
