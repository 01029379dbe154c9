"""The paper's claims, decided by one engine: a pooled verdict, the share of cities holding, and
each conjunctive claim part by part.

The city is the unit of uncertainty. Seeds of one city share its buildings, so a pooled CI
resamples cities first (:func:`~uavmaneuver.analysis.stats.nested_mean_ci`); treating all cities x seeds as one sample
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

Each claim is one function of an :class:`~uavmaneuver.analysis.claim_context.Ensemble` (the paper's in
:mod:`uavmaneuver.analysis.paper_claims`, ours in :mod:`uavmaneuver.analysis.our_claims`), registered below under
the id of its first row (:data:`CLAIMS`); the verdict rules are :mod:`uavmaneuver.analysis.verdicts`, and
every pooled interval is drawn from a stream named by its quantity (:mod:`uavmaneuver.analysis.pooling`),
so a quantity has one interval in every table.
"""

import numpy as np
import pandas as pd

from ..names import PAPER_LEARNING_SET, SWEEP_PREFIX
from . import our_claims, paper_claims
from .claim_context import Ensemble
from .claims import sort_key, unit
from .convergence_claims import censoring_readings, survival_table
from .pooling import Pooling
from .stats import share_ci

__all__ = ["CLAIMS", "COLUMNS", "CITY_COLUMNS", "ONE_CITY_COLUMNS", "PAIR_COLUMNS", "city_effects_table",
           "city_summaries", "claims_and_pairs", "claims_pairs_and_cities",
           "convergence_tables", "evaluate_city_claims", "evaluate_ensemble_claims", "regime_map_table", "unit"]

CITY_PROPERTIES = ("los_share", "heuristic_no_los_share", "built_share")
#: The share of cities each claim holds in (significant there), points in its direction, is refuted in.
SHARES = {"holding": ("share_of_cities_holding", "share_ci_low", "share_ci_high"),
          "direction": ("share_of_cities_in_direction", "direction_ci_low", "direction_ci_high"),
          "refuted": ("share_of_cities_refuted", "refuted_ci_low", "refuted_ci_high")}
COLUMNS = ("claim_id", "claim", "metric", "definition", "value", "ci_low", "ci_high", "n_seeds", "holds", "verdict",
           "source", "kind", "n_cities", *(c for cols in SHARES.values() for c in cols), "holds_at", "censored_share")
#: The one-city table: no share of cities (its one city's verdict is the row's own).
ONE_CITY_COLUMNS = tuple(c for c in COLUMNS if c != "n_cities" and c not in sum(SHARES.values(), ()))
#: Columns of the pairs table (:func:`claims_and_pairs`).
PAIR_COLUMNS = ("claim_id", "pair", "value", "ci_low", "ci_high", "verdict", "role")
CITY_COLUMNS = ("city", "claim_id", "source", "metric", "effect", "ci_low", "ci_high", "holds", "verdict", "direction",
                "unit", "n_seeds", *CITY_PROPERTIES)
LEVEL = 0.95

#: Every claim's function, under the id of its first row: the paper's 1-8 (the parts of 5 and 6
#: are :data:`uavmaneuver.analysis.paper_claims.CLAIM_PARTS`), then ours (9, 10, the regret rows
#: from 11, the thesis rows 20-21). The fairness claims F1-F3 are
#: :data:`uavmaneuver.analysis.fairness_claims.FAIRNESS_CLAIMS`, on the fair designs' runs.
CLAIMS = {
    "1": paper_claims.claim_1, "2": paper_claims.claim_2, "3": paper_claims.claim_3, "4": paper_claims.claim_4,
    "5": paper_claims.claim_5, "6": paper_claims.claim_6, "7": paper_claims.claim_7, "8": paper_claims.claim_8,
    "9": our_claims.claim_9, "10": our_claims.claim_10, "11": our_claims.regret_rows, "20": our_claims.thesis_rows,
}


def _ensemble(summaries, durations, block_slots, cfg, rng, method="nested"):
    return Ensemble.build(summaries, durations, block_slots, cfg, Pooling(rng, int(cfg["bootstrap_resamples"]), method))


def _rows(ens):
    """Every claim's rows, in table order."""
    rows = [r for claim in CLAIMS.values() for r in claim(ens)]
    return sorted(rows, key=lambda r: sort_key(r["claim_id"]))


def share_columns(city, n_cities):
    """The share-of-cities columns of one row from its per-city verdicts (Wilson intervals)."""
    counts = {"holding": int(np.sum(city["holds"])), "direction": int(np.sum(city["direction"])),
              "refuted": int(np.sum(np.asarray(city["verdict"]) == "refuted"))}
    return {c: v for name, cols in SHARES.items() for c, v in zip(cols, share_ci(counts[name], n_cities, LEVEL))}


def evaluate_ensemble_claims(summaries, durations, block_slots, cfg, rng, method="nested"):
    """The claims table over a city ensemble: pooled effects, verdicts and the shares of cities.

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
        The parent of every quantity's stream (never advanced): from a SeedSequence.
    method : {"nested", "t"}
        How pooled intervals are computed (:mod:`uavmaneuver.analysis.pooling`).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS`, one row per claim: the paper's (``source`` "paper") first, each
        conjunctive claim followed by its parts (:data:`~uavmaneuver.analysis.claims.PARTS`), then ours. ``claim_id``
        is a string. ``n_seeds`` is per city; ``holds_at`` lists the durations at which a claim
        over durations holds (claims 5 and 6 and the parts 5a, 5b, 6a; empty for the others);
        ``censored_share`` is the share of cities whose convergence slot is censored (claims
        1-3; empty for the others); ``kind`` is "claim", "finding" or "sanity".
    """
    return claims_and_pairs(summaries, durations, block_slots, cfg, rng, method)[0]


def claims_and_pairs(summaries, durations, block_slots, cfg, rng, method="nested"):
    """(claims, pairs): :func:`evaluate_ensemble_claims`'s table, and every pair each claim is
    decided on with its own interval and verdict (columns :data:`PAIR_COLUMNS`: a claim over
    designs and durations lists each (design, N); ``role`` is "deciding" for the pair its row
    shows, "pair" for the others, "context" for a reference that decides nothing, such as the
    oracle's share of slots with a majority in LoS beside claim 4's)."""
    return _tables(summaries, durations, block_slots, cfg, rng, method, cities=False)


def claims_pairs_and_cities(summaries, durations, block_slots, cfg, rng, method="nested"):
    """(claims, pairs, cities) of one evaluation of the engine: :func:`claims_and_pairs`' two
    tables and :func:`city_effects_table`'s, all from the same Ensemble (the multiverse keeps every
    specification's city effects beside its claims without deciding them twice). Arguments as
    :func:`evaluate_ensemble_claims`; the summaries carry the city properties."""
    return _tables(summaries, durations, block_slots, cfg, rng, method, cities=True)


def _tables(summaries, durations, block_slots, cfg, rng, method, cities):
    """(claims, pairs), and the city effects when `cities`, of one evaluation."""
    ens = _ensemble(summaries, durations, block_slots, cfg, rng, method)
    rows, pairs = _rows(ens), []
    frame = _city_frame(rows, summaries, ens) if cities else None
    for r in rows:
        pairs += [(r["claim_id"], pair_label(label), *rest) for label, *rest in r.pop("pairs")]
        r.update(share_columns(r.pop("city"), ens.n_cities), n_seeds=ens.n_seeds, n_cities=ens.n_cities)
    tables = pd.DataFrame(rows, columns=list(COLUMNS)), pd.DataFrame(pairs, columns=list(PAIR_COLUMNS))
    return (*tables, frame) if cities else tables


def pair_label(label):
    """How the pairs table names a pair: "rl", "rl at N=100", or "" for a claim of one quantity."""
    if label is None:
        return ""
    if isinstance(label, tuple) and len(label) == 2 and isinstance(label[1], (int, np.integer)):
        return f"{label[0]} at N={label[1]}"
    return " - ".join(map(str, label)) if isinstance(label, tuple) else str(label)


def convergence_tables(summaries, durations, block_slots, cfg, rng):
    """(survival, readings): the learners' censored convergence slots, and the censoring-aware
    readings of claims 1-3 (:mod:`uavmaneuver.analysis.convergence_claims`), from the same resamples as
    the claims table's convergence rows."""
    ens = _ensemble(summaries, durations, block_slots, cfg, rng)
    return survival_table(ens.convergence), censoring_readings(ens.convergence)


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
    from ..ensembles.ensemble import summarise  # the reduction every city of an ensemble gets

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
    """One row per (city, claim): the city's own effect, CI and verdicts next to its properties.

    A claim's effect plotted against a city's measured LoS share (or the heuristic's share of
    slots without LoS, or the built-up share) shows where it stops holding. Arguments as
    :func:`evaluate_ensemble_claims`; columns :data:`CITY_COLUMNS`; ``metric`` names the city's
    own deciding pair, ``effect`` is in ``unit``; ``direction`` says whether the city's point
    estimate lies on the claim's side.
    """
    return claims_pairs_and_cities(summaries, durations, block_slots, cfg, rng)[2]


def _city_frame(rows, summaries, ens):
    """:func:`city_effects_table`'s table from the engine's `rows` (each with its ``city`` dict)."""
    frames = []
    for r in rows:
        city = r["city"]
        frames.append(pd.DataFrame({
            "city": summaries["cities"], "claim_id": r["claim_id"], "source": r["source"],
            "metric": city["metric"], "effect": city["effect"], "ci_low": city["ci_low"], "ci_high": city["ci_high"],
            "holds": city["holds"], "verdict": city["verdict"], "direction": city["direction"],
            "unit": unit(r["claim_id"]), "n_seeds": ens.n_seeds, **{k: summaries[k] for k in CITY_PROPERTIES}}))
    return pd.concat(frames, ignore_index=True)[list(CITY_COLUMNS)]


def regime_map_table(summaries_by_level, durations, block_slots, cfg, rng, level="alpha", source="paper",
                     methods=None):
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
    methods : mapping level value -> {"nested", "t"}, optional
        How each level pools (default "nested" everywhere): a level of few cities takes the t
        interval of its city means; the headline's level, with the claims table's parent `rng`
        and method, reproduces the claims table's rows.

    Returns
    -------
    pandas.DataFrame
        One row per (level, claim): `level`, then :data:`COLUMNS` without ``definition`` and
        ``source``, ``unit`` of the value, ``ci_method``, and the level's measured
        ``mean_los_share`` and ``mean_built_share`` over its cities.
    """
    frames = []
    for value, summaries in summaries_by_level.items():
        method = (methods or {}).get(value, "nested")
        table = evaluate_ensemble_claims(summaries, durations, block_slots, cfg, rng, method)
        if source is not None:
            table = table[table["source"] == source]
        table = table.drop(columns=["definition", "source"])
        table.insert(0, level, value)
        table["unit"] = table["claim_id"].map(unit)
        table["ci_method"] = method
        table["mean_los_share"] = float(np.mean(summaries["los_share"]))
        table["mean_built_share"] = float(np.mean(summaries["built_share"]))
        frames.append(table)
    return pd.concat(frames, ignore_index=True)
