"""Fairness metrics per design, their tables, and fairness claims F1-F3.

They read every user's rates that each run records (:mod:`~uavmaneuver.agents.per_user`).

The claims (docs/preregistration.md, "Fairness claims (ours, pre-registered)") are decided on the city
ensemble's summaries ``users__<run>`` (B, S, K), ``prefix__<run>`` (B, S, D) and
``symmetric__<run>`` (B, S, N / block): pooled with the nested (cities, then seeds) bootstrap CI,
and in every city with a t-based CI over its seeds for the share of cities holding.
"""

import numpy as np
import pandas as pd

from ..names import FAIR_COUNTERPART, FAIR_ORACLE, SUM_RATE_DESIGNS
from .ensemble_claims import COLUMNS, PAIR_COLUMNS, pair_label, share_columns
from .pooling import Pooling, decide_pairs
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


def fairness_claims(summaries, cfg, rng):
    """Fairness claims F1-F3 as rows of the claims table: :func:`fairness_claims_and_pairs`' first table."""
    return fairness_claims_and_pairs(summaries, cfg, rng)[0]


def _pooled_text(pooling):
    return (f"pooled: 95% CI by a two-stage bootstrap (cities, then seeds within each; {pooling.resamples} "
            "resamples); per city: t-based 95% CI over its seeds")


def fairness_row(claim_id, text, metric, definition, decided, pooling):
    """A fairness claim's row of the claims table from its :func:`~uavmaneuver.analysis.pooling.decide_pairs`
    result, with its ``pairs`` and per-``city`` verdicts for :func:`fairness_claims_and_pairs` to
    unfold; `metric` names the deciding pair through ``{}``."""
    label, mean, low, high = decided.pooled
    return {"claim_id": claim_id, "claim": text, "metric": metric.format(label),
            "definition": f"{definition}; {_pooled_text(pooling)}", "value": mean, "ci_low": low, "ci_high": high,
            "holds": decided.holds, "verdict": decided.verdict, "source": "ours", "kind": "finding", "holds_at": "",
            "censored_share": np.nan, "pairs": decided.pairs(), "city": decided.city}


def claim_f1(summaries, cfg, pooling):
    """F1: every sum-rate design leaves its worst user below ``fair_equal_share_below`` of an equal
    share (the design whose CI reaches highest decides)."""
    below = float(cfg["fair_equal_share_below"])
    values = [design_metrics(summaries, p)["equal_share_ratio"] for p in SUM_RATE_DESIGNS]
    keys = [("fairness", "equal_share_ratio", p) for p in SUM_RATE_DESIGNS]
    decided = decide_pairs(np.asarray(values), list(SUM_RATE_DESIGNS), keys, pooling, below, "below")
    return [fairness_row(
        "F1", f"The sum-rate designs leave their worst user below {below:g} of an equal share.",
        "worst user's share of an equal split, {}",
        "per seed, the worst user's average rate (max-min point) over the average sum rate / K; "
        f"holds if the CI's upper bound of every sum-rate design is below {below:g}", decided, pooling)]


def claim_f2(summaries, cfg, pooling):
    """F2: each fair learner raises the worst user's average rate over its sum-rate counterpart
    (both pairs above 0; the pair whose CI reaches lowest decides)."""
    pairs = list(FAIR_COUNTERPART.items())
    values = [design_metrics(summaries, f)["worst_user_rate"] - design_metrics(summaries, s)["worst_user_rate"]
              for f, s in pairs]
    keys = [("fairness gain", "worst_user_rate", f, s) for f, s in pairs]
    decided = decide_pairs(np.asarray(values), pairs, keys, pooling, 0.0, "above")
    return [fairness_row(
        "F2", "The fair learners raise the worst user's average rate over their sum-rate counterparts.",
        "paired gain in the worst user's average rate, {0[0]} - {0[1]}, bps/Hz",
        "per seed, difference of the worst user's average rates; holds if the lower CI bound of both pairs "
        "is above 0", decided, pooling)]


def claim_f3(summaries, cfg, pooling):
    """F3: fairness costs each fair learner less than ``fair_sum_rate_loss_below`` of its
    counterpart's sum rate (the pair whose CI reaches highest decides)."""
    below = float(cfg["fair_sum_rate_loss_below"])
    pairs = list(FAIR_COUNTERPART.items())
    values = [1 - design_metrics(summaries, f)["sum_rate"] / design_metrics(summaries, s)["sum_rate"]
              for f, s in pairs]
    keys = [("fairness loss", "sum_rate", f, s) for f, s in pairs]
    decided = decide_pairs(np.asarray(values), pairs, keys, pooling, below, "below")
    return [fairness_row(
        "F3", f"Fairness costs the fair learners less than {below:g} of their counterparts' sum rate.",
        "relative sum-rate loss, 1 - {0[0]} / {0[1]}",
        "per seed, 1 - average sum rate of the fair learner / that of its counterpart; holds if the CI's "
        f"upper bound of both pairs is below {below:g}", decided, pooling)]


#: Every fairness claim's function, under its id. They are not in
#: :data:`~uavmaneuver.analysis.ensemble_claims.CLAIMS`: they read the fair designs' per-user
#: summaries, which only the headline family runs (no multiverse specification nor regime-map
#: level has them), and :func:`append_fairness_claims` adds their rows after the numbered ones.
FAIRNESS_CLAIMS = {"F1": claim_f1, "F2": claim_f2, "F3": claim_f3}


def fairness_claims_and_pairs(summaries, cfg, rng):
    """Fairness claims F1-F3 as rows of the claims table (:data:`~uavmaneuver.analysis.ensemble_claims.COLUMNS`),
    and their pairs (:data:`~uavmaneuver.analysis.ensemble_claims.PAIR_COLUMNS`).

    Each is a claim over several designs or pairs (:data:`FAIRNESS_CLAIMS`), decided by the claims
    engine's one rule (:func:`uavmaneuver.analysis.pooling.decide_pairs`): F1 and F3 say the effect
    is below their threshold, F2 above 0; the deciding pair is the one whose CI reaches furthest
    to the wrong side.

    Parameters
    ----------
    summaries : dict of ndarray
        Merged headline city batches with the fair learners' runs (module docstring).
    cfg : dict
        The ``claims`` config section: ``fair_equal_share_below``, ``fair_sum_rate_loss_below``,
        ``bootstrap_resamples``.
    rng : numpy.random.Generator
        Parent of every quantity's stream (:func:`uavmaneuver.analysis.pooling.quantity_stream`): the
        claims table's, so that F1's interval is the fairness table's of the same design.

    Returns
    -------
    (claims, pairs): pandas.DataFrame with one row per claim, ``claim_id`` "F1", "F2", "F3",
    ``source`` "ours"; and one row per design or pair each is decided on
    """
    pooling = Pooling(rng, int(cfg["bootstrap_resamples"]))
    n_cities, n_seeds = summaries["prefix__rl"].shape[:2]
    rows = [r for claim in FAIRNESS_CLAIMS.values() for r in claim(summaries, cfg, pooling)]
    pairs = []
    for r in rows:
        pairs += [(r["claim_id"], pair_label(label), *rest) for label, *rest in r.pop("pairs")]
        r.update(share_columns(r.pop("city"), n_cities), n_seeds=n_seeds, n_cities=n_cities)
    return pd.DataFrame(rows, columns=list(COLUMNS)), pd.DataFrame(pairs, columns=list(PAIR_COLUMNS))


def append_fairness_claims(table, pairs, summaries, cfg, rng):
    """(claims, pairs) tables with :func:`fairness_claims_and_pairs` appended (ensembles without
    the fair learners' runs, e.g. older batches, get none)."""
    if not all(f"users__{p}" in summaries for p in SUM_RATE_DESIGNS + tuple(FAIR_COUNTERPART)):
        return table, pairs
    fair, fair_pairs = fairness_claims_and_pairs(summaries, cfg, rng)
    return pd.concat([table, fair], ignore_index=True), pd.concat([pairs, fair_pairs], ignore_index=True)
