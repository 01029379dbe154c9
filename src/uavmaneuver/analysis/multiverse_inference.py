"""Inference over the joint multiverse, per claim, as pre-registered (docs/preregistration.md,
"Across the joint multiverse, per claim"): how many joint specifications hold a claim by the t
rule over their cities, against that count under a null forced on the data (the joint null test:
``joint_holding_t``, ``joint_null_p``), and how much of the claim's effect across the joint sample
each choice explains (the decision sensitivity: ``variance_share``).

The joint specifications share their cities and seeds, so a city's effects under every
specification are drawn together: the null resamples cities jointly across specifications, which
keeps their correlation. Cities, not (city, seed) runs, are the unit. Analysis only: the inputs
are the claims jobs' per-city effects (:mod:`uavmaneuver.analysis.multiverse_cities`) and
``specifications.csv``. Kept apart from :mod:`uavmaneuver.analysis.multiverse`, which the
simulation jobs import.
"""

import numpy as np
import pandas as pd

from ..core.keypaths import same_reading
from ..core.progress import log
from ..core.streams import stream
from .claims import PARTS, rule_of, sort_key
from .stats import mean_ci

LEVEL = 0.95
#: The null test's significance level: the report's wording below it and at or above it.
ALPHA = 0.05
#: Columns the null test adds to ``robustness.csv``, after its own.
INFERENCE_COLUMNS = ("joint_holding_t", "joint_null_p")
SENSITIVITY_COLUMNS = ("claim_id", "choice", "variance_share")
#: The ``choice`` of the share no main effect explains (interactions and noise): 1 - R-squared.
RESIDUAL = "residual"


def t_holds(values, rule):
    """Whether the t interval over cities (the last axis) lies where `rule` says.

    Parameters
    ----------
    values : ndarray, shape (..., C)
        One effect per city (in the claim's unit), any leading axes (specifications, draws).
    rule : :class:`~uavmaneuver.analysis.claims.Rule`

    Returns
    -------
    ndarray of bool, shape ``values.shape[:-1]``
        The 95% t interval (C - 1 degrees of freedom) wholly beyond the threshold on the rule's
        side, or wholly inside its band; False where an effect is NaN (or C is 1).
    """
    _, low, high, _ = mean_ci(values, axis=-1, level=LEVEL)
    return rule.holds(low, high)


def null_shift(values, rule):
    """`values` (S, C) with each specification's row shifted by one constant so that its mean
    over cities sits on the rule's threshold, or on its band's edge nearer to that row's mean."""
    values = np.asarray(values, float)
    mean = values.mean(axis=-1, keepdims=True)
    if rule.band is None:
        target = np.full_like(mean, rule.threshold)
    else:
        low, high = rule.band
        target = np.where(np.abs(mean - low) <= np.abs(mean - high), low, high)
    return values - mean + target


def joint_null_test(effects, rules, resamples, rng):
    """(joint_holding_t, joint_null_p, null counts) of one claim over the joint specifications.

    Parameters
    ----------
    effects : dict part id -> ndarray (S, C)
        Each part's city effects per specification (one entry, the claim itself, for a claim that
        is no conjunction), specifications and cities in one order for every part.
    rules : dict part id -> Rule
    resamples : int
        Draws of cities with replacement (``claims.bootstrap_resamples``).
    rng : numpy.random.Generator
        The claim's own stream; each draw is one set of C city indices for every specification
        and every part.

    Returns
    -------
    holding : int
        Specifications in which every part holds by :func:`t_holds`, in the data.
    p : float
        (1 + draws with at least `holding` specifications holding under the null) / (1 + draws):
        one-sided, unadjusted for the number of claims.
    counts : ndarray of int, shape (resamples,)
        Specifications holding in each draw under the null.
    """
    n_cities = {np.shape(v)[1] for v in effects.values()}
    if len(n_cities) != 1:
        raise ValueError(f"joint null test: the parts have different numbers of cities {sorted(n_cities)}")
    n = n_cities.pop()
    draws = rng.integers(0, n, size=(int(resamples), n))
    holding, null = True, True
    for part, values in effects.items():
        holding = holding & t_holds(np.asarray(values, float), rules[part])  # (S,)
        null = null & t_holds(null_shift(values, rules[part])[:, draws], rules[part])  # (S, resamples)
    observed = int(np.sum(holding))
    counts = np.sum(null, axis=0)
    return observed, (1 + int(np.sum(counts >= observed))) / (1 + int(resamples)), counts


def _effects(cities, claim_id):
    """(specifications, cities) effects of one claim row, specifications by spec_id, cities by index."""
    rows = cities[cities.claim_id == claim_id]
    table = rows.pivot(index="spec_id", columns="city", values="effect").sort_index().sort_index(axis=1)
    if table.size != len(rows):  # a (specification, city) without its effect
        raise ValueError(f"claim {claim_id}: the joint city effects are not one per (specification, city)")
    return table


def null_test_table(cities, claims_cfg, root_seed, claim_ids):
    """``joint_holding_t`` and ``joint_null_p`` of every claim in `claim_ids`.

    Parameters
    ----------
    cities : DataFrame
        The joint design's city effects (columns ``spec_id, claim_id, city, effect``).
    claims_cfg : dict
        The ``claims`` config section: each row's rule (:func:`~uavmaneuver.analysis.claims.rule_of`)
        and ``bootstrap_resamples``.
    root_seed : int
        Each claim's draws come from the stream ``(root_seed, "multiverse", "joint null test", claim)``.
    claim_ids : sequence of str

    Returns
    -------
    DataFrame
        ``claim_id`` and :data:`INFERENCE_COLUMNS`, NaN for a claim without joint effects.
    """
    cities = cities.assign(claim_id=cities.claim_id.astype(str))
    present, rows = set(cities.claim_id), []
    for claim in map(str, claim_ids):
        parts = PARTS.get(claim, (claim,))
        if not set(parts) <= present:
            rows.append({"claim_id": claim, "joint_holding_t": np.nan, "joint_null_p": np.nan})
            continue
        tables = {p: _effects(cities, p) for p in parts}
        specs = next(iter(tables.values())).index
        if any(not t.index.equals(specs) for t in tables.values()):
            raise ValueError(f"claim {claim}: its parts {parts} have joint effects of different specifications")
        holding, p, _ = joint_null_test({k: t.to_numpy() for k, t in tables.items()},
                                        {k: rule_of(k, claims_cfg) for k in parts},
                                        int(claims_cfg["bootstrap_resamples"]),
                                        stream(root_seed, "multiverse", "joint null test", claim))
        rows.append({"claim_id": claim, "joint_holding_t": holding, "joint_null_p": p})
    return pd.DataFrame(rows, columns=["claim_id", *INFERENCE_COLUMNS]).astype({"joint_holding_t": "Int64"})


def with_null_test(robustness, cities, claims_cfg, root_seed):
    """`robustness` (:func:`~uavmaneuver.analysis.multiverse.robustness_table`) with the joint null
    test's :data:`INFERENCE_COLUMNS` after its own, from the city effects of the claims jobs
    (their joint design's rows; arguments as :func:`null_test_table`)."""
    joint = cities[cities.design == "joint"]
    tested = null_test_table(joint, claims_cfg, root_seed, robustness.claim_id.astype(str))
    return pd.concat([robustness.reset_index(drop=True), tested.drop(columns="claim_id")], axis=1)


def null_wording(p):
    """The registered wording of a claim's joint null test from its ``joint_null_p``."""
    if p is None or (isinstance(p, float) and np.isnan(p)):
        return "not tested (no joint readings)"
    return f"{'more' if p < ALPHA else 'no more'} joint readings hold than if it had no effect"


def variance_shares(y, codes):
    """Each choice's share of the variance of `y`: the drop in R-squared when its indicators leave
    the least-squares fit of `y` on every choice's categorical main effects.

    Parameters
    ----------
    y : ndarray, shape (S,)
        One value per specification.
    codes : dict choice -> ndarray of int, shape (S,)
        The index of each specification's reading of each choice (0 the first reading).

    Returns
    -------
    dict choice -> float, and :data:`RESIDUAL` -> 1 - R-squared of the full fit
        All NaN when `y` does not vary. A share is never below 0 (it can only be by rounding).
    """
    y = np.asarray(y, float)
    sst = float(np.sum((y - y.mean()) ** 2))
    if not sst > 0:
        return {**{c: np.nan for c in codes}, RESIDUAL: np.nan}
    blocks = {c: (np.asarray(k)[:, None] == np.unique(k)[np.unique(k) != 0][None, :]).astype(float)
              for c, k in codes.items()}  # one indicator per reading present but the first

    def ssr(without=None):
        x = np.hstack([np.ones((len(y), 1)), *(b for c, b in blocks.items() if c != without)])
        return float(np.sum((y - x @ np.linalg.lstsq(x, y, rcond=None)[0]) ** 2))

    full = ssr()
    return {**{c: max(0.0, (ssr(c) - full) / sst) for c in codes}, RESIDUAL: full / sst}


def reading_codes(specs, choices):
    """{choice: (S,) index of each specification's reading among the choice's readings}, for the
    rows of `specs` (one per specification, a column per choice)."""
    codes = {}
    for path, readings in choices.readings.items():
        found = [[i for i, r in enumerate(readings) if same_reading(v, r)] for v in specs[path]]
        missing = sorted({str(v) for v, f in zip(specs[path], found) if not f})
        if missing:
            raise ValueError(f"multiverse.{path}: specifications.csv has readings {missing} not among {list(readings)}")
        codes[path] = np.array([f[0] for f in found])
    return codes


def decision_sensitivity(specifications, choices):
    """Per claim, each choice's ``variance_share`` of the claim's pooled effect (``value``) across
    the joint specifications, and the :data:`RESIDUAL` share. Columns :data:`SENSITIVITY_COLUMNS`,
    claims in table order, choices in config order (simulation, then analysis-only)."""
    t = specifications.assign(claim_id=specifications.claim_id.astype(str))
    joint = t[t.design == "joint"]
    specs = joint.drop_duplicates("spec_id").set_index("spec_id").sort_index()
    codes = reading_codes(specs, choices)
    rows = []
    for claim in sorted(joint.claim_id.unique(), key=sort_key):
        y = joint[joint.claim_id == claim].set_index("spec_id")["value"].reindex(specs.index).to_numpy(float)
        keep = np.isfinite(y)
        if not keep.all():
            log.info("decision sensitivity, claim %s: %d joint specifications without a value left out", claim,
                     int((~keep).sum()))
        shares = variance_shares(y[keep], {c: k[keep] for c, k in codes.items()})
        if np.isnan(shares[RESIDUAL]):
            log.info("decision sensitivity, claim %s: its effect does not vary across the joint specifications; "
                     "no share is defined (NaN)", claim)
        rows += [{"claim_id": claim, "choice": c, "variance_share": v} for c, v in shares.items()]
    return pd.DataFrame(rows, columns=list(SENSITIVITY_COLUMNS))
