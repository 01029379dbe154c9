"""Every design of the headline cities against every other: the statistics of
:mod:`.design_scores` with their stratified bootstrap intervals, and the tables they fill.

What is computed is registered in docs/preregistration.md (registration 6). A *run* is one (city,
seed); a design's run value is its average throughput over the horizon (bps/Hz, the last
``prefix__`` duration of the summaries); its *score* for a reference is the run value divided by
the reference's in the same run. The bootstrap is the claims' nested one: cities drawn with
replacement, then seeds within each drawn city (:func:`uavmaneuver.analysis.stats._nested_draws`,
the draws of every nested bootstrap), percentile 95% intervals, each quantity from the stream its
name keys (:func:`uavmaneuver.analysis.pooling.quantity_stream`).
"""

import numpy as np
import pandas as pd

from ..names import CITY_POLICIES, FAIR_POLICIES, SWEEP_PREFIX
from .design_scores import _finite, _pair, comparisons, iqm, performance_profile, probability_of_improvement
from .design_scores import trimmed_count
from .pooling import LEVEL, quantity_stream
from .stats import _nested_draws, nested_mean_ci_curve, percentile_ci

#: The designs every score is normalised by.
REFERENCES = ("heuristic", "oracle")
IQM_COLUMNS = ("design", "reference", "iqm", "ci_low", "ci_high", "n_cities", "n_seeds")
IMPROVEMENT_COLUMNS = ("design_x", "design_y", "p", "ci_low", "ci_high")
PROFILE_COLUMNS = ("design", "reference", "tau", "share", "ci_low", "ci_high", "n_cities", "n_seeds")


# --- the bootstrap ------------------------------------------------------------------------------


def _resamples(resamples):
    if int(resamples) != resamples or resamples < 1:
        raise ValueError(f"claims.bootstrap_resamples must be a positive integer, got {resamples}")
    return int(resamples)


def iqm_interval(scores, resamples, rng, confidence=LEVEL):
    """:func:`~.design_scores.iqm` of `scores` with its stratified bootstrap interval.

    Parameters
    ----------
    scores : array_like, shape (cities, seeds)
    resamples : int
    rng : numpy.random.Generator
        Source of the nested draws (a quantity's own stream).
    confidence : float

    Returns
    -------
    iqm, low, high : float
    """
    scores = _finite(scores, "iqm_interval")
    if scores.ndim != 2:
        raise ValueError(f"iqm_interval: scores must be shaped (cities, seeds), got {scores.shape}")
    n = scores.size
    cut, samples = trimmed_count(n), np.empty(_resamples(resamples))
    for start, cities, seeds in _nested_draws(rng, *scores.shape, len(samples)):
        drawn = np.sort(scores[cities[..., None], seeds].reshape(len(cities), n), axis=1)  # (r, cities * seeds)
        samples[start:start + len(cities)] = drawn[:, cut:n - cut].mean(axis=1)
    return (iqm(scores), *percentile_ci(samples, confidence))


def improvement_interval(x, y, resamples, rng, confidence=LEVEL):
    """:func:`~.design_scores.probability_of_improvement` with its stratified bootstrap interval.

    X and Y are resampled with the same (city, seed) indices: their runs share the city and the
    channel draws. A resample's P(X > Y) in a drawn city is ``w^T M w``, where M (S, S) is the
    city's :func:`~.design_scores.comparisons` and w (S,) how often each seed was drawn, over S;
    the resample's value is the mean of these over its drawn cities.

    Parameters
    ----------
    x, y : array_like, shape (cities, seeds)
    resamples, rng, confidence : as in :func:`iqm_interval`

    Returns
    -------
    p, low, high : float
    """
    x, y = _pair(x, y, "improvement_interval")
    wins = comparisons(x, y)  # (cities, seeds, seeds)
    n_cities, n_seeds = x.shape
    samples = np.empty(_resamples(resamples))
    for start, cities, seeds in _nested_draws(rng, n_cities, n_seeds, len(samples)):
        r = len(cities)
        slots = np.arange(r * n_cities).reshape(r, n_cities, 1) * n_seeds + seeds  # (r, cities, seeds)
        counts = np.bincount(slots.ravel(), minlength=r * n_cities * n_seeds).reshape(r, n_cities, n_seeds)
        quadratic = np.empty((r, n_cities))  # counts^T M counts of every drawn city
        for city in range(n_cities):
            drew = cities == city  # (r, cities)
            w = counts[drew].astype(float)  # (draws of this city, seeds)
            quadratic[drew] = np.einsum("ns,st,nt->n", w, wins[city], w)
        samples[start:start + r] = quadratic.mean(axis=1) / n_seeds ** 2
    return (probability_of_improvement(x, y), *percentile_ci(samples, confidence))


def profile_bands(scores, taus, resamples, rng, confidence=LEVEL):
    """:func:`~.design_scores.performance_profile` with pointwise stratified bootstrap bands.

    The share above tau is the mean of the runs' indicators ``score > tau``, so every tau's band
    is :func:`~uavmaneuver.analysis.stats.nested_mean_ci_curve` of those indicators: the same
    resamples at every tau.

    Parameters
    ----------
    scores : array_like, shape (cities, seeds)
    taus : array_like, shape (T,)
    resamples, rng, confidence : as in :func:`iqm_interval`

    Returns
    -------
    share, low, high : ndarray, shape (T,)
    """
    scores, taus = _finite(scores, "profile_bands"), np.asarray(taus, dtype=float)
    above = (scores[..., None] > taus).astype(float)  # (cities, seeds, T)
    _, low, high = nested_mean_ci_curve(above, confidence, _resamples(resamples), rng)
    return performance_profile(scores, taus), low, high


# --- the headline cities' designs ---------------------------------------------------------------


def designs(summaries):
    """The designs of an ensemble's summaries in registry order: the registry's designs, the fair
    designs, then the plug-ins in the summaries' order; not the learning-sweep variants."""
    present = [str(p) for p in summaries["policies"]]
    known = [p for p in CITY_POLICIES + FAIR_POLICIES if p in present]
    return known + [p for p in present if p not in known and not p.startswith(SWEEP_PREFIX)]


def run_values(summaries):
    """{design: (cities, seeds) average throughput over the horizon, bps/Hz}, in :func:`designs`' order:
    the last ``prefix__`` duration, which must be the horizon (as the claims require)."""
    durations, horizon = summaries["durations"], summaries["blocks__rl"].shape[-1] * int(summaries["block_slots"])
    if int(durations[-1]) != horizon:
        raise ValueError(f"figures.durations {[int(n) for n in durations]}: the last must be the horizon "
                         f"({horizon} slots), whose average throughput every design is scored by")
    return {d: np.asarray(summaries[f"prefix__{d}"][..., -1], dtype=float) for d in designs(summaries)}


def scores(values, reference):
    """{design: (cities, seeds) run value / the reference's run value in the same run}."""
    if reference not in values:
        raise ValueError(f"reference {reference!r} is not a design of the summaries: {', '.join(values)}")
    base = values[reference]
    if not (base > 0).all():
        raise ValueError(f"{reference}: a run of zero or negative throughput cannot normalise a score")
    return {d: v / base for d, v in values.items()}


def interquartile_mean_table(summaries, resamples, rng, references=REFERENCES):
    """Every design's IQM score against each reference, with its interval (:data:`IQM_COLUMNS`),
    reference by reference, designs in registry order; `rng` is the parent of every quantity's stream."""
    values = run_values(summaries)
    n_cities, n_seeds = next(iter(values.values())).shape
    rows = [(design, ref, *iqm_interval(s, resamples, quantity_stream(rng, "interquartile mean", design, ref)),
             n_cities, n_seeds)
            for ref in references for design, s in scores(values, ref).items()]
    return pd.DataFrame(rows, columns=list(IQM_COLUMNS))


def probability_of_improvement_table(summaries, resamples, rng):
    """P(X > Y) with its interval for every ordered pair of distinct designs (:data:`IMPROVEMENT_COLUMNS`).

    Each unordered pair is resampled once, from the stream of the pair in registry order, and
    its reverse row is 1 - P with the interval mirrored, so P(Y > X) = 1 - P(X > Y) in every digit.
    """
    values = run_values(summaries)
    order = list(values)
    pooled = {}
    for i, x in enumerate(order):
        for y in order[i + 1:]:
            p, low, high = improvement_interval(values[x], values[y], resamples,
                                                quantity_stream(rng, "probability of improvement", x, y))
            pooled[x, y], pooled[y, x] = (p, low, high), (1 - p, 1 - high, 1 - low)
    rows = [(x, y, *pooled[x, y]) for x in order for y in order if x != y]
    return pd.DataFrame(rows, columns=list(IMPROVEMENT_COLUMNS))


def performance_profile_table(summaries, resamples, rng, points, references=REFERENCES):
    """Every design's performance profile against each reference, with pointwise bands
    (:data:`PROFILE_COLUMNS`): `points` values of tau evenly spaced from the smallest to the
    largest score of any design for that reference."""
    if int(points) != points or points < 2:
        raise ValueError(f"figures.profile_points must be an integer of at least 2, got {points}")
    values = run_values(summaries)
    n_cities, n_seeds = next(iter(values.values())).shape
    parts = []
    for ref in references:
        normalised = scores(values, ref)
        every = np.concatenate([s.ravel() for s in normalised.values()])
        taus = np.linspace(every.min(), every.max(), int(points))
        for design, s in normalised.items():
            share, low, high = profile_bands(s, taus, resamples, quantity_stream(rng, "performance profile", design,
                                                                                 ref))
            parts.append(pd.DataFrame({"design": design, "reference": ref, "tau": taus, "share": share,
                                       "ci_low": low, "ci_high": high, "n_cities": n_cities, "n_seeds": n_seeds}))
    return pd.concat(parts, ignore_index=True)[list(PROFILE_COLUMNS)]
