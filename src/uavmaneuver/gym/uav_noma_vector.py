"""``uavmaneuver/UavNoma-v0`` for a batch of seeds, stepped all at once."""

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .flight import draw_seed, flight_from
from .observations import observation_space, observe
from .uav_noma import checked_scale


class UavNomaVectorEnv(VectorEnv):
    """S copies of :class:`~uavmaneuver.gym.UavNomaEnv` on S consecutive channel seeds.

    ``reset(seed=s)`` gives sub-environment i the pipeline's seed ``s + i`` (without a seed, s is
    drawn from the environment's generator). One numpy step measures all S seeds on the pipeline's
    channel draws; all episodes have the same horizon, so all truncate at the same step. Autoreset is
    Gymnasium's default ``NEXT_STEP``: the step after the truncation ignores its actions and starts
    new episodes on seeds ``s' + i`` with s' drawn from the environment's generator; it returns
    their first observation, reward 0 and no termination or truncation. Info keys (every one for
    every sub-environment): ``slot`` (S,), ``rate`` (S,) bps/Hz, ``los_users`` (S,), ``snr``
    (S, K) linear, and at reset ``seed`` (S,).

    Parameters
    ----------
    num_envs : int
        S, the number of seeds.
    config, scenario, scenario_name, observation, reward_scale, reward, maneuvers, altitudes_m
        As :class:`~uavmaneuver.gym.UavNomaEnv`.

    Attributes
    ----------
    scenario : Scenario
    flight : Flight
        The simulation core (:class:`~uavmaneuver.gym.flight.Flight`): channel, stream names, states.
    action_names : tuple of str, shape (A,)
        The name of each action, ``"hover"`` first.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs=1, config=None, scenario=None, scenario_name=None, observation="cell",
                 render_mode=None, reward_scale=1.0, reward="sum_rate", maneuvers=None, altitudes_m=None):
        if int(num_envs) != num_envs or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        if render_mode is not None:
            raise ValueError("the vector environment does not render; use UavNomaEnv(render_mode='rgb_array')")
        self.num_envs, self.render_mode = int(num_envs), None
        self.reward_scale = checked_scale(reward_scale)
        self.flight = flight_from(config, scenario, scenario_name, reward, maneuvers, altitudes_m)
        self.scenario = self.flight.scenario
        self.observation_kind = observation
        self.single_observation_space = observation_space(observation, self.scenario)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.single_action_space = spaces.Discrete(self.flight.n_actions)
        self.action_names = self.scenario.space.action_names
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._autoreset = False

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if options:
            raise ValueError(f"UavNoma takes no reset options, got {options!r}")
        return self.start(self._seeds_from(seed if seed is not None else draw_seed(self.np_random)))

    def step(self, actions):
        none = np.zeros(self.num_envs, dtype=bool)
        if self._autoreset:
            obs, info = self.start(self._seeds_from(draw_seed(self.np_random)))
            return obs, np.zeros(self.num_envs), none, none.copy(), info
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs,) or actions.dtype.kind not in "iu":
            raise ValueError(f"actions must be {self.num_envs} integers, shape ({self.num_envs},); "
                             f"got dtype {actions.dtype}, shape {actions.shape}")
        if actions.min() < 0 or actions.max() >= self.flight.n_actions:
            raise ValueError(f"actions must lie in 0..{self.flight.n_actions - 1}, got {actions.min()}..{actions.max()}")
        reward, rate, los_users, snr = self.flight.step(actions)
        self._autoreset = self.flight.done
        truncated = np.full(self.num_envs, self.flight.done)
        return (observe(self.observation_kind, self.flight, rate), reward * self.reward_scale, none, truncated,
                self._info(rate, los_users, snr))

    def _seeds_from(self, base_seed):
        return base_seed + np.arange(self.num_envs)

    def start(self, seeds):
        """Start new episodes on the channel seeds `seeds` (S,), one per sub-environment; returns
        (observation, info) as :meth:`reset`. What reset and autoreset call, open to adapters
        that choose the seeds themselves (:class:`uavmaneuver.gym.sb3.Sb3VecEnv`)."""
        self.seeds = np.asarray(seeds, dtype=int).copy()
        self._autoreset = False
        rate, los_users, snr = self.flight.reset(self.seeds)
        info = {**self._info(rate, los_users, snr), "seed": self.seeds.copy()}
        return observe(self.observation_kind, self.flight, rate), info

    def _info(self, rate, los_users, snr):
        return {"slot": np.full(self.num_envs, self.flight.slot), "rate": rate, "los_users": los_users,
                "snr": np.ascontiguousarray(snr.T)}
