"""Every policy on a batch of cities of one family, in one process, kept as per-seed summaries.

A city's runs use the pipeline's physics and streams: channel stream ``(city, "channel", seed)``
shared by every policy (common random numbers), policy streams ``(city, policy, seed)``, expected
rates from ``(city, "expected_rate")`` and pre-training streams from
:func:`~uavmaneuver.learning.pretrain_rng`. The mean-SNR table of a city is computed once, in one
:class:`~uavmaneuver.environment.Environment` that serves every run (each run draws the channel
streams from their start, so this changes no result). The per-slot records of a run are reduced
at once to summaries small enough to keep for every city, and dropped:

- ``prefix`` (S, D) float64: mean throughput over the first N slots for each duration N of
  ``figures.durations``, bps/Hz (as :func:`~uavmaneuver.aggregate.duration_table` computes it);
- ``blocks`` (S, N / block) float32: mean rate per block of ``block_slots`` slots, bps/Hz, from
  which any moving average whose window is a multiple of the block, and convergence slots at block
  resolution, can be recomputed;
- ``majority`` (S, N / block) float32: share of the block's slots with at least K // 2 + 1 users
  in LoS of the UAV;
- ``users``, ``users_sic`` (S, K) and ``symmetric`` (S, N / block): every user's average rate and
  the symmetric rate per block (:func:`~uavmaneuver.fairness.fair_summaries`).

Config read (besides the main sections ``scenario``, ``channel``, ``experts``, ``learning``,
``learning_sweep``, ``pretrain``, ``policies`` (for its plug-ins), ``figures.durations``,
``horizon_slots``, ``root_seed`` and ``chunk_slots``)::

    cities:
      families:                      # name -> build_city parameters
        dense_urban_40m: {alpha: 0.5, beta_per_km2: 300, height_m: 40}
      mc_samples: 16                 # Monte-Carlo draws per (slot, cell) of the expected rates
      pretrain_method: value_iteration
      block_slots: 10                # optional, default 10; must divide horizon_slots
      fairness: true                 # optional, default false: also run the fair learners and oracle

The section's other keys (``headline``, ``count``, ``seeds``, ``cities_per_job``, ``map``) say which
cities the pipeline runs, and are not read here.
"""

import time
from dataclasses import replace

import numpy as np

from .channel import fit_los_probability
from .cities import build_city, city_name, city_properties
from .configuration import channel_model, expert_model, learning_params, learning_section, plugin_policies
from .environment import Environment
from .fairness import FAIR_SUMMARIES, fair_summaries, user_rates
from .geometry import N_ACTIONS
from .learning import fair_expert_key, pretrain, pretrain_rng
from .names import (CITY_LEARNERS, DEFAULT_EXPERT, FAIR_LEARNERS, FAIR_ORACLE, FAIR_POLICIES, FITTED_EXPERT,
                    FITTED_LEARNER, LEARNERS, PAPER_LEARNING_SET, REFERENCES, SHOWCASE_LEARNER, SWEEP_PREFIX)
from .oracle import expected_rates
from .plugins import PluginPolicy, load_agent
from .policies import make_policy, simulate
from .progress import log
from .streams import stream

SUMMARIES = ("prefix", "blocks", "majority")
#: Per-city scalars, each a (B,) array: city index, :func:`~uavmaneuver.cities.city_properties`,
#: and the (C, D) fitted to the building map.
CITY_KEYS = ("cities", "built_share", "n_boxes", "los_share", "heuristic_no_los_share", "fit_C", "fit_D")
#: Arrays that describe the whole batch and must agree between batches.
SHARED_KEYS = ("family", "seeds", "policies", "durations", "block_slots")
#: The expert whose (C, D) the fitted expert replaces.
FITTED_BASE = "plos"
#: What a plug-in's run builds: the agent named by its config entry.
PLUGIN = "plugin"


def sweep_key(set_name):
    """Run key of the showcase learner under learning set `set_name`: the paper's set is the
    learner's own run, the others ``sweep.<set>``."""
    return SHOWCASE_LEARNER if set_name == PAPER_LEARNING_SET else f"{SWEEP_PREFIX}{set_name}"


def _runs(config):
    """(run key, policy to build, key of its stream, expert, learning set) of every run of a city:
    the policies, then the learning sweep without the paper's set. ``enhanced_fitted`` is the
    showcase learner started from the fitted expert's table, on its own stream; the fairness-aware
    designs come last, in the families that decide the fairness claims (``cities.fairness``)."""
    builds = {FITTED_LEARNER: SHOWCASE_LEARNER}
    runs = [(p, builds.get(p, p), p, DEFAULT_EXPERT[p], PAPER_LEARNING_SET) for p in CITY_LEARNERS + REFERENCES]
    runs += [(name, PLUGIN, name, "none", PAPER_LEARNING_SET) for name in plugin_policies(config)]
    runs += [(sweep_key(s), SHOWCASE_LEARNER, SHOWCASE_LEARNER, DEFAULT_EXPERT[SHOWCASE_LEARNER], s)
             for s in config["learning_sweep"] if s != PAPER_LEARNING_SET]
    fair = FAIR_POLICIES if config["cities"].get("fairness", False) else ()
    return runs + [(p, p, p, DEFAULT_EXPERT[p], PAPER_LEARNING_SET) for p in fair]


def run_keys(config):
    """Every run of a city, in order: the policies, then the learning sweep without the paper's set."""
    return tuple(run[0] for run in _runs(config))


def summarise(rate, los_users, durations, block_slots, n_users):
    """Summaries of one run (see the module docstring).

    Parameters
    ----------
    rate : ndarray, shape (S, N), bps/Hz
    los_users : ndarray of int, shape (S, N)
    durations : sequence of int, each in 1..N
    block_slots : int, dividing N
    n_users : int, K

    Returns
    -------
    dict with ``prefix`` (S, D) float64, ``blocks`` and ``majority`` (S, N / block) float32
    """
    n_seeds, n_slots = rate.shape
    durations = np.asarray(durations, dtype=np.int64)
    if n_slots % block_slots or np.any((durations < 1) | (durations > n_slots)):
        raise ValueError(f"cities: block_slots ({block_slots}) must divide and durations {durations.tolist()} "
                         f"lie within the horizon ({n_slots} slots)")
    csum = np.cumsum(rate.astype(float), axis=1)
    shape = (n_seeds, n_slots // block_slots, block_slots)
    return {
        "prefix": csum[:, durations - 1] / durations,
        "blocks": rate.reshape(shape).mean(axis=2, dtype=np.float64).astype(np.float32),
        "majority": (los_users >= n_users // 2 + 1).reshape(shape).mean(axis=2).astype(np.float32),
    }


class _Clock:
    """CPU seconds of this process (every thread) per named stage."""

    def __init__(self):
        self.stages, self.last = {}, time.process_time()

    def __call__(self, stage):
        now = time.process_time()
        self.stages[stage] = self.stages.get(stage, 0.0) + now - self.last
        self.last = now


def run_city(config, family, index, seeds):
    """Every run of one city for `seeds`: ({key: array} without the city axis, CPU seconds per stage)."""
    cc, root = config["cities"], int(config["root_seed"])
    name, clock = city_name(family, index), _Clock()
    sc = build_city(cc["families"][family], config["scenario"], config["horizon_slots"], root, family, index)
    clock("city and LoS flags")
    channel = channel_model(config)
    fit_c, fit_d = fit_los_probability(sc.buildings, sc.uav_height_m, sc.grid.area_m, stream(root, name, "fit"))
    experts = {e: expert_model(config, e) for e in config["experts"]}
    experts[FITTED_EXPERT] = replace(experts[FITTED_BASE], C=fit_c, D=fit_d)
    clock("LoS fit")
    fair = bool(cc.get("fairness", False))  # the fair oracle's table from the same draws, if it runs
    expected, _, *expected_fair = expected_rates(sc, channel, stream(root, name, "expected_rate"),
                                                 int(cc["mc_samples"]), symmetric=fair)  # (N, C) each
    clock("expected rates")
    env = Environment(sc, channel, seeds, root, name, int(config.get("chunk_slots", 512)))
    clock("environment")
    durations, block = config["figures"]["durations"], int(cc.get("block_slots", 10))

    def learner_table(expert, set_name, reward):
        if expert == "none":
            return np.zeros((sc.grid.n_cells, N_ACTIONS))
        q, _ = pretrain(sc, channel, experts[expert], learning_params(config, set_name), cc["pretrain_method"],
                        config["pretrain"], pretrain_rng(root, name, fair_expert_key(expert, reward), set_name), reward)
        clock("pretrain")
        return q

    out = {}
    for key, policy, stream_key, expert, set_name in _runs(config):
        if policy == PLUGIN:  # a user's agent, on the same cities, seeds and channel draws
            spec = plugin_policies(config)[key]
            agent = PluginPolicy(load_agent(spec["entry"]), sc.grid.transitions(),
                                 float(config["learning"]["offgrid_penalty"]), spec["params"])
        else:
            reward = "symmetric_rate" if policy in FAIR_LEARNERS else "sum_rate"
            q0 = learner_table(expert, set_name, reward) if policy in LEARNERS + FAIR_LEARNERS else None
            agent = make_policy(policy, sc, channel, params=learning_section(config, set_name), q0=q0,
                                expert=experts.get(expert), expected=expected_fair[0] if policy == FAIR_ORACLE else expected)
        run = simulate(agent, env, stream_key)
        for summary, values in summarise(run["rate"], run["los_users"], durations, block, sc.n_users).items():
            out[f"{summary}__{key}"] = values
        if key == "heuristic":
            properties = city_properties(sc, agent.targets)
        clock(key)
        for summary, values in fair_summaries(user_rates(env, run["cell"]), block).items():
            out[f"{summary}__{key}"] = values
        clock("user rates")
    out.update(cities=index, **properties, fit_C=fit_c, fit_D=fit_d)
    return out, clock.stages


def run_cities(config, family, indices, seeds, progress=None):
    """Run every policy and learning set on cities `indices` of `family` for `seeds`.

    Parameters
    ----------
    config : dict
        The pipeline config with its ``cities`` section (module docstring).
    family : str
        A key of ``cities.families``.
    indices : sequence of int
        Cities to run, in this order.
    seeds : sequence of int
        Seed indices; a seed's results do not depend on which other seeds run with it.
    progress : callable(cities_done, n_cities), optional

    Returns
    -------
    dict of ndarray, ready for :func:`~uavmaneuver.artifacts.save_npz`
        ``<summary>__<run>`` for every summary of :data:`SUMMARIES` and run of :func:`run_keys`:
        ``prefix__<run>`` (B, S, D) float64, ``blocks__<run>`` and ``majority__<run>``
        (B, S, N / block) float32; the :data:`CITY_KEYS` as (B,) arrays (``cities`` and
        ``n_boxes`` int64, the rest float64); and ``family`` (str), ``seeds`` (S,) int64,
        ``policies`` (runs,) str, ``durations`` (D,) int64, ``block_slots`` () int64.
    """
    seeds = np.asarray(seeds, dtype=np.int64)
    if len(indices) == 0 or len(seeds) == 0:
        raise ValueError("run_cities: need at least one city and one seed")
    per_city = []
    for done, index in enumerate(indices, start=1):
        summary, stages = run_city(config, family, int(index), seeds)
        per_city.append(summary)
        log.info("city %s: %.1f s CPU (%s)", city_name(family, index), sum(stages.values()),
                 ", ".join(f"{stage} {seconds:.2f}" for stage, seconds in stages.items()))
        if progress is not None:
            progress(done, len(indices))
    keys = [f"{s}__{run}" for run in run_keys(config) for s in SUMMARIES + FAIR_SUMMARIES] + list(CITY_KEYS)
    out = {k: np.stack([np.asarray(city[k]) for city in per_city]) for k in keys}
    out.update(family=np.array(family), seeds=seeds, policies=np.array(run_keys(config)),
               durations=np.asarray(config["figures"]["durations"], dtype=np.int64),
               block_slots=np.int64(config["cities"].get("block_slots", 10)))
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
