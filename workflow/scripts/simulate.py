"""Run one policy for one batch of seeds, vectorised across the seeds."""
import numpy as np

from uavmaneuver.agents.runs import run_policy
from uavmaneuver.core.artifacts import load_npz, provenance, save_npz
from uavmaneuver.core.progress import Progress, log, log_to
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel
from uavmaneuver.physics.scenario import Scenario

log_to(snakemake.log[0])
i, p, w = snakemake.input, snakemake.params, snakemake.wildcards
sc = Scenario.load(i.scenario)
q0 = load_npz(i.q0)[0]["q"] if "q0" in i.keys() else None
table = "symmetric_mean" if w.policy == "oracle_fair" else "mean"  # the fair oracle plans on the symmetric rate
expected = load_npz(i.expected)[0][table] if "expected" in i.keys() else None
expert = ExpertModel.from_config(p.expert) if p.expert else None
seeds = np.asarray(p.seeds)
channel, progress = SegmentedChannel.from_config(p.channel), Progress(f"{w.policy} on {w.scenario}", len(seeds))
if p.plugin:  # a user's agent (README, "Bring your own agent"), on the same seeds and channel draws
    import sys

    from uavmaneuver.agents.plugins import run_plugin

    sys.path.insert(0, ".")  # plug-ins import from the repository root, like examples/
    out = run_plugin(p.plugin["entry"], p.plugin["params"], sc, channel, seeds, root_seed=p.root_seed,
                     scenario_name=w.scenario, name=w.policy, offgrid_penalty=p.learning["offgrid_penalty"],
                     chunk_slots=p.chunk_slots, progress=progress)
else:
    out = run_policy(w.policy, sc, channel, seeds, root_seed=p.root_seed, scenario_name=w.scenario,
                     params=p.learning, q0=q0, expert=expert, expected=expected, chunk_slots=p.chunk_slots,
                     progress=progress, episode_slots=p.pretrain.get("episode_slots"))
log.info("%s on %s, seeds %d-%d: mean throughput %.4f bps/Hz", w.policy, w.scenario, seeds[0], seeds[-1],
         out["rate"].mean())
save_npz(snakemake.output[0], out, provenance(
    {"channel": p.channel, "learning": p.learning, "expert": p.expert, "root_seed": p.root_seed,
     "chunk_slots": p.chunk_slots, **({"plugin": p.plugin} if p.plugin else {}),
     **({"pretrain": p.pretrain} if p.pretrain else {})},
    policy=w.policy, scenario=w.scenario, lset=w.lset, expert=w.expert, seeds=seeds.tolist()))
