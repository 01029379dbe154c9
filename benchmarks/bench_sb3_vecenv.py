"""Steps per CPU-second of the Stable-Baselines3 adapter against SB3's DummyVecEnv of single envs.

Both fly the same seeds with the same random actions on config/test.yaml, 8 sub-environments
(what examples/sb3_dqn.py trains on) for one episode each, taking turns --repeat times; each rate
is the fastest run, per second of this process's CPU time, so other load on the machine matters
little. Prints one line:

    adapter_steps_per_s=<float> dummy_vec_env_steps_per_s=<float> ratio=<float>

Needs the ``sb3`` extra. Usage: python benchmarks/bench_sb3_vecenv.py [--envs 8] [--repeat 3]
"""

import argparse
import time
from pathlib import Path

import gymnasium
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv

import uavmaneuver.gym
from uavmaneuver.gym.flight import load_config
from uavmaneuver.gym.sb3 import Sb3VecEnv

ROOT = Path(__file__).resolve().parents[1]


def steps_per_cpu_second(envs, actions):
    """Sub-environment steps per CPU-second of one seeded episode of `actions` (T, S)."""
    envs.seed(0)
    start = time.process_time()
    envs.reset()
    for a in actions:
        envs.step_async(a)
        envs.step_wait()
    return actions.size / (time.process_time() - start)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    config = load_config(ROOT / "config" / "test.yaml")
    adapter = Sb3VecEnv(args.envs, config=config, observation="flat")
    dummy = DummyVecEnv([lambda: gymnasium.make(uavmaneuver.gym.ENV_ID, config=config, observation="flat")
                         for _ in range(args.envs)])
    steps = adapter.venv.scenario.n_slots - 1
    actions = np.random.default_rng(0).integers(0, 5, (steps, args.envs))
    rates = {"adapter": [], "dummy": []}
    for _ in range(args.repeat):
        rates["adapter"].append(steps_per_cpu_second(adapter, actions))
        rates["dummy"].append(steps_per_cpu_second(dummy, actions))
    best = {k: max(v) for k, v in rates.items()}
    print(f"adapter_steps_per_s={best['adapter']:.0f} dummy_vec_env_steps_per_s={best['dummy']:.0f} "
          f"ratio={best['adapter'] / best['dummy']:.2f}")


if __name__ == "__main__":
    main()
