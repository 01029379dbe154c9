"""Simulation-side pipeline steps: scenario, expected rates, pre-training, one policy's run.

Each step logs progress, and writes its output atomically together with the provenance of what
produced it. Steps import what they use locally: each rule tracks only those modules' sources
(workflow/rules/common.smk), and a process imports no more than its step needs.
"""

import time

import numpy as np

from .artifacts import load_npz, provenance, save_npz
from .steps import Progress, log


def scenario_step(section, horizon_slots, root_seed, name, output):
    from .scenario import build_scenario

    t0 = time.perf_counter()
    sc = build_scenario(section, horizon_slots, root_seed, name, progress=Progress(f"LoS flags of {name}"))
    log.info("scenario %s: %d slots, %d users, %d buildings, LoS fraction %.3f (%.1f s)",
             name, sc.n_slots, sc.n_users, len(sc.buildings), sc.los_fraction(), time.perf_counter() - t0)
    sc.save(output, provenance({"scenario": section, "horizon_slots": horizon_slots, "root_seed": root_seed,
                                "name": name}))


def expected_step(scenario_path, channel_cfg, mc_samples, root_seed, name, output):
    from .channel import SegmentedChannel
    from .oracle import expected_rates
    from .scenario import Scenario
    from .streams import stream

    sc = Scenario.load(scenario_path)
    t0 = time.perf_counter()
    mean, stderr = expected_rates(sc, SegmentedChannel.from_config(channel_cfg),
                                  stream(root_seed, name, "expected_rate"), int(mc_samples),
                                  progress=Progress(f"expected rates of {name}"))
    log.info("expected rates %s: M=%d, standard error max %.4f, mean %.4f bps/Hz (%.1f s)",
             name, mc_samples, stderr.max(), stderr.mean(), time.perf_counter() - t0)
    save_npz(output, {"mean": mean, "stderr_max": np.float64(stderr.max()), "stderr_mean": np.float64(stderr.mean())},
             provenance({"channel": channel_cfg, "mc_samples": mc_samples, "root_seed": root_seed, "name": name}))


def pretrain_step(scenario_path, channel_cfg, expert_cfg, learning_cfg, pretrain_cfg, root_seed, name,
                  expert_name, set_name, output):
    from .channel import ExpertModel, SegmentedChannel
    from .learning import QLearningParams
    from .runs import pretrain, pretrain_rng
    from .scenario import Scenario

    sc = Scenario.load(scenario_path)
    params = QLearningParams(**learning_cfg)
    t0 = time.perf_counter()
    q, info = pretrain(sc, SegmentedChannel.from_config(channel_cfg), ExpertModel.from_config(expert_cfg), params,
                       pretrain_cfg["method"], pretrain_cfg, pretrain_rng(root_seed, name, expert_name, set_name))
    log.info("pre-trained %s/%s/%s: %s (%.1f s)", name, expert_name, set_name, info, time.perf_counter() - t0)
    save_npz(output, {"q": q}, provenance({"expert": expert_cfg, "learning": learning_cfg, "pretrain": pretrain_cfg,
                                           "info": info, "scenario": name}))


def simulate_step(inputs, policy, seeds, channel_cfg, learning_cfg, expert_cfg, root_seed, name, chunk_slots, output):
    from .channel import ExpertModel, SegmentedChannel
    from .learning import QLearningParams
    from .runs import run_policy
    from .scenario import Scenario

    sc = Scenario.load(inputs["scenario"])
    q0 = load_npz(inputs["q0"])[0]["q"] if "q0" in inputs else None
    expected = load_npz(inputs["expected"])[0]["mean"] if "expected" in inputs else None
    expert = ExpertModel.from_config(expert_cfg) if expert_cfg else None
    seeds = np.asarray(seeds)
    out = run_policy(policy, sc, SegmentedChannel.from_config(channel_cfg), seeds, root_seed=root_seed,
                     scenario_name=name, params=QLearningParams(**learning_cfg), q0=q0, expert=expert,
                     expected=expected, chunk_slots=chunk_slots, progress=Progress(f"{policy} on {name}", len(seeds)))
    log.info("%s on %s, seeds %d-%d: mean throughput %.4f bps/Hz", policy, name, seeds[0], seeds[-1], out["rate"].mean())
    save_npz(output, out, provenance({"policy": policy, "seeds": seeds.tolist(), "channel": channel_cfg,
                                      "learning": learning_cfg, "expert": expert_cfg, "root_seed": root_seed,
                                      "scenario": name, "chunk_slots": chunk_slots}))
