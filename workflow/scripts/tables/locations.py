"""UAV and user positions at chosen slots for one representative seed (fig3)."""
import numpy as np

from uavmaneuver.analysis.aggregate import locations_table
from uavmaneuver.core.artifacts import load_runs, write_table
from uavmaneuver.core.progress import log_to
from uavmaneuver.physics.scenario import Scenario

log_to(snakemake.log[0])
p = snakemake.params
runs = {policy: load_runs(snakemake.input[policy]) for policy in p.policies}
row = int(np.flatnonzero(next(iter(runs.values()))["seeds"] == p.seed)[0])
write_table(locations_table(Scenario.load(snakemake.input.scenario), runs, p.slots, row), snakemake.output[0])
