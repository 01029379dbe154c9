"""Average throughput of the showcase learner under each learning-parameter set (fig5)."""
from uavmaneuver.agents.learning import QLearningParams
from uavmaneuver.analysis.aggregate import learning_table
from uavmaneuver.core.artifacts import load_runs, write_table
from uavmaneuver.core.progress import log_to

log_to(snakemake.log[0])
sets = snakemake.params.learning
runs = {name: load_runs(snakemake.input[name]) for name in sets}
write_table(learning_table(runs, {name: QLearningParams(**values) for name, values in sets.items()}),
            snakemake.output[0])
