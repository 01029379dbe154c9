"""``uavmaneuver/UavNoma-v0``: one seed's flight as a Gymnasium environment."""

import math

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.wrappers import TimeLimit

from ..physics.geometry import inside_footprints
from .flight import draw_seed, flight_from
from .observations import observation_space, observe


class UavNomaEnv(gymnasium.Env):
    """The UAV of the paper over its grid, one channel seed per episode.

    Actions ``Discrete(A)``, the moves of the scenario's maneuver set in the order of
    :mod:`uavmaneuver.physics.maneuvers` (names in :attr:`action_names`): with the paper's ``four``,
    ``Discrete(5)``, hover, left, right, forward, backward; ``eight`` 9, ``vertical`` 7, ``full`` 27.
    The observation is the UAV's state, ``Discrete(L * C)`` numbered ``level * C + cell`` (with
    one altitude level, the cell, ``Discrete(C)``), or with ``observation="rich"`` a ``Dict`` with
    the cell, the users' current positions (metres) and the rate just measured (bps/Hz, unbounded
    above), and with several levels the UAV's altitude (metres), or with ``observation="flat"``
    the same and the slot as one ``Box(0, 1)`` vector for networks
    (:func:`~uavmaneuver.gym.observations.observation_space`). The reward of an action is the sum
    rate (bps/Hz) measured at the state it leads to, minus ``learning.offgrid_penalty`` if it tried
    to leave the grid or the levels (such a move is not flown: ``scenario.transitions()``, as in
    the pipeline): what the paper's learners are given, times `reward_scale`. ``reset(seed=s)``
    flies the channel of the pipeline's seed s; the episode starts at the start cell at the first
    level (H) at slot 0 (its rate is in reset's info) and is truncated after N - 1 steps, at the
    horizon N. Info: ``slot``, ``rate`` (bps/Hz), ``los_users``, ``snr`` (K,) linear, and at
    reset the ``seed``.

    Parameters
    ----------
    config : dict, str or path, optional
        Pipeline config (default: the repository's ``config/config.yaml``).
    scenario : Scenario, str or path, optional
        A scenario object or cached scenario ``.npz``; default: built from `config`.
    scenario_name : str, optional
        Keys the channel streams; default ``"paper"`` (or the name a cached file records).
    observation : {"cell", "rich", "flat"}
    maneuvers : {"four", "eight", "vertical", "full"}, optional
        The maneuver set; default the config's ``scenario.maneuvers``.
    altitudes_m : sequence of float, optional
        The altitude levels (L,), m, strictly increasing from ``scenario.uav_height_m``; default
        the config's ``scenario.altitudes_m`` (null: the one level H). Several levels need
        ``vertical`` or ``full``. With `scenario` given, `maneuvers` and `altitudes_m` must be
        its own (or left out).
    reward : {"sum_rate", "symmetric_rate"}
        ``"symmetric_rate"`` rewards the slot's symmetric (max-min) rate instead of the sum rate,
        what the fair learners ``rl_fair`` and ``enhanced_fair`` are given; info's ``rate`` stays the
        sum rate, and ``snr`` gives every user's rate (:func:`uavmaneuver.physics.noma.max_min_rates`).
    render_mode : {None, "rgb_array"}
        ``"rgb_array"``: the grid seen from above (buildings grey, users blue, UAV red). There is
        no ``"human"`` window: it is refused.
    reward_scale : float
        Multiplies every reward, after `reward` computed it (1: bps/Hz, as the paper's learners see
        it); gradient learners such
        as PPO want smaller returns than an episode's thousands of bps/Hz (README: Stable-Baselines3).

    Attributes
    ----------
    scenario : Scenario
    flight : Flight
        The simulation core (:class:`~uavmaneuver.gym.flight.Flight`): channel, stream names, states.
    action_names : tuple of str, shape (A,)
        The name of each action, ``"hover"`` first.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, config=None, scenario=None, scenario_name=None, observation="cell", render_mode=None,
                 reward_scale=1.0, reward="sum_rate", maneuvers=None, altitudes_m=None):
        self.reward_scale = checked_scale(reward_scale)
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.flight = flight_from(config, scenario, scenario_name, reward, maneuvers, altitudes_m)
        self.scenario = self.flight.scenario
        self.observation_kind = observation
        self.observation_space = observation_space(observation, self.scenario)
        self.action_space = spaces.Discrete(self.flight.n_actions)
        self.action_names = self.scenario.space.action_names
        self.render_mode = render_mode

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if options:
            raise ValueError(f"UavNoma takes no reset options, got {options!r}")
        self.channel_seed = seed if seed is not None else draw_seed(self.np_random)
        rate, los_users, snr = self.flight.reset([self.channel_seed])
        return self._observation(rate), {**self._info(rate, los_users, snr), "seed": self.channel_seed}

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action must be an integer in 0..{self.flight.n_actions - 1}, got {action!r}")
        reward, rate, los_users, snr = self.flight.step(np.array([action], dtype=np.intp))
        return (self._observation(rate), float(reward[0] * self.reward_scale), False, self.flight.done,
                self._info(rate, los_users, snr))

    def _observation(self, rate):
        obs = observe(self.observation_kind, self.flight, rate)
        if self.observation_kind == "cell":
            return int(obs[0])
        if self.observation_kind == "flat":
            return obs[0]
        return {key: int(value[0]) if key == "cell" else value[0] for key, value in obs.items()}

    def _info(self, rate, los_users, snr):
        return {"slot": self.flight.slot, "rate": float(rate[0]), "los_users": int(los_users[0]),
                "snr": snr[:, 0].copy()}

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        grid, slot = self.scenario.grid, self.flight.slot or 0
        colours = np.where(inside_footprints(grid.centres, self.scenario.buildings)[:, None], 160, 255)
        colours = colours.repeat(3, axis=1).astype(np.uint8)  # (C, 3)
        ixy = np.clip(((self.scenario.users_xy[slot] + grid.area_m / 2) // grid.cell_m).astype(int), 0, grid.n - 1)
        colours[ixy[:, 1] * grid.n + ixy[:, 0]] = (40, 90, 200)
        if self.flight.slot is not None:
            colours[self.flight.cells[0]] = (220, 40, 40)
        image = colours.reshape(grid.n, grid.n, 3)[::-1]  # north up: row iy = 0 at the bottom
        return image.repeat(16, axis=0).repeat(16, axis=1)


def checked_scale(reward_scale):
    """`reward_scale` as a float, or a ValueError: it must be a finite number > 0."""
    if isinstance(reward_scale, bool) or not isinstance(reward_scale, (int, float)) or not (
            math.isfinite(reward_scale) and reward_scale > 0):
        raise ValueError(f"reward_scale must be a finite number > 0, got {reward_scale!r}")
    return float(reward_scale)


def make_env(**kwargs):
    """The registered entry point: :class:`UavNomaEnv` under a ``TimeLimit`` of its N - 1 steps.

    The horizon N is a config value, so no single ``max_episode_steps`` in the registry fits every
    config; wrapping here gives every made environment ``env.spec.max_episode_steps == N - 1``,
    the steps it takes before it truncates itself. Being a function (without the class's
    ``metadata``), it also keeps ``gymnasium.make`` from substituting a window for
    ``render_mode="human"``, which :class:`UavNomaEnv` refuses.
    """
    env = UavNomaEnv(**kwargs)
    return TimeLimit(env, env.scenario.n_slots - 1)
