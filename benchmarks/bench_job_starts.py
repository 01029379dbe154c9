"""What a simulate job's start costs: the paper's seven designs on the main scenario, one process
per design (as the pipeline's simulate jobs run them) against all seven in one process.

The work is the same both ways: the same runs, the same seeds, the same inputs read from the same
files. What differs is how often a process starts, imports numpy, numba and the package, and
loads the compiled loops. The difference over the six starts saved is the start-up of one job
(without Snakemake's script preamble, which a pipeline job pays on top). Taken in turns, twice.

    python benchmarks/bench_job_starts.py                                         # config/test.yaml's
    python benchmarks/bench_job_starts.py --config config/config.yaml --seeds 32  # the default run's
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from cpu_time import children_cpu_s

from uavmaneuver import names
from uavmaneuver.agents.learning import QLearningParams, pretrain, pretrain_rng
from uavmaneuver.agents.oracle import expected_rates
from uavmaneuver.core.artifacts import save_npz
from uavmaneuver.core.streams import stream
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel
from uavmaneuver.physics.scenario import build_scenario
from uavmaneuver.pipeline import configuration as conf
from uavmaneuver.pipeline.validation import layered_config

#: The imports of workflow/scripts/simulate.py: what every simulate job loads before it works.
WORKER = """
import sys
import numpy as np
from uavmaneuver.core.artifacts import load_npz, save_npz
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.physics.scenario import Scenario
import json
folder, policies = sys.argv[1], sys.argv[2:]
spec = json.loads(open(f"{folder}/spec.json").read())
for policy in policies:
    expert = spec["expert_of"][policy]
    sc = Scenario.load(f"{folder}/scenario.npz")
    q0 = load_npz(f"{folder}/q0_{expert}.npz")[0]["q"] if policy.startswith("enhanced") else None
    expected = load_npz(f"{folder}/expected.npz")[0]["mean"] if policy in spec["clairvoyant"] else None
    out = run_policy(policy, sc, SegmentedChannel.from_config(spec["channel"]), np.arange(spec["seeds"]),
                     root_seed=spec["root_seed"], scenario_name="paper", params=spec["learning"], q0=q0,
                     expert=ExpertModel.from_config(spec["experts"][expert]) if expert != "none" else None,
                     expected=expected, chunk_slots=spec["chunk_slots"])
    save_npz(f"{folder}/run_{policy}.npz", out, {"policy": policy})
"""


def prepare(folder, config, seeds):
    """The inputs the seven simulate jobs read: scenario, pre-trained tables, expected rates."""
    root, channel = config["root_seed"], SegmentedChannel.from_config(config["channel"])
    sc = build_scenario(config["scenario"], config["horizon_slots"], root, names.MAIN_SCENARIO)
    sc.save(folder / "scenario.npz", {})
    experts, learning = conf.expert_sections(config), conf.learning_section(config)
    for expert in ("plos", "los"):
        q, _ = pretrain(sc, channel, ExpertModel.from_config(experts[expert]), QLearningParams(**learning),
                        config["pretrain"]["method"], config["pretrain"],
                        pretrain_rng(root, names.MAIN_SCENARIO, expert, names.PAPER_LEARNING_SET))
        save_npz(folder / f"q0_{expert}.npz", {"q": q}, {})
    mean, _ = expected_rates(sc, channel, stream(root, names.MAIN_SCENARIO, "expected_rate"),
                             int(config["oracle"]["mc_samples"]))
    save_npz(folder / "expected.npz", {"mean": mean}, {})
    spec = {"channel": config["channel"], "learning": learning, "experts": experts, "root_seed": root,
            "seeds": seeds, "chunk_slots": config["chunk_slots"],
            "expert_of": {p: names.DEFAULT_EXPERT[p] for p in names.POLICIES},
            "clairvoyant": list(names.CLAIRVOYANT)}  # the designs whose job reads the expected rates
    (folder / "spec.json").write_text(json.dumps(spec))
    return list(names.POLICIES)


def run_workers(folder, groups):
    """CPU seconds of one worker process per group of policies, one after another."""
    before = children_cpu_s()
    for policies in groups:
        subprocess.run([sys.executable, "-c", WORKER, str(folder), *policies], check=True,
                       env={**os.environ, "PYTHONWARNINGS": "ignore"})
    return children_cpu_s() - before


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--config", action="append", default=[], help="config files layered over config/config.yaml "
                        "(default: config/test.yaml)")
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    config = layered_config(*(args.config or [Path(__file__).resolve().parents[1] / "config" / "test.yaml"]))
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        policies = prepare(folder, config, args.seeds)
        run_workers(folder, [policies])  # compile the loops once, outside the timing
        separate, together = [], []
        for _ in range(args.repeats):
            separate.append(run_workers(folder, [[p] for p in policies]))
            together.append(run_workers(folder, [policies]))
    a, b = min(separate), min(together)
    print(f"{len(policies)} designs, {args.seeds} seeds, {config['horizon_slots']} slots (fastest of {args.repeats}, in turns)")
    print(f"one process per design: {a:.2f} CPU-s; all in one process: {b:.2f} CPU-s")
    print(f"start-up of one simulate job: {(a - b) / (len(policies) - 1):.2f} CPU-s; "
          f"share of the separate jobs' CPU: {(a - b) / a:.0%}")


if __name__ == "__main__":
    main()
