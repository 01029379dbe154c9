"""What the Q-network learner costs: one batch of seeds flown on the main scenario with ``four``
and with ``full``, and its update step in numpy against PyTorch, measured in one run.

    python benchmarks/bench_dqn.py [--config config/config.yaml] [--seeds 8] [--slots 10000]
                                   [--pretrain-episodes 10] [--steps 300]

On the config's main scenario (its grid, users and channel), flies ``dqn`` for `--seeds` seeds
over the first `--slots` slots, with ``four`` at the one level H and with ``full`` at the
registered levels [100, 110, 120] m (docs/preregistration.md, "The paper's extension"), and
prints wall and CPU seconds and slots per second (a slot serves every seed of the batch). Then
times ``enhanced_dqn``'s pre-training for `--pretrain-episodes` episodes of
``pretrain.episode_slots`` slots (the registered 100 cost 100 / that times as much, printed as
such). Last, the network's update step alone (a minibatch of 32 per seed: the target network's
forward pass, the online one's forward and backward pass, Adam) over `--steps` steps, in the
package's numpy (float64, and float32 as the learner flies) and, if PyTorch is installed (the
``sb3`` extra), in PyTorch with the same shapes, in float64 and float32, on every core it is
given and on one.
"""

import argparse
import time

import numpy as np

from uavmaneuver.agents.dqn import QNetworkLearner
from uavmaneuver.agents.learning import QLearningParams
from uavmaneuver.agents.policies import simulate
from uavmaneuver.agents.qnetwork import Adam, NetworkParams, he_uniform, layer_sizes, td_loss_grad, td_targets
from uavmaneuver.core.streams import stream
from uavmaneuver.names import MAIN_SCENARIO
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel, expert_rates
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.scenario import build_scenario
from uavmaneuver.pipeline.configuration import scenario_section
from uavmaneuver.pipeline.validation import layered_config

LEVELS_M = [100, 110, 120]  # the registered levels of the extension


def timed(make):
    """(wall seconds, CPU seconds, result) of `make()`."""
    wall, cpu = time.perf_counter(), time.process_time()
    out = make()
    return time.perf_counter() - wall, time.process_time() - cpu, out


def flight(sc, channel, params, seeds, root_seed):
    env = Environment(sc, channel, range(seeds), root_seed, MAIN_SCENARIO)
    return timed(lambda: simulate(QNetworkLearner(sc, params), env, "dqn"))


def pretraining(sc, channel, params, expert, seeds, episodes, episode_slots):
    rates = expert_rates(sc, channel.snr_scale, expert, [0])[0]
    learner = QNetworkLearner(sc, params, NetworkParams(pretrain_episodes=episodes), rates, episode_slots)
    rngs = [stream(1, MAIN_SCENARIO, "enhanced_dqn", s) for s in range(seeds)]
    return timed(lambda: learner.start(rngs))


def numpy_steps(sizes, seeds, steps, rng, dtype):
    net = NetworkParams()
    online = he_uniform([np.random.default_rng(s) for s in range(seeds)], sizes, dtype)
    target, adam = online.copy(), Adam(online.shape, dtype=dtype)
    x, nx = rng.normal(size=(2, seeds, net.batch, sizes[0])).astype(dtype)
    a, r = rng.integers(0, sizes[-1], (seeds, net.batch)), rng.normal(size=(seeds, net.batch)).astype(dtype)

    def run():
        for _ in range(steps):
            y = td_targets(target, sizes, r, nx, 0.9, net.reward_scale)
            adam.update(online, td_loss_grad(online, sizes, x, a, y)[1])
    return timed(run)


def torch_steps(sizes, seeds, steps, rng, dtype):
    import torch

    def weights():
        out = []
        for fan_in, fan_out in zip(sizes[:-1], sizes[1:]):
            limit = np.sqrt(6 / fan_in)
            out += [torch.empty(seeds, fan_in, fan_out, dtype=dtype).uniform_(-limit, limit).requires_grad_(),
                    torch.zeros(seeds, 1, fan_out, dtype=dtype, requires_grad=True)]
        return out

    def forward(params, x):
        for j in range(0, len(params), 2):
            x = torch.baddbmm(params[j + 1], x, params[j])
            x = torch.relu(x) if j < len(params) - 2 else x
        return x

    online, target = weights(), [w.detach().clone() for w in weights()]
    opt = torch.optim.Adam(online, lr=1e-3, betas=(0.9, 0.999), eps=1e-8)
    x, nx = (torch.tensor(v, dtype=dtype) for v in rng.normal(size=(2, seeds, 32, sizes[0])))
    a, r = torch.tensor(rng.integers(0, sizes[-1], (seeds, 32, 1))), torch.tensor(rng.normal(size=(seeds, 32)), dtype=dtype)
    huber = torch.nn.HuberLoss(delta=1.0)

    def run():
        for _ in range(steps):
            with torch.no_grad():
                y = r / 10 + 0.9 * forward(target, nx).max(dim=2).values
            loss = huber(forward(online, x).gather(2, a)[..., 0], y)
            opt.zero_grad()
            loss.backward()
            opt.step()
    return timed(run)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", action="append", default=[])
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--slots", type=int, default=10_000)
    parser.add_argument("--pretrain-episodes", type=int, default=10)
    parser.add_argument("--steps", type=int, default=300)
    args = parser.parse_args()
    config = layered_config(*args.config)
    section, horizon = scenario_section(config, MAIN_SCENARIO)
    channel = SegmentedChannel.from_config(config["channel"])
    expert = ExpertModel.from_config(config["experts"]["plos"])
    params = QLearningParams(**config["learning"])
    slots = min(args.slots, horizon)
    sizes = {}
    for name, space in (("four", {}), ("full", {"maneuvers": "full", "altitudes_m": LEVELS_M})):
        sc = build_scenario({**section, **space}, slots, config["root_seed"], MAIN_SCENARIO)
        wall, cpu, out = flight(sc, channel, params, args.seeds, config["root_seed"])
        print(f"dqn, {name} ({sc.transitions()[0].shape[1]} moves, {len(sc.altitudes_m)} level(s)), {args.seeds} seeds "
              f"x {slots} slots: {wall:.1f} s wall, {cpu:.1f} CPU-s, {slots / wall:.0f} slots/s ({slots / cpu:.0f} per CPU-s); mean rate "
              f"{out['rate'].mean():.3f} bps/Hz")
        wall, cpu, _ = pretraining(sc, channel, params, expert, args.seeds, args.pretrain_episodes,
                                   int(config["pretrain"]["episode_slots"]))
        print(f"  enhanced_dqn's pre-training, {args.pretrain_episodes} episodes of {config['pretrain']['episode_slots']} "
              f"slots: {wall:.1f} s wall, {cpu:.1f} CPU-s (the registered 100: x{100 / args.pretrain_episodes:g})")
        sizes[name] = layer_sizes(2 * sc.n_users + 4, sc.transitions()[0].shape[1])
    rng = np.random.default_rng(0)
    for name, shape in sizes.items():
        print(f"update step, {name} network {shape}, {args.seeds} seeds:")
        for dtype in (np.float64, np.float32):  # the learner's is float32 (agents.dqn.DTYPE)
            wall, cpu, _ = numpy_steps(shape, args.seeds, args.steps, rng, dtype)
            print(f"  numpy {dtype.__name__}: {1e3 * wall / args.steps:.2f} ms wall ({1e3 * cpu / args.steps:.2f} CPU-ms)")
        try:
            import torch
        except ImportError:
            print("  PyTorch is not installed (the sb3 extra): no comparison")
            continue
        cores = torch.get_num_threads()
        for threads, dtype in ((cores, torch.float64), (cores, torch.float32), (1, torch.float64), (1, torch.float32)):
            torch.set_num_threads(threads)
            wall, cpu, _ = torch_steps(shape, args.seeds, args.steps, rng, dtype)
            print(f"  PyTorch {torch.__version__} {str(dtype).split('.')[-1]}, {threads} thread(s): "
                  f"{1e3 * wall / args.steps:.2f} ms wall ({1e3 * cpu / args.steps:.2f} CPU-ms)")
        torch.set_num_threads(cores)


if __name__ == "__main__":
    main()
