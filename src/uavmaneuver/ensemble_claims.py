"""The paper's claims, decided by one engine: a pooled verdict, the share of cities holding, and
each conjunctive claim part by part.

The city is the unit of uncertainty. Seeds of one city share its buildings, so a pooled CI
resamples cities first (:func:`stats.nested_mean_ci`); treating all cities x seeds as one sample
would make it far too narrow when cities differ. Each claim is also decided in every city on that
city's seeds alone, and the share of cities in which it holds gets a Wilson interval: a pooled
effect can hold while many cities disagree. One city is an ensemble too: the illustrative city's
table is this engine on its per-slot runs (:func:`evaluate_city_claims`), and there every pooled
CI is a bootstrap over the city's seeds.

The input is one summary per ensemble, a dict of arrays over B cities and S seeds:
``prefix__<policy>`` (B, S, D) mean throughput over the first N slots for N in `durations`
(bps/Hz; the last N is the horizon), ``blocks__<policy>`` (B, S, N / block) mean rate per block of
`block_slots` slots, ``majority__<policy>`` (B, S, N / block) share of a block's slots with a
majority of users in LoS, for the policies of :data:`POLICIES` and the learning-sweep variants
``sweep.<set>`` of ``enhanced_plos``; per city ``cities``, ``los_share``,
``heuristic_no_los_share`` and ``built_share`` (B,); and ``seeds`` (S,). Convergence is measured
at block resolution: a moving average over W slots is the mean of W / block blocks.

Every verdict rule is one small function below (:func:`above`, :func:`inside`, :func:`deciding`,
:func:`shrink`, :func:`from_convergence`), so that each can be tested against known answers.
"""

import numpy as np
import pandas as pd

from .claims import PARTS, TEXT, describe, source as claim_source, unit
from .names import CITY_POLICIES as POLICIES, ENHANCED, FITTED_LEARNER as FITTED, LEARNERS, PAPER_LEARNING_SET
from .names import FAIR_POLICIES, SWEEP_PREFIX
from .progress import log
from .stats import bootstrap, convergence_slot, mean_ci, moving_average, nested_mean_ci, share_ci

__all__ = ["COLUMNS", "CITY_COLUMNS", "ONE_CITY_COLUMNS", "above", "city_effects_table", "city_summaries",
           "deciding", "evaluate_city_claims", "evaluate_ensemble_claims", "from_convergence", "inside",
           "regime_map_table", "shrink", "unit"]

CITY_PROPERTIES = ("los_share", "heuristic_no_los_share", "built_share")
COLUMNS = ("claim_id", "claim", "metric", "definition", "value", "ci_low", "ci_high", "n_seeds", "holds", "source",
           "n_cities", "share_of_cities_holding", "share_ci_low", "share_ci_high", "holds_at")
#: The one-city table: no share of cities (its one city's verdict is the row's own).
ONE_CITY_COLUMNS = tuple(c for c in COLUMNS if c != "n_cities" and not c.startswith("share_"))
CITY_COLUMNS = ("city", "claim_id", "source", "metric", "effect", "ci_low", "ci_high", "holds", "unit", "n_seeds",
                *CITY_PROPERTIES)
LEVEL = 0.95
#: The paper's thesis, measured where it should matter most: an expert fitted to the city.
THESIS = {p: (f"Beyond the paper: the expert fitted to each city beats the {name} expert in average throughput.",
              f"paired gain {FITTED} - {p} over the horizon, bps/Hz",
              "per seed, difference of average throughputs over the whole horizon", "holds if above 0")
          for p, name in (("enhanced_plos", "paper's probabilistic-LoS"), ("enhanced_los", "pure-LoS"))}


# -- the verdict rules --------------------------------------------------------------------------------


def above(low, threshold=0.0):
    """A claim "effect > threshold" holds when its CI's lower bound is strictly above the threshold."""
    return low > threshold


def inside(low, high, band):
    """A claim stated as a band ("about 4,000 slots") holds when the whole CI lies inside it."""
    lo, hi = band
    return (lo <= low) & (high <= hi)


def deciding(mean, low, axis=0):
    """Which of several pairs that must all hold decides the verdict: the one whose CI reaches
    lowest (the lowest lower bound), not the one with the lowest mean.

    Parameters
    ----------
    mean, low : ndarray, shape (P, ...)
        Each pair's mean and CI lower bound along `axis`.

    Returns
    -------
    int or ndarray of int: the index of the deciding pair (the first of ties)
    """
    return np.argmin(np.asarray(low), axis=axis)


def shrink(gain, short, long_):
    """How much larger a gain is at the shortest duration than at the longest (claim 6b's
    "most for short durations"): positive when the gain shrinks with duration.

    Parameters
    ----------
    gain : ndarray, shape (..., D)
        Paired gain at each duration, bps/Hz.
    short, long_ : int
        Indices of the shortest and the longest duration along the last axis.
    """
    return gain[..., short] - gain[..., long_]


def from_convergence(n_blocks, start):
    """Blocks counted as post-convergence (claim 4): from the block holding the convergence slot on,
    that block included.

    Parameters
    ----------
    n_blocks : int
    start : ndarray of int, any shape
        Block of each convergence slot.

    Returns
    -------
    ndarray of bool, shape ``start.shape + (n_blocks,)``
    """
    return np.arange(n_blocks) >= np.asarray(start)[..., None]


# -- deciding a claim over candidate pairs ----------------------------------------------------------


def _ci(samples):
    """Percentile CI along the first axis (the resamples)."""
    return np.percentile(samples, [50 * (1 - LEVEL), 50 * (1 + LEVEL)], axis=0)


def _blocks(slots, block_slots, key):
    if slots % block_slots:
        raise ValueError(f"{key} ({slots} slots) must be a multiple of block_slots ({block_slots})")
    return slots // block_slots


def _per_city(values, labels, by, threshold=0.0):
    """Each city decided on its own seeds (t-based CIs), the deciding pair picked as pooled.

    Parameters
    ----------
    values : ndarray, shape (P, B, S)
        Paired differences per candidate pair, city and seed.
    labels : sequence of P
    by : {"low", "mean"}
        The deciding pair: the lowest CI bound (claims over all pairs: 5, 6, 8) or the lowest
        mean (worst or best design: 4, 9, 10).

    Returns
    -------
    dict of per-city ``label`` (list), ``effect``, ``ci_low``, ``ci_high``, ``holds`` (B,)
    """
    mean, low, high, _ = mean_ci(values, axis=2)  # (P, B)
    pick = deciding(mean, low) if by == "low" else mean.argmin(axis=0)  # (B,)
    b = np.arange(values.shape[1])
    return {"label": [labels[i] for i in pick], "effect": mean[pick, b], "ci_low": low[pick, b],
            "ci_high": high[pick, b], "holds": above(low[pick, b], threshold)}


def _pooled(values, by, resamples, rng):
    """Pooled (mean, low, high) of every pair that can decide: all of them for ``by="low"``, the
    lowest-mean one for ``by="mean"``; a dict pair index -> triple, drawn in index order."""
    candidates = range(len(values)) if by == "low" else [int(values.mean(axis=(1, 2)).argmin())]
    return {i: nested_mean_ci(values[i], LEVEL, resamples, rng) for i in candidates}


def _decide(pooled, labels, keep=None):
    """(label, mean, low, high) of the deciding pair among the pooled pairs `keep` (default all)."""
    keep = list(pooled) if keep is None else list(keep)
    i = keep[int(deciding(np.array([pooled[k][0] for k in keep]), np.array([pooled[k][1] for k in keep])))]
    return (labels[i], *pooled[i])


def _holds_at(durations, holding):
    """"N >= 2,000" when a claim holds from some duration on, else the durations where it holds."""
    pairs = sorted(zip(durations, holding))
    held = [n for n, h in pairs if h]
    if not held:
        return "none"
    if all(h for n, h in pairs if n >= held[0]):
        return f"N >= {held[0]:,}"
    return ", ".join(str(n) for n in held)


def _within_horizon(summaries, durations, block_slots):
    """`durations` and the summaries without the durations past the horizon (the horizon itself
    is one), which are dropped with a note in the log; the summaries may hold them or not."""
    durations = [int(n) for n in durations]
    horizon = summaries["blocks__rl"].shape[-1] * int(block_slots)
    columns = summaries["prefix__rl"].shape[-1]
    keep = [n <= horizon for n in durations]
    if columns not in (len(durations), sum(keep)):
        raise ValueError(f"figures.durations {durations}: summaries of {columns} durations")
    if not all(keep):
        log.info("claims: durations %s lie past the horizon (%d slots) and are dropped",
                 [n for n, k in zip(durations, keep) if not k], horizon)
        if columns == len(durations):
            summaries = {k: v[..., keep] if k.startswith("prefix__") else v for k, v in summaries.items()}
        durations = [n for n, k in zip(durations, keep) if k]
    if not durations or durations[-1] != horizon:
        raise ValueError(f"figures.durations {durations}: the last must be the horizon ({horizon} slots)")
    return summaries, durations


def _side_stream(rng):
    """A generator derived from `rng` without advancing it: draws that must not shift the stream
    of the claims decided after them."""
    return rng.spawn(1)[0]


def _convergence(summaries, block_slots, cfg, rng):
    """Convergence slots of the RL designs in every city: point (3, B) and seed bootstrap (R, 3, B).

    Each city's curve is its seed-mean moving average divided by the oracle's: this removes the
    level changes caused by the users' walk, so "converged" means "as close to the best possible
    as it gets". A bootstrap resample draws the same seeds for every design and the oracle
    (paired) and for every city (each city's CI is still its own).
    """
    window = _blocks(cfg["moving_average_slots"], block_slots, "moving_average_slots")
    final = _blocks(cfg["final_window_slots"], block_slots, "final_window_slots")
    stack = np.stack([summaries[f"blocks__{p}"] for p in LEARNERS + ("oracle",)])  # (P, B, S, blocks)
    stack = np.ascontiguousarray(np.moveaxis(stack, 2, 0), dtype=float)  # (S, P, B, blocks)
    n_seeds = stack.shape[0]

    def slots(weights):  # (S,) seed weights summing to 1 -> (3, B) convergence slots
        ma = moving_average(np.tensordot(weights, stack, axes=1), window)  # (P, B, blocks)
        return convergence_slot(ma[:-1] / ma[-1], cfg["convergence_tolerance"], final) * block_slots

    point = slots(np.full(n_seeds, 1 / n_seeds))
    boot = bootstrap(lambda s: slots(np.bincount(s, minlength=n_seeds) / n_seeds), n_seeds,
                     cfg["bootstrap_resamples"], rng)
    return point, boot


def _records(summaries, durations, block_slots, cfg, rng):
    """Every claim as a dict: text, pooled value/CI/verdict, ``holds_at`` and per-city ``city``."""
    s, durations = _within_horizon(summaries, durations, block_slots)
    n_cities, n_seeds = s["blocks__rl"].shape[:2]
    resamples = cfg["bootstrap_resamples"]
    conv = {"window": cfg["moving_average_slots"], "tol": cfg["convergence_tolerance"],
            "final": cfg["final_window_slots"]}
    if n_cities > 1:
        conv_ci = (f"per city on its seed-mean curves in {block_slots}-slot blocks; pooled: the mean over cities, "
                   f"95% CI by a bootstrap over cities; per city: 95% CI by a paired bootstrap over its seeds "
                   f"({resamples} resamples each)")
        pooled_ci = (f"pooled: 95% CI by a two-stage bootstrap (cities, then seeds within each; {resamples} "
                     "resamples); per city: t-based 95% CI over its seeds")
    else:
        conv_ci = f"on the seed-mean curves; 95% CI by a paired bootstrap over seeds ({resamples} resamples)"
        pooled_ci = f"95% CI by a bootstrap over seeds ({resamples} resamples)"
    plugins = [str(p) for p in s.get("policies", [])
               if str(p) not in POLICIES + FAIR_POLICIES and not str(p).startswith(SWEEP_PREFIX)]
    present = [p for p in POLICIES if f"prefix__{p}" in s] + plugins  # the registry's, then plug-ins
    horizon = {p: s[f"prefix__{p}"][..., -1] for p in present}  # (B, S) each
    rows = []

    def add(cid, text, ci, fields, pooled, city, holds, holds_at=""):
        claim, metric, definition = describe(text, ci, **fields(pooled[0]))
        city["metric"] = [describe(text, ci, **fields(label))[1] for label in city["label"]]
        rows.append({"claim_id": str(cid), "claim": claim, "metric": metric, "definition": definition,
                     "value": pooled[1], "ci_low": pooled[2], "ci_high": pooled[3], "holds": bool(holds),
                     "source": claim_source(cid), "holds_at": holds_at, "city": city})
        return rows[-1]

    def add_paired(cid, text, values, labels, by, fields, threshold=0.0):
        values = np.asarray(values)
        pooled = _decide(_pooled(values, by, resamples, rng), labels)
        add(cid, text, pooled_ci, fields, pooled, _per_city(values, labels, by, threshold), above(pooled[2], threshold))

    # Claims 1-3. A city's convergence slot is a statistic of its seed-mean curve: no per-seed
    # value exists for a second (seed) stage, and the spread of the city values already carries
    # each city's seed noise; so the pooled CI resamples cities only, the same draw for all three.
    # With one city that would be a point: its CI is then the city's own seed bootstrap.
    point, boot = _convergence(s, block_slots, cfg, rng)  # (3, B), (R, 3, B)
    draws = rng.integers(0, n_cities, (resamples, n_cities))
    means = point[:, draws].mean(axis=-1)  # (3, R): mean over resampled cities
    band = cfg["rl_convergence_band_slots"]

    def conv_claim(cid, value, per_city, city_boot, pooled_boot, holds):
        c_low, c_high = _ci(city_boot)
        low, high = _ci(pooled_boot) if n_cities > 1 else (c_low[0], c_high[0])
        city = {"label": [None] * n_cities, "effect": per_city, "ci_low": c_low, "ci_high": c_high,
                "holds": holds(c_low, c_high)}
        add(cid, TEXT[cid], conv_ci, lambda _: {**conv, "lo": band[0], "hi": band[1]},
            (None, value, low, high), city, holds(low, high))

    conv_claim("1", point[0].mean(), point[0], boot[:, 0], means[0], lambda lo, hi: inside(lo, hi, band))
    gains = means[0] - means[1:]  # (2, R): rl minus each enhanced design, mean over cities
    conv_claim("2", (point[0].mean() - point[1:].mean(axis=1)).min(), (point[0] - point[1:]).min(axis=0),
               (boot[:, :1] - boot[:, 1:]).min(axis=1), gains.min(axis=0), lambda lo, hi: above(lo))
    conv_claim("3", (point[2] - point[1]).mean(), point[2] - point[1], boot[:, 2] - boot[:, 1], means[2] - means[1],
               lambda lo, hi: above(lo))

    # Claim 4: blocks from each city's convergence slot on. A design that has not converged by the
    # horizon (its slot is the horizon itself) is measured on its last block alone.
    majority = np.stack([s[f"majority__{p}"] for p in LEARNERS]).astype(float)  # (3, B, S, blocks)
    n_blocks = majority.shape[-1]
    late = point // block_slots >= n_blocks  # (3, B)
    if late.any():
        log.info("claim 4: %s, not converged by the horizon, measured on the last block",
                 ", ".join(f"{p} in {int(k)} of {n_cities} cities" for p, k in zip(LEARNERS, late.sum(axis=1)) if k))
    after = from_convergence(n_blocks, np.minimum(point // block_slots, n_blocks - 1))  # (3, B, blocks)
    shares = (majority * after[:, :, None]).sum(-1) / after.sum(-1)[..., None]  # (3, B, S)
    add_paired("4", TEXT["4"], shares, LEARNERS, "mean", lambda p: {"majority": "a majority of", "p": p}, threshold=0.5)

    # Claims 5 and 6 over designs and durations, each with its parts: every pair is pooled once
    # and a part decides on its own pairs, so a claim holds exactly when all of its parts do.
    short, long_ = int(np.argmin(durations)), int(np.argmax(durations))
    sl = {"short": durations[short], "long": durations[long_]}
    n_dur = len(durations)

    def paired_fields(pn):
        return {"p": pn[0], "n": pn[1], **sl}

    def over_durations(designs, ref):
        """Pool every pair (design, N) against `ref` once; returns ``part(cid, of_designs)``, which
        adds the row of a claim decided on the pairs of `of_designs` alone."""
        values = np.asarray([s[f"prefix__{p}"][..., d] - s[f"prefix__{ref}"][..., d]
                             for p in designs for d in range(n_dur)])
        labels = [(p, n) for p in designs for n in durations]
        pooled = _pooled(values, "low", resamples, rng)

        def part(cid, of_designs):
            keep = [i for i, (p, _) in enumerate(labels) if p in of_designs]
            at = [above(min(pooled[i][1] for i in keep if labels[i][1] == n)) for n in durations]
            decided = _decide(pooled, labels, keep)
            city = _per_city(values[keep], [labels[i] for i in keep], "low")
            return add(cid, TEXT[cid], pooled_ci, paired_fields, decided, city, above(decided[2]),
                       _holds_at(durations, at))
        return part

    def conjunction(parent, parts):
        """The parent's verdict, and each city's, from its parts'."""
        parent["holds"] = all(p["holds"] for p in parts)
        parent["city"]["holds"] = np.logical_and.reduce([p["city"]["holds"] for p in parts])

    part = over_durations(LEARNERS, "heuristic")
    whole = part("5", LEARNERS)
    conjunction(whole, [part("5a", ("rl",)), part("5b", ENHANCED)])

    part = over_durations(ENHANCED, "rl")
    whole = part("6", ENHANCED)
    gain = np.asarray([shrink(s[f"prefix__{p}"] - s["prefix__rl"], short, long_) for p in ENHANCED])  # (2, B, S)
    # the second design is drawn from the shared stream only when the first holds, as this table
    # has always drawn it (its rows after claim 6 keep their numbers), else from a side stream
    first = nested_mean_ci(gain[0], LEVEL, resamples, rng)
    second = nested_mean_ci(gain[1], LEVEL, resamples, rng if above(first[1]) else _side_stream(rng))
    shrinking = _decide({0: first, 1: second}, ENHANCED)
    parts = [part("6a", ENHANCED), add("6b", TEXT["6b"], pooled_ci, lambda p: {"p": p, **sl}, shrinking,
                                       _per_city(gain, ENHANCED, "low"), above(shrinking[2]))]
    conjunction(whole, parts)

    add_paired("7", TEXT["7"], [horizon["enhanced_plos"] - horizon["enhanced_los"]], [None], "low", lambda _: {})
    sweep = f"prefix__{SWEEP_PREFIX}"
    others = [k[len(sweep):] for k in s if k.startswith(sweep) and k != sweep + PAPER_LEARNING_SET]
    if others:
        add_paired("8", TEXT["8"], [horizon["enhanced_plos"] - s[sweep + k][..., -1] for k in others], others, "low",
                   lambda p: {"p": p})

    designs = [p for p in LEARNERS + (FITTED,) if p in present]
    causal = designs + ["heuristic"]
    add_paired("9", TEXT["9"], [horizon["oracle"] - horizon[p] for p in causal], causal, "mean", lambda p: {"p": p})
    add_paired("10", TEXT["10"], [horizon[p] - horizon["static_best"] for p in designs], designs, "mean",
               lambda p: {"p": p})
    cid = 11
    for ref in ("oracle", "static_best"):
        for p in [q for q in present if q not in (ref, "oracle")]:
            add_paired(cid, TEXT["regret"], [horizon[ref] - horizon[p]], [p], "low", lambda p: {"ref": ref, "p": p})
            cid += 1
    if FITTED in present:
        for other, text in THESIS.items():
            add_paired(cid, text, [horizon[FITTED] - horizon[other]], [None], "low", lambda _: {})
            cid += 1
    return rows, n_cities, n_seeds


def evaluate_ensemble_claims(summaries, durations, block_slots, cfg, rng):
    """The claims table over a city ensemble: pooled effects and the share of cities holding.

    Parameters
    ----------
    summaries : dict of ndarray
        Per-city summaries, as the module docstring lists them.
    durations : list of int
        Flight durations N of the ``prefix__`` arrays (slots); the last is the horizon. Durations
        past the horizon are dropped, with a note in the log.
    block_slots : int
        Slots per block of the ``blocks__`` and ``majority__`` arrays.
    cfg : dict
        The ``claims`` config section plus ``moving_average_slots``; the moving-average and final
        windows must be multiples of `block_slots`. ``bootstrap_resamples`` sets every bootstrap.
    rng : numpy.random.Generator

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS`, one row per claim: the paper's (``source`` "paper") first, each
        conjunctive claim followed by its parts (:data:`claims.PARTS`), then ours. ``claim_id``
        is a string. ``n_seeds`` is per city; ``holds_at`` lists the durations at which a claim
        over durations holds (claims 5 and 6 and the parts 5a, 5b, 6a; empty for the others).

    Notes
    -----
    The pooled CIs of claims 1-3 resample cities only, the seeds' part of the spread being
    inside every city's value; with one city they are that city's seed bootstrap. The share of
    cities holding rests on each city's own seed statistics and stays meaningful down to one city.
    """
    rows, n_cities, n_seeds = _records(summaries, durations, block_slots, cfg, rng)
    for row in rows:
        k = int(np.sum(row.pop("city")["holds"]))
        row["share_of_cities_holding"], row["share_ci_low"], row["share_ci_high"] = share_ci(k, n_cities, LEVEL)
        row.update(n_seeds=n_seeds, n_cities=n_cities)
    return pd.DataFrame(rows, columns=list(COLUMNS))


def city_summaries(runs, sweep_runs, durations, n_users, block_slots=1):
    """One city's per-slot runs as the summaries of an ensemble of one city.

    Parameters
    ----------
    runs : dict policy -> dict with ``rate`` (S, N) bps/Hz and ``los_users`` (S, N) int
        Every RL design, ``heuristic``, ``oracle`` and ``static_best``; other references and
        plug-ins join the regret rows.
    sweep_runs : dict learning-set name -> run of ``enhanced_plos``
        The paper's set, if given, is ``runs["enhanced_plos"]`` itself and is not read.
    durations : list of int, slots
    n_users : int
    block_slots : int
        Block of the stored curves; 1 keeps the convergence slots at slot resolution.

    Returns
    -------
    dict of ndarray, as :func:`evaluate_ensemble_claims` reads it (B = 1)
    """
    from .ensemble import summarise  # the reduction every city of an ensemble gets

    named = {**runs, **{f"{SWEEP_PREFIX}{k}": v for k, v in sweep_runs.items() if k != PAPER_LEARNING_SET}}
    within = [n for n in durations if n <= runs["rl"]["rate"].shape[1]]  # the engine notes the others
    out = {"cities": np.zeros(1, np.int64), "seeds": np.arange(runs["rl"]["rate"].shape[0]),
           "policies": np.array(list(named))}
    for name, run in named.items():
        for key, value in summarise(np.asarray(run["rate"]), np.asarray(run["los_users"]), within, block_slots,
                                    n_users).items():
            out[f"{key}__{name}"] = value[None]
    return out


def evaluate_city_claims(runs, sweep_runs, durations, cfg, rng, n_users):
    """The claims table of one city (the illustrative one): the engine on an ensemble of one.

    Arguments as :func:`city_summaries`, `cfg` and `rng` as :func:`evaluate_ensemble_claims`.
    Every CI is a bootstrap over the city's seeds. Columns :data:`ONE_CITY_COLUMNS`.
    """
    table = evaluate_ensemble_claims(city_summaries(runs, sweep_runs, durations, n_users), durations, 1, cfg, rng)
    return table[list(ONE_CITY_COLUMNS)]


def city_effects_table(summaries, durations, block_slots, cfg, rng):
    """One row per (city, claim): the city's own effect, CI and verdict next to its properties.

    A claim's effect plotted against a city's measured LoS share (or the heuristic's share of
    slots without LoS, or the built-up share) shows where it stops holding. Arguments as
    :func:`evaluate_ensemble_claims`; columns :data:`CITY_COLUMNS`; ``metric`` names the city's
    own deciding pair, ``effect`` is in ``unit``.
    """
    rows, n_cities, n_seeds = _records(summaries, durations, block_slots, cfg, rng)
    frames = []
    for row in rows:
        city = row["city"]
        frames.append(pd.DataFrame({
            "city": summaries["cities"], "claim_id": row["claim_id"], "source": row["source"],
            "metric": city["metric"], "effect": city["effect"], "ci_low": city["ci_low"], "ci_high": city["ci_high"],
            "holds": city["holds"], "unit": unit(row["claim_id"]), "n_seeds": n_seeds,
            **{k: summaries[k] for k in CITY_PROPERTIES}}))
    return pd.concat(frames, ignore_index=True)[list(CITY_COLUMNS)]


def regime_map_table(summaries_by_level, durations, block_slots, cfg, rng, level="alpha", source="paper"):
    """The claims at every level of a regime map (e.g. built-up share alpha 0.1 ... 0.6).

    Parameters
    ----------
    summaries_by_level : mapping level value -> summaries
        One ensemble per level, each as for :func:`evaluate_ensemble_claims`.
    durations, block_slots, cfg, rng
        As for :func:`evaluate_ensemble_claims`.
    level : str
        Name of the first column (the mapped quantity).
    source : str or None
        Keep the claims of this source (the paper's, with their parts, by default); None keeps all.

    Returns
    -------
    pandas.DataFrame
        One row per (level, claim): `level`, then :data:`COLUMNS` without ``definition`` and
        ``source``, ``unit`` of the value, and the level's measured ``mean_los_share`` and
        ``mean_built_share`` over its cities.
    """
    frames = []
    for value, summaries in summaries_by_level.items():
        table = evaluate_ensemble_claims(summaries, durations, block_slots, cfg, rng)
        if source is not None:
            table = table[table["source"] == source]
        table = table.drop(columns=["definition", "source"])
        table.insert(0, level, value)
        table["unit"] = table["claim_id"].map(unit)
        table["mean_los_share"] = float(np.mean(summaries["los_share"]))
        table["mean_built_share"] = float(np.mean(summaries["built_share"]))
        frames.append(table)
    return pd.concat(frames, ignore_index=True)
