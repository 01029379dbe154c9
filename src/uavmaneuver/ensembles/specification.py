"""What a city batch depends on, parsed and checked once: the typed specification of its runs.

A city run used to receive the pipeline's config dict and re-read it wherever it needed a model
(the channel, each expert, each learning set, the plug-ins). A :class:`CitySpec` is built from
the config once, with the multiverse's readings applied by key path (``learning.offgrid_penalty``
and so on), and every object a run needs is made and checked there: bad input fails before any
simulation, with a one-line error naming the key.
"""

import copy
from dataclasses import dataclass, field

from ..agents.learning import PRETRAIN_METHODS, QLearningParams
from ..core.keypaths import canonical, with_readings
from ..names import NETWORK_LEARNERS, PAPER_LEARNING_SET
from ..physics.channel import ExpertModel, SegmentedChannel
from ..physics.cities import FAMILY_KEYS
from ..physics.maneuvers import without_paper_space
from ..pipeline.configuration import city_config, city_families, learning_params, plugin_policies


@dataclass(frozen=True)
class PretrainSpec:
    """How the enhanced learners' initial tables are trained: ``method`` (the ensemble's
    ``cities.pretrain_method``) unless ``budget_episodes`` is set, in which case exactly that
    many Q-learning episodes of ``episode_slots`` slots are run, converged or not."""

    method: str
    episode_slots: int
    tolerance: float
    check_every: int
    max_episodes: int
    budget_episodes: int | None = None

    def __post_init__(self):
        if self.method not in PRETRAIN_METHODS:
            raise ValueError(f"cities.pretrain_method must be one of {', '.join(PRETRAIN_METHODS)}, got {self.method!r}")
        if self.budget_episodes is not None and (int(self.budget_episodes) != self.budget_episodes
                                                 or self.budget_episodes < 1):
            raise ValueError(f"pretrain.budget_episodes must be null or an integer >= 1, got {self.budget_episodes!r}")

    def section(self):
        """The ``pretrain`` section :func:`~uavmaneuver.agents.learning.pretrain` reads."""
        return {"episode_slots": self.episode_slots, "tolerance": self.tolerance, "check_every": self.check_every,
                "max_episodes": self.max_episodes, "budget_episodes": self.budget_episodes}


@dataclass(frozen=True)
class CitySpec:
    """Everything the runs of a city batch of one family depend on.

    ``learning`` maps every learning set (the paper's first, then the sweep's) to its parameters;
    ``experts`` the configured experts; ``plugins`` the plug-in agents (name -> entry and params);
    ``readings`` the multiverse readings applied, as (key path, value) pairs; ``fairness``
    (``cities.fairness``) adds the fair designs and every run's per-user rates; ``networks`` the
    Q-network learners the config's ``policies`` names (none by default), in its order.
    """

    family: str
    family_params: dict
    scenario: dict
    horizon_slots: int
    root_seed: int
    chunk_slots: int
    channel: SegmentedChannel
    experts: dict
    learning: dict
    pretrain: PretrainSpec
    plugins: dict
    durations: tuple
    block_slots: int
    mc_samples: int
    readings: tuple = field(default=())
    fairness: bool = False
    networks: tuple = ()

    @classmethod
    def from_config(cls, config, family, readings=()):
        """Parse and check the city batch of `family` under `readings` ((key path, value) pairs or
        a mapping) applied to the pipeline's config (the whole config or :func:`city_config`)."""
        readings = tuple(dict(readings).items())
        config = with_readings(config, readings)
        known = list(city_families(config)) if "map" in config["cities"] else list(config["cities"]["families"])
        if family not in known:
            raise ValueError(f"cities.families: unknown family {family!r}; allowed: {', '.join(known)}")
        section = city_config(config, family) if "map" in config["cities"] else config
        params = dict(section["cities"]["families"][family])
        unknown = set(params) - set(FAMILY_KEYS)
        if unknown:
            raise ValueError(f"cities.families.{family}: unknown keys {sorted(unknown)}; allowed: {', '.join(FAMILY_KEYS)}")
        if "speed_m_per_slot" in params and any(p == "scenario.users.speed_m_per_slot" for p, _ in readings):
            raise ValueError(f"multiverse: scenario.users.speed_m_per_slot would change nothing: "
                             f"cities.families.{family}.speed_m_per_slot sets the speed of its cities")
        sets = [PAPER_LEARNING_SET, *(s for s in section["learning_sweep"] if s != PAPER_LEARNING_SET)]
        block = int(section["cities"].get("block_slots", 10))
        horizon = int(section["horizon_slots"])
        durations = tuple(int(n) for n in section["figures"]["durations"])
        if horizon % block or any(not 1 <= n <= horizon for n in durations):
            raise ValueError(f"cities.block_slots ({block}) must divide horizon_slots ({horizon}) and "
                             f"figures.durations {list(durations)} lie in 1..{horizon}")
        pre = section["pretrain"]
        return cls(
            family=family, family_params=params, scenario=without_paper_space(copy.deepcopy(section["scenario"])),
            horizon_slots=horizon,
            root_seed=int(section["root_seed"]), chunk_slots=int(section.get("chunk_slots", 512)),
            channel=SegmentedChannel.from_config(section["channel"]),
            experts={name: _expert(name, e) for name, e in section["experts"].items()},
            learning={s: learning_params(section, s) for s in sets},
            pretrain=PretrainSpec(section["cities"]["pretrain_method"], int(pre["episode_slots"]),
                                  float(pre["tolerance"]), int(pre.get("check_every", 20)),
                                  int(pre.get("max_episodes", 200_000)), pre.get("budget_episodes")),
            plugins=plugin_policies(section), durations=durations, block_slots=block,
            mc_samples=int(section["cities"]["mc_samples"]), readings=readings,
            fairness=bool(section["cities"].get("fairness", False)),
            networks=tuple(p for p in section.get("policies", ()) if p in NETWORK_LEARNERS))

    @property
    def offgrid_penalty(self):
        return self.learning[PAPER_LEARNING_SET].offgrid_penalty

    def learning_section(self, set_name):
        """The learning parameters of `set_name` as the plain dict the policies take."""
        p: QLearningParams = self.learning[set_name]
        return p.section()

    def city_key(self, index):
        """What city `index` (buildings, walks, LoS flags) depends on, as text: equal keys, equal cities."""
        users = self.scenario["users"]
        space = ("altitudes_m", "maneuvers")  # only where they are not the paper's (city_config drops those)
        scenario = {k: self.scenario[k] for k in ("area_m", "grid_cells", "step_m", "uav_height_m", "uav_start_m")
                    + space if k in self.scenario}
        return canonical([self.family, int(index), self.family_params, scenario, users["speed_m_per_slot"],
                          self.horizon_slots, self.root_seed])


def _expert(name, section):
    try:
        return ExpertModel.from_config(section)
    except (KeyError, ValueError) as err:
        raise ValueError(f"experts.{name}: {err}") from None
