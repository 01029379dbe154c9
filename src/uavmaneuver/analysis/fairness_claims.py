"""Our fairness claims F1-F3 on every user's rate, one function each (:data:`FAIRNESS_CLAIMS`).

The claims (docs/preregistration.md, "Fairness claims (ours, pre-registered)") are decided on the city
ensemble's summaries ``users__<run>`` (B, S, K), ``prefix__<run>`` (B, S, D) and
``symmetric__<run>`` (B, S, N / block) through :func:`~uavmaneuver.analysis.fairness.design_metrics`:
pooled with the nested (cities, then seeds) bootstrap CI, and in every city with a t-based CI over
its seeds for the share of cities holding. A module of their own so that the fairness tables' jobs
do not track the claims engine.
"""

import numpy as np
import pandas as pd

from ..names import FAIR_COUNTERPART, SUM_RATE_DESIGNS
from .ensemble_claims import COLUMNS, PAIR_COLUMNS, pair_label, share_columns
from .fairness import design_metrics
from .pooling import Pooling, decide_pairs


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
