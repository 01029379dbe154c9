"""Fairness metrics per design, their tables, and fairness claims F1-F3.

They read every user's rates that each run records (:mod:`~uavmaneuver.per_user`).

The claims (config/README.md, "Fairness claims (ours, pre-registered)") are decided on the city
ensemble's summaries ``users__<run>`` (B, S, K), ``prefix__<run>`` (B, S, D) and
``symmetric__<run>`` (B, S, N / block): pooled with the nested (cities, then seeds) bootstrap CI,
and in every city with a t-based CI over its seeds for the share of cities holding.
"""

import numpy as np
import pandas as pd

from .names import FAIR_COUNTERPART, FAIR_ORACLE, SUM_RATE_DESIGNS
from .stats import jain_index, mean_ci, nested_mean_ci, share_ci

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
    """Tidy rows (:data:`TABLE_COLUMNS`) from {policy: (metrics, users, users_sic)}, `ci(values)`
    giving (mean, low, high) over the seed axes."""
    rows = []

    def add(policy, metric, values, user=-1):
        rows.append((policy, metric, user, *ci(values), UNITS.get(metric, "bps/Hz"), n_cities, n_seeds))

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
                add(policy, metric, designs[ref][0][objective] - values[objective])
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
    return _table(designs, lambda v: nested_mean_ci(v, LEVEL, resamples, rng), n_cities, n_seeds)


def illustrative_table(runs):
    """:func:`fairness_table` for the runs of one scenario (the illustrative city), with t-based
    95% CIs over seeds; `runs` maps policy -> run dict with ``rate``, ``user_rate``,
    ``user_rate_sic`` and ``symmetric_rate`` (:func:`~uavmaneuver.artifacts.load_runs`)."""
    designs = {p: (metrics(r["user_rate"], r["rate"].mean(axis=1, dtype=np.float64),
                           r["symmetric_rate"].mean(axis=1, dtype=np.float64)), r["user_rate"], r["user_rate_sic"])
               for p, r in runs.items()}
    n_seeds = len(next(iter(runs.values()))["rate"])
    return _table(designs, lambda v: mean_ci(v, axis=0, level=LEVEL)[:3], 1, n_seeds)


def _decide(values, labels, threshold, above, resamples, rng):
    """A claim over several designs or pairs, each (B, S) in `values`: it holds pooled if every
    nested CI lies beyond `threshold` (above it, or below with ``above=False``), and in a city if
    every t CI over its seeds does. Returns the deciding label's (label, mean, low, high), the
    pooled verdict and the per-city verdicts (B,)."""
    pooled = [nested_mean_ci(v, LEVEL, resamples, rng) for v in values]
    bounds = [p[1] if above else p[2] for p in pooled]
    worst = int(np.argmin(bounds) if above else np.argmax(bounds))
    city_bounds = np.array([mean_ci(v, axis=1, level=LEVEL)[1 if above else 2] for v in values])  # (P, B)
    beyond = (city_bounds > threshold) if above else (city_bounds < threshold)
    holds = all(b > threshold for b in bounds) if above else all(b < threshold for b in bounds)
    return (labels[worst], *pooled[worst]), holds, beyond.all(axis=0)


def fairness_claims(summaries, cfg, rng):
    """Fairness claims F1-F3 as rows of the claims table (:data:`~uavmaneuver.ensemble_claims.COLUMNS`).

    Parameters
    ----------
    summaries : dict of ndarray
        Merged headline city batches with the fair learners' runs (module docstring).
    cfg : dict
        The ``claims`` config section: ``fair_equal_share_below``, ``fair_sum_rate_loss_below``,
        ``bootstrap_resamples``.
    rng : numpy.random.Generator
        Source of every bootstrap (its own stream: the paper's rows keep theirs).

    Returns
    -------
    pandas.DataFrame with one row per claim, ``claim_id`` "F1", "F2", "F3", ``source`` "ours"
    """
    from .ensemble_claims import COLUMNS

    resamples = int(cfg["bootstrap_resamples"])
    measured = {p: design_metrics(summaries, p) for p in SUM_RATE_DESIGNS + tuple(FAIR_COUNTERPART)}
    n_cities, n_seeds = measured["rl"]["sum_rate"].shape
    pairs = list(FAIR_COUNTERPART.items())
    share_below, loss_below = float(cfg["fair_equal_share_below"]), float(cfg["fair_sum_rate_loss_below"])
    ci = (f"pooled: 95% CI by a two-stage bootstrap (cities, then seeds within each; {resamples} resamples); "
          "per city: t-based 95% CI over its seeds")
    claims = [
        ("F1", f"The sum-rate designs leave their worst user below {share_below:g} of an equal share.",
         "worst user's share of an equal split, {}",
         "per seed, the worst user's average rate (max-min point) over the average sum rate / K; "
         f"holds if the CI's upper bound of every sum-rate design is below {share_below:g}",
         [measured[p]["equal_share_ratio"] for p in SUM_RATE_DESIGNS], list(SUM_RATE_DESIGNS), share_below, False),
        ("F2", "The fair learners raise the worst user's average rate over their sum-rate counterparts.",
         "paired gain in the worst user's average rate, {0[0]} - {0[1]}, bps/Hz",
         "per seed, difference of the worst user's average rates; holds if the lower CI bound of both pairs "
         "is above 0", [measured[f]["worst_user_rate"] - measured[s]["worst_user_rate"] for f, s in pairs], pairs,
         0.0, True),
        ("F3", f"Fairness costs the fair learners less than {loss_below:g} of their counterparts' sum rate.",
         "relative sum-rate loss, 1 - {0[0]} / {0[1]}",
         "per seed, 1 - average sum rate of the fair learner / that of its counterpart; holds if the CI's "
         f"upper bound of both pairs is below {loss_below:g}",
         [1 - measured[f]["sum_rate"] / measured[s]["sum_rate"] for f, s in pairs], pairs, loss_below, False),
    ]
    rows = []
    for cid, text, metric, definition, values, labels, threshold, above in claims:
        (label, mean, low, high), holds, city = _decide(values, labels, threshold, above, resamples, rng)
        share, s_low, s_high = share_ci(int(city.sum()), n_cities, LEVEL)
        rows.append({"claim_id": cid, "claim": text, "metric": metric.format(label),
                     "definition": f"{definition}; {ci}", "value": mean, "ci_low": low, "ci_high": high,
                     "n_seeds": n_seeds, "holds": bool(holds), "source": "ours", "n_cities": n_cities,
                     "share_of_cities_holding": share, "share_ci_low": s_low, "share_ci_high": s_high,
                     "holds_at": ""})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def append_fairness_claims(table, summaries, cfg, rng):
    """The claims table `table` with :func:`fairness_claims` appended (ensembles without the fair
    learners' runs, e.g. older batches, get none)."""
    if not all(f"users__{p}" in summaries for p in SUM_RATE_DESIGNS + tuple(FAIR_COUNTERPART)):
        return table
    return pd.concat([table, fairness_claims(summaries, cfg, rng)], ignore_index=True)
