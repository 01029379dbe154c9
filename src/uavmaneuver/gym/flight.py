"""The simulation core under both Gymnasium environments: S seeds flown in lockstep.

A thin shell over :class:`~uavmaneuver.physics.environment.Environment`: the channel of seed s is drawn
from the stream (scenario, "channel", s), chunk by chunk, exactly as in the pipeline, so seed s here
is seed s of every pipeline run, and a score here means what it means there.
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


def measure(chunk, t, cells):
    """:meth:`Chunk.measure <uavmaneuver.physics.environment.Chunk.measure>` with the per-user SNRs.

    Each link's fading is computed only in the state it is in: ``Chunk.factors`` computes both
    states of every link, which for a thousand seeds costs more than the step itself. Per link the
    arithmetic is the same, so the rates are the same bits (the tests hold them to it).

    Returns
    -------
    rate : ndarray, shape (S,)  sum rate, bps/Hz
    los_users : ndarray of int, shape (S,)
    snr : ndarray, shape (K, S)  received SNR per user, linear
    """
    los = np.take(chunk.los[t], cells, axis=1)  # (K, S)
    (_, amp_nlos, scatter_nlos), (_, amp_los, scatter_los) = chunk.coefficients
    shadowing = np.where(los, chunk.shadowing[1, t], chunk.shadowing[0, t])
    fading = rician_gain(chunk.normals[t, :, 1], chunk.normals[t, :, 2],
                         np.where(los, amp_los, amp_nlos), np.where(los, scatter_los, scatter_nlos))
    snr = np.take(chunk.mean_snr[t], cells, axis=1) * (shadowing * fading)
    return np.log2(1.0 + snr.sum(axis=0)), los.sum(axis=0), snr


class Flight:
    """One episode of S seeds at once: the UAV starts at the start cell at slot 0 and every step
    moves it and measures the next slot, until slot N - 1.

    Parameters
    ----------
    scenario : Scenario
    channel : SegmentedChannel
    root_seed : int
    scenario_name : str
        Keys the channel streams (scenario, "channel", seed).
    offgrid_penalty : float
        bps/Hz subtracted from the reward of a move that tries to leave the grid.
    chunk_slots : int
        Slots of channel draws held at once; does not change any number.
    reward : {"sum_rate", "symmetric_rate"}
        What a step rewards: the measured sum rate (the paper's), or the slot's symmetric rate
        (:func:`~uavmaneuver.physics.noma.symmetric_rate`, the fair learners').
    """

    def __init__(self, scenario, channel, root_seed, scenario_name, offgrid_penalty, chunk_slots=512,
                 reward="sum_rate"):
        if reward not in REWARDS:
            raise ValueError(f"reward must be one of {', '.join(REWARDS)}, got {reward!r}")
        self.reward = reward
        if scenario.n_slots < 2:
            raise ValueError(f"an episode needs a horizon of at least 2 slots, the scenario has {scenario.n_slots}")
        if scenario.maneuvers != "four" or len(scenario.altitudes_m) > 1:
            raise ValueError(f"the Gymnasium environment flies the paper's maneuvers at one level only, for now; "
                             f"this scenario has scenario.maneuvers = {scenario.maneuvers} and scenario.altitudes_m = "
                             f"{list(scenario.altitudes_m)}")
        self.scenario, self.channel, self.scenario_name = scenario, channel, scenario_name
        self.root_seed, self.offgrid_penalty = root_seed, offgrid_penalty
        # the per-scenario mean-SNR table, computed once; reset() only swaps the seeds
        self._physics = Environment(scenario, channel, [], root_seed, scenario_name, chunk_slots)
        self.next_cell, off = scenario.grid.transitions()  # (C, A)
        self.penalty = offgrid_penalty * off  # (C, A), bps/Hz
        self.slot = None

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
        self.cells = np.full(len(physics.seeds), self.scenario.start_cell, dtype=np.intp)
        return measure(self._chunk, 0, self.cells)

    def step(self, actions):
        """Fly `actions` (S,) and measure the next slot.

        Returns
        -------
        reward : ndarray, shape (S,)  rate (sum or symmetric, as `reward` says) minus the off-grid
            penalty of the action, bps/Hz
        rate, los_users, snr : as :func:`measure`
        """
        if self.slot is None or self.done:
            raise RuntimeError("the episode is over (or not started): call reset()")
        penalty = self.penalty[self.cells, actions]
        self.cells = self.next_cell[self.cells, actions]
        self.slot += 1
        if self.slot == self._chunk.slot0 + self._chunk.n_slots:
            self._chunk = next(self._chunks)
        rate, los_users, snr = measure(self._chunk, self.slot - self._chunk.slot0, self.cells)
        gained = rate if self.reward == "sum_rate" else symmetric_rate(snr.T)
        return gained - penalty, rate, los_users, snr


def flight_from(config=None, scenario=None, scenario_name=None, reward="sum_rate"):
    """A :class:`Flight` built from a config (see :func:`load_config`) and a scenario (see
    :func:`load_scenario`); the penalty is the config's ``learning.offgrid_penalty``."""
    config = load_config(config)
    scenario, scenario_name = load_scenario(scenario, config, scenario_name)
    return Flight(scenario, channel_model(config), int(config["root_seed"]), scenario_name,
                  learning_params(config).offgrid_penalty, int(config.get("chunk_slots", 512)), reward)


def draw_seed(rng):
    """A channel seed for a reset without one: the next draw of the environment's own generator."""
    return int(rng.integers(2**31))
