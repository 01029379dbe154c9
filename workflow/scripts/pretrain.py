"""Pre-train an enhanced learner's Q-table on an expert model (paper Section III-B)."""
import time

from uavmaneuver.agents.learning import QLearningParams, pretrain, pretrain_rng
from uavmaneuver.core.artifacts import provenance, save_npz
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel
from uavmaneuver.physics.scenario import Scenario

log_to(snakemake.log[0])
p, w = snakemake.params, snakemake.wildcards
sc = Scenario.load(snakemake.input.scenario)
t0 = time.perf_counter()
q, info = pretrain(sc, SegmentedChannel.from_config(p.channel), ExpertModel.from_config(p.expert),
                   QLearningParams(**p.learning), p.pretrain["method"], p.pretrain,
                   pretrain_rng(p.root_seed, w.scenario, w.expert, w.lset), p.reward)
log.info("pre-trained %s/%s/%s: %s (%.1f s)", w.scenario, w.expert, w.lset, info, time.perf_counter() - t0)
save_npz(snakemake.output[0], {"q": q}, {**provenance(
    {"channel": p.channel, "expert": p.expert, "learning": p.learning, "pretrain": p.pretrain,
     "root_seed": p.root_seed, "reward": p.reward}, scenario=w.scenario, expert=w.expert, lset=w.lset),
    "info": info})
