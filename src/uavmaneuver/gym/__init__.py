"""Gymnasium environments over the paper's simulation (needs the ``gym`` extra).

Importing this module registers ``uavmaneuver/UavNoma-v0`` (:data:`ENV_ID`): ``gymnasium.make``
gives :class:`UavNomaEnv`, one seed per episode (under a ``TimeLimit`` of its N - 1 steps, so
``env.spec.max_episode_steps`` is the config's episode length), and ``gymnasium.make_vec(...,
vectorization_mode="vector_entry_point")`` gives :class:`UavNomaVectorEnv`, a batch of seeds
stepped at once. Both fly the pipeline's channel draws: seed s here is seed s of every run, and
any maneuver set at any altitude levels (``maneuvers=``, ``altitudes_m=``, or the config's
``scenario`` keys), with the pipeline's moves.
:mod:`uavmaneuver.gym.sb3` (imported only when asked for: it needs the ``sb3`` extra) makes the
batch a Stable-Baselines3 ``VecEnv``.
"""

import gymnasium

from .uav_noma import UavNomaEnv
from .uav_noma_vector import UavNomaVectorEnv

__all__ = ["ENV_ID", "UavNomaEnv", "UavNomaVectorEnv"]

ENV_ID = "uavmaneuver/UavNoma-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="uavmaneuver.gym.uav_noma:make_env",
                       vector_entry_point="uavmaneuver.gym.uav_noma_vector:UavNomaVectorEnv")
