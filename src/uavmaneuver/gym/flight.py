"""The simulation core under both Gymnasium environments: S seeds flown in lockstep.

A thin shell over :class:`~uavmaneuver.physics.environment.Environment`: the channel of seed s is drawn
from the stream (scenario, "channel", s), chunk by chunk, exactly as in the pipeline, so seed s here
is seed s of every pipeline run, and a score here means what it means there. The UAV's states are
the scenario's (cell, level), numbered ``level * C + cell``, and its moves those of the scenario's
maneuver set (:mod:`uavmaneuver.physics.maneuvers`); with the paper's (``four``, one level) a state
is a cell.
"""

import copy
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..core.artifacts import load_npz
from ..names import MAIN_SCENARIO, REWARDS
from ..physics.channel import rician_gain
from ..physics.environment import Environment
from ..physics.maneuvers import check_altitudes, check_maneuvers, scenario_space
from ..physics.noma import symmetric_rate
from ..physics.scenario import Scenario, build_scenario
from ..pipeline.configuration import channel_model, learning_params, scenario_section
from ..pipeline.validation import layered_config


def load_config(config):
    """A pipeline config from a dict (taken whole), the path of a YAML config (layered over the
    paper's, as the pipeline layers ``--configfile``), or None (the paper's)."""
    if config is None or isinstance(config, (str, os.PathLike)):
        if config is not None and not Path(config).is_file():
            raise FileNotFoundError(f"config={str(config)!r}: no such YAML file")
        try:
            return layered_config(*([] if config is None else [config]))
        except FileNotFoundError as err:
            raise FileNotFoundError(f"{err}; or pass config= a config dict") from None
    if not isinstance(config, Mapping):
        raise TypeError(f"config= must be a config dict, a YAML path or None, got {type(config).__name__}")
    return config


def as_levels(altitudes_m):
    """The keyword `altitudes_m` as a float array (L,), or a ValueError naming it."""
    try:
        return np.atleast_1d(np.asarray(altitudes_m, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"altitudes_m must be a list of altitudes (m); got {altitudes_m!r}") from None


def with_space(config, maneuvers=None, altitudes_m=None):
    """`config` with ``scenario.maneuvers`` and ``scenario.altitudes_m`` replaced by the keywords
    given (None keeps the config's), checked before any scenario is built.

    Parameters
    ----------
    config : dict
    maneuvers : str, optional
        One of :data:`~uavmaneuver.physics.maneuvers.MANEUVERS`.
    altitudes_m : sequence of float, optional
        The altitude levels (L,), m, strictly increasing from ``scenario.uav_height_m``.

    Returns
    -------
    dict
        `config` itself if neither keyword is given, else a copy with a new ``scenario`` section.
    """
    if maneuvers is None and altitudes_m is None:
        return config
    section = dict(config["scenario"])
    if maneuvers is not None:
        section["maneuvers"] = check_maneuvers(maneuvers, "maneuvers")
    if altitudes_m is not None:
        section["altitudes_m"] = list(check_altitudes(as_levels(altitudes_m), section["uav_height_m"], key="altitudes_m"))
    try:
        scenario_space(section)
    except ValueError as err:  # the pair: a horizontal set cannot reach the other levels
        raise ValueError(f"maneuvers={section.get('maneuvers')!r} with altitudes_m={section.get('altitudes_m')}: "
                         f"{err}") from None
    return {**config, "scenario": section}


def check_space(scenario, maneuvers=None, altitudes_m=None):
    """`scenario`, or a ValueError if the keywords given ask for another maneuver set or other
    levels than it was built with (its LoS table holds its own levels only)."""
    built = {"maneuvers": scenario.maneuvers, "altitudes_m": list(scenario.altitudes_m)}
    asked = {"maneuvers": None if maneuvers is None else check_maneuvers(maneuvers, "maneuvers"),
             "altitudes_m": None if altitudes_m is None else as_levels(altitudes_m).tolist()}
    for key, value in asked.items():
        if value is not None and value != built[key]:
            raise ValueError(f"{key}={value!r}, but the scenario given was built with {key} = {built[key]!r}; "
                             f"leave {key}= out, or pass scenario=None to build the scenario from the config")
    return scenario


def load_scenario(scenario, config, scenario_name=None):
    """(Scenario, its name) from a :class:`Scenario`, a cached scenario ``.npz``, or None.

    None builds the named scenario (default ``"paper"``) from `config` as the pipeline does. The
    name keys the channel streams, so a cached file's recorded name is the default, and a
    different `scenario_name` is refused: it would silently give other channels than the pipeline.
    """
    if scenario is None:
        name = scenario_name or MAIN_SCENARIO
        section, horizon = scenario_section(config, name)
        return build_scenario(section, horizon, config["root_seed"], name), name
    if isinstance(scenario, Scenario):
        return scenario, scenario_name or MAIN_SCENARIO
    if not isinstance(scenario, (str, os.PathLike)):
        raise TypeError(f"scenario= must be a Scenario, a cached scenario .npz path or None, got {type(scenario).__name__}")
    if not Path(scenario).is_file():
        raise FileNotFoundError(f"scenario={str(scenario)!r}: no such file")
    recorded = load_npz(scenario)[1].get("config", {}).get("name")
    if scenario_name is not None and recorded is not None and scenario_name != recorded:
        raise ValueError(f"scenario_name={scenario_name!r}, but {str(scenario)!r} was built as {recorded!r}")
    return Scenario.load(scenario), scenario_name or recorded or MAIN_SCENARIO


def measure(chunk, t, states):
    """:meth:`Chunk.measure <uavmaneuver.physics.environment.Chunk.measure>` with the per-user SNRs.

    Each link's fading is computed only in the state it is in: ``Chunk.factors`` computes both
    states of every link, which for a thousand seeds costs more than the step itself. Per link the
    arithmetic is the same, so the rates are the same bits (the tests hold them to it).

    `states` (S,) are the UAV's states (cell, level) as ``level * C + cell``: the columns of the
    chunk's (K, L * C) tables.

    Returns
    -------
    rate : ndarray, shape (S,)  sum rate, bps/Hz
    los_users : ndarray of int, shape (S,)
    snr : ndarray, shape (K, S)  received SNR per user, linear
    """
    los = np.take(chunk.los[t], states, axis=1)  # (K, S)
    (_, amp_nlos, scatter_nlos), (_, amp_los, scatter_los) = chunk.coefficients
    shadowing = np.where(los, chunk.shadowing[1, t], chunk.shadowing[0, t])
    fading = rician_gain(chunk.normals[t, :, 1], chunk.normals[t, :, 2],
                         np.where(los, amp_los, amp_nlos), np.where(los, scatter_los, scatter_nlos))
    snr = np.take(chunk.mean_snr[t], states, axis=1) * (shadowing * fading)
    return np.log2(1.0 + snr.sum(axis=0)), los.sum(axis=0), snr


class Flight:
    """One episode of S seeds at once: the UAV starts at the start cell at slot 0 (at the first
    level, the paper's H) and every step moves it and measures the next slot, until slot N - 1.

    Parameters
    ----------
    scenario : Scenario
    channel : SegmentedChannel
    root_seed : int
    scenario_name : str
        Keys the channel streams (scenario, "channel", seed).
    offgrid_penalty : float
        bps/Hz subtracted from the reward of a move that tries to leave the grid or the levels
        (and is not flown), as the off flag of ``scenario.transitions()`` says.
    chunk_slots : int
        Slots of channel draws held at once; does not change any number.
    reward : {"sum_rate", "symmetric_rate"}
        What a step rewards: the measured sum rate (the paper's), or the slot's symmetric rate
        (:func:`~uavmaneuver.physics.noma.symmetric_rate`, the fair learners').

    Attributes
    ----------
    states : ndarray of int, shape (S,)
        The UAV's state per seed, ``level * C + cell`` (the cell, with one level).
    next_state, penalty : ndarray, shape (L * C, A)
        ``scenario.transitions()``: the state each action leads to, and the penalty (bps/Hz) it costs.
    """

    def __init__(self, scenario, channel, root_seed, scenario_name, offgrid_penalty, chunk_slots=512,
                 reward="sum_rate"):
        if reward not in REWARDS:
            raise ValueError(f"reward must be one of {', '.join(REWARDS)}, got {reward!r}")
        self.reward = reward
        if scenario.n_slots < 2:
            raise ValueError(f"an episode needs a horizon of at least 2 slots, the scenario has {scenario.n_slots}")
        self.scenario, self.channel, self.scenario_name = scenario, channel, scenario_name
        self.root_seed, self.offgrid_penalty = root_seed, offgrid_penalty
        # the per-scenario mean-SNR table, computed once; reset() only swaps the seeds
        self._physics = Environment(scenario, channel, [], root_seed, scenario_name, chunk_slots)
        self.next_state, off = scenario.transitions()  # (L * C, A): the pipeline's moves
        self.penalty = offgrid_penalty * off  # (L * C, A), bps/Hz
        self.slot = None

    @property
    def n_actions(self):
        """A, the moves of the scenario's maneuver set."""
        return self.next_state.shape[1]

    @property
    def cells(self):
        """The UAV's cell per seed, shape (S,)."""
        return self.scenario.space.cell_level(self.states)[0]

    @property
    def levels(self):
        """The UAV's altitude level per seed (0: the first, H), shape (S,)."""
        return self.scenario.space.cell_level(self.states)[1]

    @property
    def done(self):
        """True once slot N - 1 is measured: the episode is over (truncated at the horizon)."""
        return self.slot == self.scenario.n_slots - 1

    def reset(self, seeds):
        """Start the episode of `seeds` (S,) and measure slot 0: (rate, los_users, snr) as :func:`measure`."""
        physics = copy.copy(self._physics)  # shares the mean-SNR table; chunks() reads .seeds
        physics.seeds = np.asarray(seeds, dtype=int)
        self._chunks = physics.chunks()
        self._chunk = next(self._chunks)
        self.slot = 0
        self.states = np.full(len(physics.seeds), self.scenario.start_cell, dtype=np.intp)  # level 0
        return measure(self._chunk, 0, self.states)

    def step(self, actions):
        """Fly `actions` (S,) and measure the next slot.

        Returns
        -------
        reward : ndarray, shape (S,)  rate (sum or symmetric, as `reward` says) minus the off-grid
            penalty of the action (a move off the grid or the levels), bps/Hz
        rate, los_users, snr : as :func:`measure`
        """
        if self.slot is None or self.done:
            raise RuntimeError("the episode is over (or not started): call reset()")
        penalty = self.penalty[self.states, actions]
        self.states = self.next_state[self.states, actions]
        self.slot += 1
        if self.slot == self._chunk.slot0 + self._chunk.n_slots:
            self._chunk = next(self._chunks)
        rate, los_users, snr = measure(self._chunk, self.slot - self._chunk.slot0, self.states)
        gained = rate if self.reward == "sum_rate" else symmetric_rate(snr.T)
        return gained - penalty, rate, los_users, snr


def flight_from(config=None, scenario=None, scenario_name=None, reward="sum_rate", maneuvers=None, altitudes_m=None):
    """A :class:`Flight` built from a config (see :func:`load_config`) and a scenario (see
    :func:`load_scenario`); the penalty is the config's ``learning.offgrid_penalty``. `maneuvers`
    and `altitudes_m` override the config's ``scenario.maneuvers`` and ``scenario.altitudes_m``
    (:func:`with_space`), or must agree with a scenario given (:func:`check_space`)."""
    config = load_config(config)
    if scenario is None:
        config = with_space(config, maneuvers, altitudes_m)
    scenario, scenario_name = load_scenario(scenario, config, scenario_name)
    check_space(scenario, maneuvers, altitudes_m)
    return Flight(scenario, channel_model(config), int(config["root_seed"]), scenario_name,
                  learning_params(config).offgrid_penalty, int(config.get("chunk_slots", 512)), reward)


def draw_seed(rng):
    """A channel seed for a reset without one: the next draw of the environment's own generator."""
    return int(rng.integers(2**31))
