"""The paper's claims over an ensemble of cities: a pooled verdict and the share of cities holding.

The city is the unit of uncertainty. Seeds of one city share its buildings, so a pooled CI
resamples cities first (:func:`stats.nested_mean_ci`); treating all cities x seeds as one sample
would make it far too narrow when cities differ. Each claim is also decided in every city on that
city's seeds alone, with the rules of :func:`claims.evaluate_claims`, and the share of cities in
which it holds gets a Wilson interval: a pooled effect can hold while many cities disagree.

The input is one summary per ensemble, a dict of arrays over B cities and S seeds:
``prefix__<policy>`` (B, S, D) mean throughput over the first N slots for N in `durations`
(bps/Hz; the last N is the horizon), ``blocks__<policy>`` (B, S, N / block) mean rate per block of
`block_slots` slots, ``majority__<policy>`` (B, S, N / block) share of a block's slots with a
majority of users in LoS, for the policies of :data:`POLICIES` and the learning-sweep variants
``sweep.<set>`` of ``enhanced_plos``; per city ``cities``, ``los_share``,
``heuristic_no_los_share`` and ``built_share`` (B,); and ``seeds`` (S,). Convergence is measured
at block resolution: a moving average over W slots is the mean of W / block blocks.
"""

import numpy as np
import pandas as pd

from .claims import TEXT, describe
from .names import CITY_POLICIES as POLICIES, ENHANCED, FITTED_LEARNER as FITTED, LEARNERS, PAPER_LEARNING_SET
from .names import FAIR_POLICIES, SWEEP_PREFIX
from .stats import bootstrap, convergence_slot, mean_ci, moving_average, nested_mean_ci, share_ci
CITY_PROPERTIES = ("los_share", "heuristic_no_los_share", "built_share")
COLUMNS = ("claim_id", "claim", "metric", "definition", "value", "ci_low", "ci_high", "n_seeds", "holds", "source",
           "n_cities", "share_of_cities_holding", "share_ci_low", "share_ci_high", "holds_at")
CITY_COLUMNS = ("city", "claim_id", "source", "metric", "effect", "ci_low", "ci_high", "holds", "unit", "n_seeds",
                *CITY_PROPERTIES)
LEVEL = 0.95
#: The paper's thesis, measured where it should matter most: an expert fitted to the city.
THESIS = {p: (f"Beyond the paper: the expert fitted to each city beats the {name} expert in average throughput.",
              f"paired gain {FITTED} - {p} over the horizon, bps/Hz",
              "per seed, difference of average throughputs over the whole horizon", "holds if above 0")
          for p, name in (("enhanced_plos", "paper's probabilistic-LoS"), ("enhanced_los", "pure-LoS"))}


def unit(claim_id):
    """Unit of a claim's value: convergence claims count slots, claim 4 is a share of slots."""
    return {1: "slots", 2: "slots", 3: "slots", 4: "share"}.get(int(claim_id), "bps/Hz")


def _ci(samples):
    """Percentile CI along the first axis (the resamples)."""
    return np.percentile(samples, [50 * (1 - LEVEL), 50 * (1 + LEVEL)], axis=0)


def _blocks(slots, block_slots, key):
    if slots % block_slots:
        raise ValueError(f"{key} ({slots} slots) must be a multiple of block_slots ({block_slots})")
    return slots // block_slots


def _paired(values, labels, by, resamples, rng, threshold=0.0):
    """Decide a paired claim over candidate pairs, pooled and in each city.

    Parameters
    ----------
    values : ndarray, shape (P, B, S)
        Paired differences per candidate pair, city and seed.
    labels : sequence of P
    by : {"low", "mean"}
        The deciding pair: the lowest CI bound (claims over all pairs: 5, 6, 8) or the lowest
        mean (worst or best design: 4, 9, 10), as :func:`claims.evaluate_claims` picks it.

    Returns
    -------
    pooled : (label, mean, low, high) of the deciding pair
    city : dict of per-city ``label`` (list), ``effect``, ``ci_low``, ``ci_high``, ``holds`` (B,)
    lows : dict pair index -> pooled lower bound (every pair with ``by="low"``)
    """
    mean, low, high, _ = mean_ci(values, axis=2)  # (P, B): each city on its own seeds
    pick = (low if by == "low" else mean).argmin(axis=0)  # (B,)
    b = np.arange(values.shape[1])
    city = {"label": [labels[i] for i in pick], "effect": mean[pick, b], "ci_low": low[pick, b],
            "ci_high": high[pick, b], "holds": low[pick, b] > threshold}
    candidates = range(len(labels)) if by == "low" else [int(values.mean(axis=(1, 2)).argmin())]
    pooled = {i: nested_mean_ci(values[i], LEVEL, resamples, rng) for i in candidates}
    worst = min(pooled, key=lambda i: pooled[i][1])
    return (labels[worst], *pooled[worst]), city, {i: v[1] for i, v in pooled.items()}


def _holds_at(durations, holding):
    """"N >= 2,000" when a claim holds from some duration on, else the durations where it holds."""
    pairs = sorted(zip(durations, holding))
    held = [n for n, h in pairs if h]
    if not held:
        return "none"
    if all(h for n, h in pairs if n >= held[0]):
        return f"N >= {held[0]:,}"
    return ", ".join(str(n) for n in held)


def _convergence(summaries, block_slots, cfg, rng):
    """Convergence slots of the RL designs in every city: point (3, B) and seed bootstrap (R, 3, B).

    Each city's curve is its seed-mean moving average divided by the oracle's, as in
    :func:`claims.normalised_curve`; a bootstrap resample draws the same seeds for every design
    and the oracle (paired) and for every city (each city's CI is still its own).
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
    s = summaries
    n_cities, n_seeds = s["blocks__rl"].shape[:2]
    resamples = cfg["bootstrap_resamples"]
    durations = [int(n) for n in durations]
    conv = {"window": cfg["moving_average_slots"], "tol": cfg["convergence_tolerance"],
            "final": cfg["final_window_slots"]}
    conv_ci = (f"per city on its seed-mean curves in {block_slots}-slot blocks; pooled: the mean over cities, "
               f"95% CI by a bootstrap over cities; per city: 95% CI by a paired bootstrap over its seeds "
               f"({resamples} resamples each)")
    pooled_ci = (f"pooled: 95% CI by a two-stage bootstrap (cities, then seeds within each; {resamples} resamples); "
                 "per city: t-based 95% CI over its seeds")
    plugins = [str(p) for p in s.get("policies", [])
               if str(p) not in POLICIES + FAIR_POLICIES and not str(p).startswith(SWEEP_PREFIX)]
    present = [p for p in POLICIES if f"prefix__{p}" in s] + plugins  # the registry's, then plug-ins
    horizon = {p: s[f"prefix__{p}"][..., -1] for p in present}  # (B, S) each
    rows = []

    def add(cid, text, ci, fields, pooled, city, holds, holds_at="", source="ours"):
        claim, metric, definition = describe(text, ci, **fields(pooled[0]))
        city["metric"] = [describe(text, ci, **fields(label))[1] for label in city["label"]]
        rows.append({"claim_id": cid, "claim": claim, "metric": metric, "definition": definition,
                     "value": pooled[1], "ci_low": pooled[2], "ci_high": pooled[3], "holds": bool(holds),
                     "source": source, "holds_at": holds_at, "city": city})

    def add_paired(cid, text, values, labels, by, fields, threshold=0.0, source="ours"):
        pooled, city, _ = _paired(np.asarray(values), labels, by, resamples, rng, threshold)
        add(cid, text, pooled_ci, fields, pooled, city, pooled[2] > threshold, source=source)

    # Claims 1-3. A city's convergence slot is a statistic of its seed-mean curve: no per-seed
    # value exists for a second (seed) stage, and the spread of the city values already carries
    # each city's seed noise; so the pooled CI resamples cities only, the same draw for all three.
    point, boot = _convergence(s, block_slots, cfg, rng)  # (3, B), (R, 3, B)
    draws = rng.integers(0, n_cities, (resamples, n_cities))
    means = point[:, draws].mean(axis=-1)  # (3, R): mean over resampled cities
    lo_band, hi_band = cfg["rl_convergence_band_slots"]

    def conv_claim(cid, value, per_city, city_boot, pooled_boot, in_band):
        low, high = _ci(pooled_boot)
        c_low, c_high = _ci(city_boot)
        city = {"label": [None] * n_cities, "effect": per_city, "ci_low": c_low, "ci_high": c_high,
                "holds": in_band(c_low, c_high)}
        add(cid, TEXT[cid], conv_ci, lambda _: {**conv, "lo": lo_band, "hi": hi_band},
            (None, value, low, high), city, in_band(low, high), source="paper")

    def above(low, high):
        return low > 0

    conv_claim(1, point[0].mean(), point[0], boot[:, 0], means[0], lambda lo, hi: (lo_band <= lo) & (hi <= hi_band))
    gains = means[0] - means[1:]  # (2, R): rl minus each enhanced design, mean over cities
    conv_claim(2, (point[0].mean() - point[1:].mean(axis=1)).min(), (point[0] - point[1:]).min(axis=0),
               (boot[:, :1] - boot[:, 1:]).min(axis=1), gains.min(axis=0), above)
    conv_claim(3, (point[2] - point[1]).mean(), point[2] - point[1], boot[:, 2] - boot[:, 1], means[2] - means[1],
               above)

    # Claim 4: blocks from each city's convergence slot on; a design still outside the band in its
    # last block is measured on that block alone.
    majority = np.stack([s[f"majority__{p}"] for p in LEARNERS]).astype(float)  # (3, B, S, blocks)
    start = np.minimum(point // block_slots, majority.shape[-1] - 1)  # (3, B)
    after = np.arange(majority.shape[-1]) >= start[..., None]  # (3, B, blocks)
    shares = (majority * after[:, :, None]).sum(-1) / after.sum(-1)[..., None]  # (3, B, S)
    add_paired(4, TEXT[4], shares, LEARNERS, "mean", lambda p: {"majority": "a majority of", "p": p},
               threshold=0.5, source="paper")

    # Claims 5 and 6, over designs and durations.
    short, long_ = int(np.argmin(durations)), int(np.argmax(durations))
    sl = {"short": durations[short], "long": durations[long_]}

    def over_durations(cid, designs, ref, extra=lambda: (True, True)):
        prefix = {p: s[f"prefix__{p}"] for p in designs + (ref,)}
        values = [prefix[p][..., d] - prefix[ref][..., d] for p in designs for d in range(len(durations))]
        labels = [(p, n) for p in designs for n in durations]
        pooled, city, lows = _paired(np.asarray(values), labels, "low", resamples, rng)
        pooled_extra, city_extra = extra()
        city["holds"] = city["holds"] & city_extra
        at = [min(lows[i * len(durations) + d] for i in range(len(designs))) > 0 for d in range(len(durations))]
        add(cid, TEXT[cid], pooled_ci, lambda pn: {"p": pn[0], "n": pn[1], **sl}, pooled,
            city, pooled[2] > 0 and pooled_extra, _holds_at(durations, at), source="paper")

    def shrinks():  # the gain over rl at the shortest duration minus that at the longest, per design
        gain = {p: s[f"prefix__{p}"] - s["prefix__rl"] for p in ENHANCED}
        values = [gain[p][..., short] - gain[p][..., long_] for p in ENHANCED]
        pooled = all(nested_mean_ci(v, LEVEL, resamples, rng)[1] > 0 for v in values)
        return pooled, np.all([mean_ci(v, axis=1)[1] > 0 for v in values], axis=0)

    over_durations(5, LEARNERS, "heuristic")
    over_durations(6, ENHANCED, "rl", shrinks)
    add_paired(7, TEXT[7], [horizon["enhanced_plos"] - horizon["enhanced_los"]], [None], "low", lambda _: {},
               source="paper")
    sweep = f"prefix__{SWEEP_PREFIX}"
    others = [k[len(sweep):] for k in s if k.startswith(sweep) and k != sweep + PAPER_LEARNING_SET]
    if others:
        add_paired(8, TEXT[8], [horizon["enhanced_plos"] - s[sweep + k][..., -1] for k in others], others, "low",
                   lambda p: {"p": p}, source="paper")

    designs = [p for p in LEARNERS + (FITTED,) if p in present]
    causal = designs + ["heuristic"]
    add_paired(9, TEXT[9], [horizon["oracle"] - horizon[p] for p in causal], causal, "mean", lambda p: {"p": p})
    add_paired(10, TEXT[10], [horizon[p] - horizon["static_best"] for p in designs], designs, "mean",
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
        Flight durations N of the ``prefix__`` arrays (slots); the last is the horizon.
    block_slots : int
        Slots per block of the ``blocks__`` and ``majority__`` arrays.
    cfg : dict
        The ``claims`` config section plus ``moving_average_slots``; the moving-average and final
        windows must be multiples of `block_slots`. ``bootstrap_resamples`` sets every bootstrap.
    rng : numpy.random.Generator

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS`, one row per claim: the paper's (``source`` "paper") first, in
        the wording of :func:`claims.evaluate_claims`, then ours. ``n_seeds`` is per city;
        ``holds_at`` lists the durations at which claims 5 and 6 hold (empty for the others):
        for claim 6 those at which both enhanced designs beat rl, its "most for short durations"
        part being one condition across durations.

    Notes
    -----
    The pooled CIs of claims 1-3 resample cities only, the seeds' part of the spread being
    inside every city's value; they therefore need several cities, and with one city they are a
    point. The share of cities holding rests on each city's own seed bootstrap and stays
    meaningful down to one city.
    """
    rows, n_cities, n_seeds = _records(summaries, durations, block_slots, cfg, rng)
    for row in rows:
        k = int(np.sum(row.pop("city")["holds"]))
        row["share_of_cities_holding"], row["share_ci_low"], row["share_ci_high"] = share_ci(k, n_cities, LEVEL)
        row.update(n_seeds=n_seeds, n_cities=n_cities)
    return pd.DataFrame(rows, columns=list(COLUMNS))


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
        Keep the claims of this source (the paper's by default); None keeps all.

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
