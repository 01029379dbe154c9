"""Every policy on a batch of cities of one family, in one process, kept as per-seed summaries.

A city's runs use the pipeline's physics and streams: channel stream ``(city, "channel", seed)``
shared by every policy (common random numbers), policy streams ``(city, policy, seed)``, expected
rates from ``(city, "expected_rate")`` and pre-training streams from
:func:`~uavmaneuver.agents.learning.pretrain_rng`. The mean-SNR table of a city is computed once, in one
:class:`~uavmaneuver.physics.environment.Environment` that serves every run (each run draws the channel
streams from their start, so this changes no result). The per-slot records of a run are reduced
at once to summaries small enough to keep for every city, and dropped:

- ``prefix`` (S, D) float64: mean throughput over the first N slots for each duration N of
  ``figures.durations``, bps/Hz (as :func:`~uavmaneuver.analysis.aggregate.duration_table` computes it);
- ``blocks`` (S, N / block) float32: mean rate per block of ``block_slots`` slots, bps/Hz, from
  which any moving average whose window is a multiple of the block, and convergence slots at block
  resolution, can be recomputed;
- ``majority`` (S, N / block) float32: share of the block's slots with at least K // 2 + 1 users
  in LoS of the UAV;
- ``users``, ``users_sic`` (S, K) and ``symmetric`` (S, N / block), with ``fairness`` only (below):
  every user's average rate and the symmetric rate per block (:func:`~uavmaneuver.agents.per_user.fair_summaries`).

What a batch depends on arrives as a :class:`~uavmaneuver.ensembles.specification.CitySpec`, parsed and
checked once from the config (a config dict is parsed into one). :func:`run_specs` runs several
specifications of one family on the same cities, every specification of a city in turn: what
their runs share (the city's build and LoS flags, its mean SNR, the channel draws, the
expected-rate table, the heuristic's targets, whole runs whose inputs agree) is made once
(:class:`~uavmaneuver.ensembles.city.Shared`), and each result equals the specification's own
:func:`run_cities`. One city's runs are :mod:`uavmaneuver.ensembles.city`, the reduction of a run
to its summaries :mod:`uavmaneuver.ensembles.summaries`.

A specification with ``fairness`` (``cities.fairness``, which
:func:`~uavmaneuver.pipeline.configuration.city_config` sets for the headline family, the one that
decides the fairness claims) also runs the fair learners and oracle, and keeps every run's
per-user summaries; the regime map's families and the multiverse's specifications run without.
"""

import numpy as np

from ..core.progress import log
from ..physics.cities import city_name
from .city import FITTED_BASE, PLUGIN, CacheKey, ReplayedEnvironment, Run, Shared, city_runs, share_finished
from .city import simulate_city, sweep_key
from .specification import CitySpec
from .summaries import CITY_KEYS, SUMMARIES, summarise, summary_parts

__all__ = ["CITY_KEYS", "FITTED_BASE", "PLUGIN", "SHARED_KEYS", "SUMMARIES", "CacheKey", "ReplayedEnvironment", "Run",
           "Shared", "merge_batches", "run_cities", "run_city", "run_keys", "run_specs", "share_finished",
           "summarise", "summary_parts", "sweep_key"]

#: Arrays that describe the whole batch and must agree between batches.
SHARED_KEYS = ("family", "seeds", "policies", "durations", "block_slots")


def _spec(config, family):
    """A :class:`~uavmaneuver.ensembles.specification.CitySpec` as it is, or parsed from a config dict."""
    return config if isinstance(config, CitySpec) else CitySpec.from_config(config, family)


def run_keys(config, family=None):
    """Every run of a city, in order: the policies, then the learning sweep without the paper's set.
    `config` is a :class:`~uavmaneuver.ensembles.specification.CitySpec` or a config dict (then `family`
    names the family; any one of it will do)."""
    if not isinstance(config, CitySpec):
        family = family or next(iter(config["cities"]["families"]))
    return tuple(run.key for run in city_runs(_spec(config, family)))


def run_city(config, family, index, seeds, shared=None):
    """Every run of one city for `seeds`: ({key: array} without the city axis, CPU seconds per stage).

    `config` is a :class:`~uavmaneuver.ensembles.specification.CitySpec` or a config dict of `family`;
    `shared` (a :class:`~uavmaneuver.ensembles.city.Shared`) carries what several specifications of
    the same city share (:func:`~uavmaneuver.ensembles.city.simulate_city`).
    """
    return simulate_city(_spec(config, family), index, seeds, shared)


def run_cities(config, family, indices, seeds, progress=None):
    """Run every policy and learning set on cities `indices` of `family` for `seeds`.

    Parameters
    ----------
    config : CitySpec or dict
        The batch's :class:`~uavmaneuver.ensembles.specification.CitySpec`, or the pipeline config with its
        ``cities`` section (module docstring), parsed into one.
    family : str
        A key of ``cities.families``.
    indices : sequence of int
        Cities to run, in this order.
    seeds : sequence of int
        Seed indices; a seed's results do not depend on which other seeds run with it.
    progress : callable(cities_done, n_cities), optional

    Returns
    -------
    dict of ndarray, ready for :func:`~uavmaneuver.core.artifacts.save_npz`
        ``<summary>__<run>`` for every summary of :data:`SUMMARIES` and run of :func:`run_keys`:
        ``prefix__<run>`` (B, S, D) float64, ``blocks__<run>`` and ``majority__<run>``
        (B, S, N / block) float32; the :data:`CITY_KEYS` as (B,) arrays (``cities`` and
        ``n_boxes`` int64, the rest float64); and ``family`` (str), ``seeds`` (S,) int64,
        ``policies`` (runs,) str, ``durations`` (D,) int64, ``block_slots`` () int64.
    """
    spec = _spec(config, family)
    return run_specs({None: spec}, indices, seeds, progress)[None]


def run_specs(specs, indices, seeds, progress=None, finished=()):
    """:func:`run_cities` for several specifications of one family on the same cities and seeds.

    Cities run one after the other, every specification of a city in turn, sharing (through
    :class:`Shared`) the city's build, its mean SNR, channel draws, expected rates, agents and
    whole runs wherever their inputs agree; each result equals its specification's own
    :func:`run_cities`.

    Parameters
    ----------
    specs : dict name -> CitySpec
        All of one family.
    indices, seeds, progress
        As for :func:`run_cities`.
    finished : sequence of (CitySpec, batch)
        Finished :func:`run_cities` batches (of these cities and seeds) whose runs the
        specifications may take where their inputs agree (:func:`share_finished`).

    Returns
    -------
    dict name -> the :func:`run_cities` dict of that specification
    """
    seeds = np.asarray(seeds, dtype=np.int64)
    if len(indices) == 0 or len(seeds) == 0:
        raise ValueError("run_cities: need at least one city and one seed")
    families = {spec.family for spec in specs.values()}
    if len(families) != 1:
        raise ValueError(f"run_specs: the specifications must share one family, got {sorted(families)}")
    per_city = {name: [] for name in specs}
    for done, index in enumerate(indices, start=1):
        shared = Shared()
        for spec, batch in finished:
            if index in batch["cities"] and np.array_equal(batch["seeds"], seeds):
                share_finished(shared, spec, batch, int(index))
        for name, spec in specs.items():
            summary, stages = simulate_city(spec, int(index), seeds, shared)
            per_city[name].append(summary)
            log.info("city %s%s: %.1f s CPU (%s)", city_name(spec.family, index), "" if name is None else f" {name}",
                     sum(stages.values()), ", ".join(f"{stage} {seconds:.2f}" for stage, seconds in stages.items()))
        if progress is not None:
            progress(done, len(indices))
    out = {}
    for name, spec in specs.items():
        runs = run_keys(spec)
        keys = [f"{s}__{run}" for run in runs for s in summary_parts(spec)] + list(CITY_KEYS)
        batch = {k: np.stack([np.asarray(city[k]) for city in per_city[name]]) for k in keys}
        batch.update(family=np.array(spec.family), seeds=seeds, policies=np.array(runs),
                     durations=np.asarray(spec.durations, dtype=np.int64), block_slots=np.int64(spec.block_slots))
        out[name] = batch
    return out


def merge_batches(batches):
    """Concatenate :func:`run_cities` results along the city axis, sorted by city index.

    Raises if the batches disagree on any of :data:`SHARED_KEYS` or repeat a city.
    """
    if not batches:
        raise ValueError("merge_batches: no batches")
    first = batches[0]
    for batch in batches[1:]:
        if set(batch) != set(first) or any(not np.array_equal(batch[k], first[k]) for k in SHARED_KEYS):
            raise ValueError("merge_batches: the batches differ in family, seeds, runs, durations or block size")
    cities = np.concatenate([b["cities"] for b in batches])
    if len(np.unique(cities)) != len(cities):
        raise ValueError(f"merge_batches: a city appears in two batches ({np.sort(cities).tolist()})")
    order = np.argsort(cities, kind="stable")
    return {k: first[k] if k in SHARED_KEYS else np.concatenate([b[k] for b in batches])[order] for k in first}
