"""One city's runs: every policy of a :class:`~uavmaneuver.ensembles.specification.CitySpec` on
one generated city, with what runs (and specifications) of the city share made once.

The streams are named as :mod:`uavmaneuver.ensembles.ensemble` lists them: the city's build from
``(family, index)``, its LoS fit from ``(city, "fit")``, the expected rates from
``(city, "expected_rate")``, pre-training from :func:`~uavmaneuver.agents.learning.pretrain_rng`,
a run's channel and policy draws from the run's stream key. Sharing changes no result: a shared
value's :class:`CacheKey` names every input it is computed from.
"""

import time
from dataclasses import dataclass, replace
from functools import partial
from typing import NamedTuple

import numpy as np

from ..agents.learning import fair_expert_key, pretrain, pretrain_inputs, pretrain_rng
from ..agents.oracle import expected_rates
from ..agents.per_user import fair_summaries, user_rates
from ..agents.plugins import PluginPolicy, load_agent
from ..agents.policies import make_policy, simulate
from ..core.streams import stream
from ..names import (CITY_LEARNERS, DEFAULT_EXPERT, FAIR_LEARNERS, FAIR_ORACLE, FAIR_POLICIES, FITTED_EXPERT,
                     FITTED_LEARNER, LEARNERS, NETWORK_LEARNERS, PAPER_LEARNING_SET, REFERENCES, SHOWCASE_LEARNER,
                     SWEEP_PREFIX)
from ..physics.channel import fit_los_probability
from ..physics.cities import build_city, city_name, city_properties
from ..physics.environment import Environment
from .summaries import CITY_KEYS, altitude_blocks, summarise, summary_parts

#: The expert whose (C, D) the fitted expert replaces.
FITTED_BASE = "plos"
#: What a plug-in's run builds: the agent named by its config entry.
PLUGIN = "plugin"
#: References that plan on no expected-rate table.
UNPLANNED = ("heuristic", "random")


class Run(NamedTuple):
    """A run of a city: key in the batch, policy built, stream name, expert, learning set."""

    key: str
    policy: str
    stream: str
    expert: str
    learning_set: str


class CacheKey(NamedTuple):
    """A value runs of one city may share: what it is, the city's key, every other input."""

    kind: str
    city: tuple
    inputs: tuple = ()


def sweep_key(set_name):
    """Run key of the showcase learner under learning set `set_name`: the paper's set is the
    learner's own run, the others ``sweep.<set>``."""
    return SHOWCASE_LEARNER if set_name == PAPER_LEARNING_SET else f"{SWEEP_PREFIX}{set_name}"


def city_runs(spec):
    """Every :class:`Run` of a city, in order: the policies, then the learning sweep without the
    paper's set. ``enhanced_fitted`` is the showcase learner started from the fitted expert's
    table, on its own stream; then the fairness-aware designs, in the families that decide
    the fairness claims (``cities.fairness``), and last the Q-network learners the config names."""
    builds = {FITTED_LEARNER: SHOWCASE_LEARNER}
    runs = [Run(p, builds.get(p, p), p, DEFAULT_EXPERT[p], PAPER_LEARNING_SET) for p in CITY_LEARNERS + REFERENCES]
    runs += [Run(name, PLUGIN, name, "none", PAPER_LEARNING_SET) for name in spec.plugins]
    runs += [Run(sweep_key(s), SHOWCASE_LEARNER, SHOWCASE_LEARNER, DEFAULT_EXPERT[SHOWCASE_LEARNER], s)
             for s in spec.learning if s != PAPER_LEARNING_SET]
    fair = FAIR_POLICIES if spec.fairness else ()
    return runs + [Run(p, p, p, DEFAULT_EXPERT[p], PAPER_LEARNING_SET) for p in fair + spec.networks]


def reward(policy):
    """The reward `policy` learns from."""
    return "symmetric_rate" if policy in FAIR_LEARNERS else "sum_rate"


class Clock:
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
    computed the first time `key` (a :class:`CacheKey`) is asked for. Keys name every input of
    the value, so two specifications get the same object only where they would have computed
    equal ones."""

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


def channel_means(channel):
    """The part of a channel the mean SNR depends on (not fading nor shadowing)."""
    return (channel.tx_power_dbm, channel.noise_dbm, channel.los.beta_db, channel.los.alpha,
            channel.nlos.beta_db, channel.nlos.alpha)


def experts_of(spec, fit_c, fit_d):
    """The specification's experts and the fitted one, {name: expert}."""
    return {**spec.experts, FITTED_EXPERT: replace(spec.experts[FITTED_BASE], C=fit_c, D=fit_d)}


def built_from(spec, experts, run):
    """What `run`'s policy is built from, beyond the city and channel."""
    if run.policy == PLUGIN:
        return (repr(spec.plugins[run.key]), spec.offgrid_penalty)
    if run.policy in NETWORK_LEARNERS:
        return (spec.learning[run.learning_set], experts.get(run.expert), spec.pretrain.episode_slots)
    if run.policy in LEARNERS + FAIR_LEARNERS:
        start = (experts[run.expert], spec.pretrain) if run.expert != "none" else ()
        return (spec.learning[run.learning_set], reward(run.policy), *start)
    return {"heuristic": (experts.get(run.expert),), "random": ()}.get(run.policy, (spec.mc_samples,))


def run_cache_key(spec, city, seeds, experts, run):
    """Every input of a run's records: the city, channel, seeds and summaries, and what its
    policy is built from."""
    inputs = (run.key, run.stream, spec.channel, seeds, spec.chunk_slots, spec.durations, spec.block_slots,
              spec.fairness, *built_from(spec, experts, run))
    return CacheKey("run", city, inputs)


def share_finished(shared, spec, batch, index):
    """Put city `index` of a finished :func:`~uavmaneuver.ensembles.ensemble.run_cities` `batch` of
    `spec` into `shared`: its fitted (C, D) and every run, so that specifications sharing a run's
    inputs with `spec` take its records instead of simulating them again."""
    position = int(np.flatnonzero(batch["cities"] == index)[0])
    city, seeds = spec.city_key(index), tuple(int(s) for s in batch["seeds"])
    fit = (float(batch["fit_C"][position]), float(batch["fit_D"][position]))
    shared(CacheKey("fit", city), lambda: fit)
    properties = {k: batch[k][position].item() for k in CITY_KEYS if k not in ("cities", "fit_C", "fit_D")}
    for run in city_runs(spec):
        summary = {part: batch[f"{part}__{run.key}"][position] for part in summary_parts(spec)}
        if run.key == "heuristic":
            summary["properties"] = properties
        shared(run_cache_key(spec, city, seeds, experts_of(spec, *fit), run), lambda: summary)


@dataclass
class City:
    """One city of a specification, ready to run: its key, scenario, fitted experts and
    environment, and the :class:`Shared` values and :class:`Clock` its runs use."""

    spec: object
    shared: Shared
    clock: Clock
    index: int
    key: tuple
    seeds: tuple
    name: str
    scenario: object
    fit: tuple
    experts: dict
    mean_snr: np.ndarray
    env: ReplayedEnvironment

    @classmethod
    def prepare(cls, spec, shared, index, seeds):
        """Build (or take from `shared`) the city, its LoS fit, mean SNR and environment."""
        root, name, city, clock = spec.root_seed, city_name(spec.family, index), spec.city_key(index), Clock()
        sc = shared(CacheKey("city", city), partial(build_city, spec.family_params, spec.scenario, spec.horizon_slots,
                                                    root, spec.family, index))
        clock("city and LoS flags")
        fit = shared(CacheKey("fit", city), partial(fit_los_probability, sc.buildings, sc.uav_height_m,
                                                    sc.grid.area_m, stream(root, name, "fit")))
        clock("LoS fit")
        channel, chunk = spec.channel, spec.chunk_slots
        mean_snr = shared(CacheKey("mean_snr", city, channel_means(channel)),
                          lambda: Environment(sc, channel, seeds[:1], root, name, chunk).mean_snr)
        env = shared(CacheKey("environment", city, (channel, seeds, chunk)),
                     partial(ReplayedEnvironment, sc, channel, seeds, root, name, chunk, mean_snr))
        clock("environment")
        return cls(spec, shared, clock, index, city, seeds, name, sc, tuple(fit), experts_of(spec, *fit), mean_snr, env)


def expected_table(city, policy):
    """The expected-rate table `policy` plans on (N, S) over the city's states: the fair oracle's comes from the same
    draws, in the same pass, computed only where the specification decides fairness."""
    spec = city.spec
    tables = city.shared(CacheKey("expected", city.key, (spec.channel, spec.mc_samples, spec.fairness)),
                         partial(expected_rates, city.scenario, spec.channel,
                                 stream(spec.root_seed, city.name, "expected_rate"), spec.mc_samples,
                                 mean_snr=city.mean_snr, stderr=False, symmetric=spec.fairness))
    city.clock("expected rates")
    return tables[2] if policy == FAIR_ORACLE else tables[0]


def learner_table(city, expert, set_name, objective):
    """The Q-table a learner starts from (S, A) over the city's states and moves: zeros without an
    expert, else pre-trained on
    `expert`; sets and specifications that agree on what the table depends on share it."""
    if expert == "none":
        return np.zeros(city.scenario.transitions()[0].shape)
    spec, params = city.spec, city.spec.learning[set_name]
    inputs, uses_stream = pretrain_inputs(params, spec.pretrain.method, spec.pretrain.section())
    stream_of = (fair_expert_key(expert, objective), set_name) if uses_stream else ()
    key = CacheKey("pretrain", city.key, (spec.channel.snr_scale, city.experts[expert], objective, *inputs, *stream_of))
    rng = partial(pretrain_rng, spec.root_seed, city.name, fair_expert_key(expert, objective), set_name)
    q = city.shared(key, lambda: pretrain(city.scenario, spec.channel, city.experts[expert], params,
                                          spec.pretrain.method, spec.pretrain.section(), rng(), objective)[0])
    city.clock("pretrain")
    return q


def build_agent(city, run):
    """The agent of `run`: a user's plug-in, a learner from its starting table, or a reference
    shared by every run built alike."""
    spec, sc = city.spec, city.scenario
    if run.policy == PLUGIN:  # a user's agent, on the same cities, seeds and channel draws
        plugin = spec.plugins[run.key]
        return PluginPolicy(load_agent(plugin["entry"]), sc.transitions(), spec.offgrid_penalty, plugin["params"])
    if run.policy in NETWORK_LEARNERS:  # its own pre-training, per seed, inside the run
        return make_policy(run.policy, sc, spec.channel, params=spec.learning_section(run.learning_set),
                           expert=city.experts.get(run.expert), episode_slots=spec.pretrain.episode_slots)
    if run.policy in LEARNERS + FAIR_LEARNERS:
        return make_policy(run.policy, sc, spec.channel, params=spec.learning_section(run.learning_set),
                           q0=learner_table(city, run.expert, run.learning_set, reward(run.policy)))
    expert = city.experts.get(run.expert)
    inputs = {"heuristic": (expert,), "random": ()}.get(run.policy, (spec.channel, spec.mc_samples))
    planned = run.policy not in UNPLANNED
    return city.shared(CacheKey("agent", city.key, (run.policy, *inputs)), lambda: make_policy(
        run.policy, sc, spec.channel, expert=expert, expected=expected_table(city, run.policy) if planned else None))


def simulate_run(city, run):
    """`run`'s summaries (:func:`~uavmaneuver.ensembles.summaries.summarise`), with the city's
    properties for the heuristic and every user's rates where the specification decides fairness."""
    agent = build_agent(city, run)
    records = simulate(agent, city.env, run.stream)
    spec = city.spec
    summary = summarise(records["rate"], records["los_users"], spec.durations, spec.block_slots, city.scenario.n_users)
    if run.key == "heuristic":
        summary["properties"] = city_properties(city.scenario, agent.targets)
    if spec.fairness:  # every user's rates, from the run's own channel draws
        summary.update(fair_summaries(user_rates(city.env, records["cell"]), spec.block_slots))
    if "altitude" in summary_parts(spec):
        summary["altitude"] = altitude_blocks(records["cell"], city.scenario.space, spec.block_slots)
    return summary


def simulate_city(spec, index, seeds, shared=None):
    """Every run of city `index` of `spec` for `seeds`: ({key: array} without the city axis, CPU
    seconds per stage). `shared` (a :class:`Shared`) carries what several specifications of the
    same city share."""
    city = City.prepare(spec, Shared() if shared is None else shared, index, tuple(int(s) for s in seeds))
    out = {}
    for run in city_runs(spec):
        key = run_cache_key(spec, city.key, city.seeds, city.experts, run)
        summary = city.shared(key, partial(simulate_run, city, run))
        for part in summary_parts(spec):
            out[f"{part}__{run.key}"] = summary[part]
        if run.key == "heuristic":
            properties = summary["properties"]
        city.clock(run.key)
    out.update(cities=index, **properties, fit_C=city.fit[0], fit_D=city.fit[1])
    return out, city.clock.stages
