"""Expected rate of every (slot, cell), the table the clairvoyant references plan on; with
`symmetric` (the scenarios the fair oracle flies) also the expected symmetric rate, from the same
draws (it costs several times the sum rate's table, so other scenarios skip it)."""
import time

import numpy as np

from uavmaneuver.agents.oracle import expected_rates
from uavmaneuver.core.artifacts import provenance, save_npz
from uavmaneuver.core.progress import Progress, log, log_to
from uavmaneuver.core.streams import stream
from uavmaneuver.physics.channel import SegmentedChannel
from uavmaneuver.physics.scenario import Scenario

log_to(snakemake.log[0])
p, name = snakemake.params, snakemake.wildcards.scenario
sc = Scenario.load(snakemake.input.scenario)
t0 = time.perf_counter()
mean, stderr, *fair = expected_rates(sc, SegmentedChannel.from_config(p.channel),
                                     stream(p.root_seed, name, "expected_rate"), int(p.mc_samples),
                                     progress=Progress(f"expected rates of {name}"), symmetric=p.symmetric)
log.info("expected rates %s: M=%d, standard error max %.4f, mean %.4f bps/Hz (%.1f s)",
         name, p.mc_samples, stderr.max(), stderr.mean(), time.perf_counter() - t0)
save_npz(snakemake.output[0],
         {"mean": mean, **{"symmetric_mean": table for table in fair}, "stderr_max": np.float64(stderr.max()),
          "stderr_mean": np.float64(stderr.mean())},
         provenance({"channel": p.channel, "oracle": {"mc_samples": p.mc_samples}, "root_seed": p.root_seed},
                    scenario=name, symmetric=bool(p.symmetric)))
