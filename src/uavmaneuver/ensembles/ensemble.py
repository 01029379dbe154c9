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
(:class:`Shared`), and each result equals the specification's own :func:`run_cities`.

A specification with ``fairness`` (``cities.fairness``, which
:func:`~uavmaneuver.pipeline.configuration.city_config` sets for the headline family, the one that
decides the fairness claims) also runs the fair learners and oracle, and keeps every run's
per-user summaries; the regime map's families and the multiverse's specifications run without.
"""

import time
from dataclasses import replace

import numpy as np

from ..agents.learning import fair_expert_key, pretrain, pretrain_inputs, pretrain_rng
from ..agents.oracle import expected_rates
from ..agents.per_user import FAIR_SUMMARIES, fair_summaries, user_rates
from ..agents.plugins import PluginPolicy, load_agent
from ..agents.policies import make_policy, simulate
from ..core.progress import log
from ..core.streams import stream
from ..names import (
    CITY_LEARNERS,
    DEFAULT_EXPERT,
    FAIR_LEARNERS,
    FAIR_ORACLE,
    FAIR_POLICIES,
    FITTED_EXPERT,
    FITTED_LEARNER,
    LEARNERS,
    PAPER_LEARNING_SET,
    REFERENCES,
    SHOWCASE_LEARNER,
    SWEEP_PREFIX,
)
from ..physics.channel import fit_los_probability
from ..physics.cities import build_city, city_name, city_properties
from ..physics.environment import Environment
from ..physics.geometry import N_ACTIONS
from .specification import CitySpec

SUMMARIES = ("prefix", "blocks", "majority")
#: Per-city scalars, each a (B,) array: city index, :func:`~uavmaneuver.physics.cities.city_properties`,
#: and the (C, D) fitted to the building map.
CITY_KEYS = ("cities", "built_share", "n_boxes", "los_share", "heuristic_no_los_share", "fit_C", "fit_D")
#: Arrays that describe the whole batch and must agree between batches.
SHARED_KEYS = ("family", "seeds", "policies", "durations", "block_slots")
#: The expert whose (C, D) the fitted expert replaces.
FITTED_BASE = "plos"
#: What a plug-in's run builds: the agent named by its config entry.
PLUGIN = "plugin"
#: Runs that learn nothing: their agent may serve every run that shares what it was built from.
STATELESS = ("heuristic", "oracle", "static_best", "random")


def sweep_key(set_name):
    """Run key of the showcase learner under learning set `set_name`: the paper's set is the
    learner's own run, the others ``sweep.<set>``."""
    return SHOWCASE_LEARNER if set_name == PAPER_LEARNING_SET else f"{SWEEP_PREFIX}{set_name}"


def _runs(spec):
    """(run key, policy to build, key of its stream, expert, learning set) of every run of a city:
    the policies, then the learning sweep without the paper's set. ``enhanced_fitted`` is the
    showcase learner started from the fitted expert's table, on its own stream; the fairness-aware
    designs come last, in the families that decide the fairness claims (``cities.fairness``)."""
    builds = {FITTED_LEARNER: SHOWCASE_LEARNER}
    runs = [(p, builds.get(p, p), p, DEFAULT_EXPERT[p], PAPER_LEARNING_SET) for p in CITY_LEARNERS + REFERENCES]
    runs += [(name, PLUGIN, name, "none", PAPER_LEARNING_SET) for name in spec.plugins]
    runs += [(sweep_key(s), SHOWCASE_LEARNER, SHOWCASE_LEARNER, DEFAULT_EXPERT[SHOWCASE_LEARNER], s)
             for s in spec.learning if s != PAPER_LEARNING_SET]
    fair = FAIR_POLICIES if spec.fairness else ()
    return runs + [(p, p, p, DEFAULT_EXPERT[p], PAPER_LEARNING_SET) for p in fair]


def summary_parts(spec):
    """The summaries kept of every run of `spec`: the per-user ones too where it decides fairness."""
    return SUMMARIES + (FAIR_SUMMARIES if spec.fairness else ())


def _reward(policy):
    return "symmetric_rate" if policy in FAIR_LEARNERS else "sum_rate"


def _spec(config, family):
    """A :class:`~uavmaneuver.ensembles.specification.CitySpec` as it is, or parsed from a config dict."""
    return config if isinstance(config, CitySpec) else CitySpec.from_config(config, family)


def run_keys(config, family=None):
    """Every run of a city, in order: the policies, then the learning sweep without the paper's set.
    `config` is a :class:`~uavmaneuver.ensembles.specification.CitySpec` or a config dict (then `family`
    names the family; any one of it will do)."""
    if not isinstance(config, CitySpec):
        family = family or next(iter(config["cities"]["families"]))
    return tuple(run[0] for run in _runs(_spec(config, family)))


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


class Shared:
    """What runs of one city share, made once and handed to every run (and every specification)
    that depends on exactly the same inputs: ``shared(key, make)`` returns ``make()``'s value,
    computed the first time `key` is asked for. Keys name every input of the value, so two
    specifications get the same object only where they would have computed equal ones."""

    def __init__(self):
        self.values = {}

    def __call__(self, key, make):
        if key not in self.values:
            self.values[key] = make()
        return self.values[key]


class ReplayedEnvironment(Environment):
    """An :class:`~uavmaneuver.physics.environment.Environment` that draws its chunks once and serves the
    same chunks to every later run: each run would draw the same numbers again from the start of
    the same streams. `mean_snr` may come from another environment of the same city, channel
    means and horizon (fading and shadowing do not enter it)."""

    def __init__(self, scenario, channel, seeds, root_seed, scenario_name, chunk_slots=512, mean_snr=None):
        if mean_snr is None:
            super().__init__(scenario, channel, seeds, root_seed, scenario_name, chunk_slots)
        else:  # the attributes Environment.__init__ sets, without recomputing the means
            self.scenario, self.channel, self.seeds = scenario, channel, np.asarray(seeds, dtype=int)
            self.root_seed, self.scenario_name, self.chunk_slots = root_seed, scenario_name, int(chunk_slots)
            self.mean_snr = mean_snr
        self._chunks = None

    def chunks(self):
        if self._chunks is None:
            self._chunks = list(super().chunks())
        return iter(self._chunks)


def _means(channel):
    """The part of a channel the mean SNR depends on (not fading nor shadowing)."""
    return (channel.tx_power_dbm, channel.noise_dbm, channel.los.beta_db, channel.los.alpha,
            channel.nlos.beta_db, channel.nlos.alpha)


def _experts(spec, fit_c, fit_d):
    return {**spec.experts, FITTED_EXPERT: replace(spec.experts[FITTED_BASE], C=fit_c, D=fit_d)}


def _run_key(spec, city, seeds, experts, run):
    """Every input of a run's records: the city, channel, seeds and summaries, and what its
    policy is built from."""
    key, policy, stream_key, expert, set_name = run
    if policy == PLUGIN:
        built = (repr(spec.plugins[key]), spec.offgrid_penalty)
    elif policy in LEARNERS + FAIR_LEARNERS:
        built = (spec.learning[set_name], _reward(policy),
                 *((experts[expert], spec.pretrain) if expert != "none" else ()))
    else:
        built = {"heuristic": (experts.get(expert),), "random": ()}.get(policy, (spec.mc_samples,))
    return ("run", key, stream_key, city, spec.channel, seeds, spec.chunk_slots, spec.durations, spec.block_slots,
            spec.fairness, *built)


def share_finished(shared, spec, batch, index):
    """Put city `index` of a finished :func:`run_cities` `batch` of `spec` into `shared`: its
    fitted (C, D) and every run, so that specifications sharing a run's inputs with `spec` take
    its records instead of simulating them again."""
    position = int(np.flatnonzero(batch["cities"] == index)[0])
    city, seeds = spec.city_key(index), tuple(int(s) for s in batch["seeds"])
    fit = (float(batch["fit_C"][position]), float(batch["fit_D"][position]))
    shared(("fit", city), lambda: fit)
    properties = {k: batch[k][position].item() for k in CITY_KEYS if k not in ("cities", "fit_C", "fit_D")}
    for run in _runs(spec):
        summary = {part: batch[f"{part}__{run[0]}"][position] for part in summary_parts(spec)}
        if run[0] == "heuristic":
            summary["properties"] = properties
        shared(_run_key(spec, city, seeds, _experts(spec, *fit), run), lambda: summary)


def run_city(config, family, index, seeds, shared=None):
    """Every run of one city for `seeds`: ({key: array} without the city axis, CPU seconds per stage).

    `config` is a :class:`~uavmaneuver.ensembles.specification.CitySpec` or a config dict of `family`;
    `shared` (a :class:`Shared`) carries what several specifications of the same city share.
    """
    spec = _spec(config, family)
    shared = Shared() if shared is None else shared
    root, seeds = spec.root_seed, tuple(int(s) for s in seeds)
    name, clock = city_name(spec.family, index), _Clock()
    city = spec.city_key(index)
    sc = shared(("city", city), lambda: build_city(spec.family_params, spec.scenario, spec.horizon_slots, root,
                                                   spec.family, index))
    clock("city and LoS flags")
    channel = spec.channel
    fit_c, fit_d = shared(("fit", city), lambda: fit_los_probability(sc.buildings, sc.uav_height_m, sc.grid.area_m,
                                                                      stream(root, name, "fit")))
    experts = _experts(spec, fit_c, fit_d)
    clock("LoS fit")
    mean_snr = shared(("mean_snr", city, _means(channel)),
                      lambda: Environment(sc, channel, seeds[:1], root, name, spec.chunk_slots).mean_snr)
    env = shared(("environment", city, channel, seeds, spec.chunk_slots),
                 lambda: ReplayedEnvironment(sc, channel, seeds, root, name, spec.chunk_slots, mean_snr))
    clock("environment")

    def expected(policy):
        """The expected-rate table `policy` plans on (N, C): the fair oracle's comes from the same
        draws, in the same pass, computed only where the specification decides fairness."""
        tables = shared(("expected", city, channel, spec.mc_samples, spec.fairness),
                        lambda: expected_rates(sc, channel, stream(root, name, "expected_rate"), spec.mc_samples,
                                               mean_snr=mean_snr, stderr=False, symmetric=spec.fairness))
        clock("expected rates")
        return tables[2] if policy == FAIR_ORACLE else tables[0]

    def learner_table(expert, set_name, reward):
        if expert == "none":
            return np.zeros((sc.grid.n_cells, N_ACTIONS))
        # sets and specifications that agree on what the table depends on share it
        inputs, uses_stream = pretrain_inputs(spec.learning[set_name], spec.pretrain.method, spec.pretrain.section())
        stream_of = (fair_expert_key(expert, reward), set_name) if uses_stream else ()
        key = ("pretrain", city, channel.snr_scale, experts[expert], reward, *inputs, *stream_of)
        q = shared(key, lambda: pretrain(sc, channel, experts[expert], spec.learning[set_name], spec.pretrain.method,
                                         spec.pretrain.section(),
                                         pretrain_rng(root, name, fair_expert_key(expert, reward), set_name),
                                         reward)[0])
        clock("pretrain")
        return q

    def build(key, policy, expert, set_name):
        if policy == PLUGIN:  # a user's agent, on the same cities, seeds and channel draws
            plugin = spec.plugins[key]
            return PluginPolicy(load_agent(plugin["entry"]), sc.grid.transitions(), spec.offgrid_penalty,
                                plugin["params"])
        if policy in LEARNERS + FAIR_LEARNERS:
            return make_policy(policy, sc, channel, params=spec.learning_section(set_name),
                               q0=learner_table(expert, set_name, _reward(policy)))
        made = {"heuristic": (city, experts.get(expert)), "random": (city,)}
        inputs = made.get(policy, (city, channel, spec.mc_samples))
        return shared(("agent", policy, *inputs), lambda: make_policy(
            policy, sc, channel, expert=experts.get(expert), expected=expected(policy) if policy not in made else None))

    out = {}
    for key, policy, stream_key, expert, set_name in _runs(spec):
        def run():
            agent = build(key, policy, expert, set_name)
            records = simulate(agent, env, stream_key)
            summary = summarise(records["rate"], records["los_users"], spec.durations, spec.block_slots, sc.n_users)
            if key == "heuristic":
                summary["properties"] = city_properties(sc, agent.targets)
            if spec.fairness:  # every user's rates, from the run's own channel draws
                summary.update(fair_summaries(user_rates(env, records["cell"]), spec.block_slots))
            return summary

        summary = shared(_run_key(spec, city, seeds, experts, (key, policy, stream_key, expert, set_name)), run)
        for part in summary_parts(spec):
            out[f"{part}__{key}"] = summary[part]
        if key == "heuristic":
            properties = summary["properties"]
        clock(key)
    out.update(cities=index, **properties, fit_C=fit_c, fit_D=fit_d)
    return out, clock.stages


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
            summary, stages = run_city(spec, spec.family, int(index), seeds, shared)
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
