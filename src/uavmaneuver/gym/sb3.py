"""The batched environment as a Stable-Baselines3 ``VecEnv`` (needs the ``sb3`` extra).

SB3 refuses Gymnasium's vector environments: it has its own ``VecEnv`` API. Through this adapter
SB3 trains on :class:`~uavmaneuver.gym.UavNomaVectorEnv`, all seeds in one numpy step, instead of
stepping S single environments one by one in a ``DummyVecEnv``, with the same numbers.
"""

import numpy as np
from gymnasium.utils import seeding
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from .flight import draw_seed
from .uav_noma_vector import UavNomaVectorEnv


def split(batch, n_envs):
    """A batched observation or info (arrays with a leading S axis, or a dict of them) as S items."""
    if isinstance(batch, dict):
        return [{key: value[i] for key, value in batch.items()} for i in range(n_envs)]
    return [batch[i] for i in range(n_envs)]


class Sb3VecEnv(VecEnv):
    """S copies of :class:`~uavmaneuver.gym.UavNomaEnv` as an SB3 ``VecEnv``: what SB3's
    ``DummyVecEnv`` of S single environments gives, observations, rewards, dones and infos alike.

    SB3's API differs from Gymnasium's vector one in three ways, bridged here: ``reset()`` returns
    the observation only (its infos go to ``reset_infos``); seeds are set beforehand by
    ``seed(s)`` (sub-environment i gets s + i) and used by the next reset only; and an episode that
    ends is reset within the same step, its last observation kept in
    ``infos[i]["terminal_observation"]``, with ``dones[i]`` True and
    ``infos[i]["TimeLimit.truncated"]`` True (episodes truncate at the horizon, never terminate).
    Like the single environments, each sub-environment has its own generator, seeded by its reset
    seed, which draws the channel seed of its next episode. Rewards are float32, as in
    ``DummyVecEnv``.

    The sub-environments are one batched simulation: ``get_attr`` gives its attribute for every
    index, ``set_attr`` and ``env_method`` act on it once and refuse a subset of the indices, and
    no sub-environment is wrapped (``env_is_wrapped`` is False; use SB3's ``VecMonitor`` on top).

    Parameters
    ----------
    num_envs : int
        S, the number of seeds flown at once.
    **kwargs
        As :class:`~uavmaneuver.gym.UavNomaVectorEnv` (config, scenario, observation, reward_scale, maneuvers, altitudes_m...).

    Attributes
    ----------
    venv : UavNomaVectorEnv
        The batched Gymnasium environment underneath.
    started_seeds : list of ndarray
        The channel seeds of every episode started, in order (to check training never saw a seed).
    """

    def __init__(self, num_envs=1, **kwargs):
        self.venv = UavNomaVectorEnv(num_envs, **kwargs)
        super().__init__(self.venv.num_envs, self.venv.single_observation_space, self.venv.single_action_space)
        self.rngs = [None] * self.num_envs  # each sub-environment's own generator, as Env.np_random
        self.actions, self.started_seeds = None, []

    def reset(self):
        if any(self._options):
            raise ValueError(f"UavNoma takes no reset options, got {self._options!r}")
        for i, seed in enumerate(self._seeds):
            if seed is not None or self.rngs[i] is None:
                self.rngs[i], _ = seeding.np_random(seed)
        seeds = [draw_seed(rng) if seed is None else seed for rng, seed in zip(self.rngs, self._seeds)]
        self._reset_seeds()
        self._reset_options()
        return self._start(seeds)

    def _start(self, seeds):
        obs, info = self.venv.start(seeds)
        self.started_seeds.append(self.venv.seeds.copy())
        self.reset_infos = split(info, self.num_envs)
        return obs

    def step_async(self, actions):
        self.actions = np.asarray(actions)

    def step_wait(self):
        obs, rewards, terminated, truncated, info = self.venv.step(self.actions)
        dones = terminated | truncated
        infos = split(info, self.num_envs)
        for i, info_i in enumerate(infos):
            info_i["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        if dones.any():  # every seed has the same horizon, so all episodes end at this step
            for info_i, last in zip(infos, split(obs, self.num_envs)):
                info_i["terminal_observation"] = last
            obs = self._start([draw_seed(rng) for rng in self.rngs])
        return obs, rewards.astype(np.float32), dones, infos

    def close(self):
        self.venv.close()

    def _all(self, indices, what):
        indices = list(self._get_indices(indices))
        if sorted(indices) != list(range(self.num_envs)):
            raise ValueError(f"{what}: the {self.num_envs} sub-environments are one batched simulation; "
                             f"pass indices=None, got {indices}")

    def get_attr(self, attr_name, indices=None):
        return [getattr(self.venv, attr_name)] * len(list(self._get_indices(indices)))

    def set_attr(self, attr_name, value, indices=None):
        self._all(indices, f"set_attr({attr_name!r})")
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        self._all(indices, f"env_method({method_name!r})")
        return [getattr(self.venv, method_name)(*method_args, **method_kwargs)] * self.num_envs

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(list(self._get_indices(indices)))
