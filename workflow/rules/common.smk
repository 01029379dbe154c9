# Config validation, wildcard constraints, output paths and input functions shared by all rules.
from pathlib import Path

from snakemake.utils import validate

from uavmaneuver import configuration as conf
from uavmaneuver.artifacts import module_sources
from uavmaneuver.runs import DEFAULT_EXPERT
from uavmaneuver.policies import POLICIES, LEARNERS

validate(config, schema="../schemas/config.schema.yaml", set_default=True)
conf.check_config(config)  # semantic checks (cells, files, names): ValueError naming the key


localrules:
    all,
    aggregate,
    aggregate_study,
    figure,
    claims,
    paper_inputs,
    paper,


wildcard_constraints:
    scenario=r"[A-Za-z0-9.]+",
    expert=r"[A-Za-z0-9.]+",
    lset=r"[A-Za-z0-9.]+",
    policy="|".join(POLICIES),
    first=r"\d+",
    last=r"\d+",


MAIN = conf.MAIN_SCENARIO
STUDIES = config["studies"]
STUDY_SCENARIOS = conf.study_scenarios(config)
EXPERTS = conf.expert_sections(config)


def code(*modules):
    """The package source a step runs (its modules, what they import, and the step glue): a
    tracked input, so editing a module reruns exactly the steps that use it."""
    return module_sources("steps", *modules)


def run_files(scenario, policy, lset="paper", expert=None, n_seeds=None):
    """All seed-batch artifacts of one (scenario, learning set, policy, expert) run."""
    expert = expert or DEFAULT_EXPERT[policy]
    n_seeds = n_seeds or (config["seeds"] if scenario == MAIN else STUDIES["seeds"])
    return [
        f"results/runs/{scenario}/{lset}/{policy}/{expert}/seeds{first}-{last}.npz"
        for first, last in conf.seed_batches(n_seeds, config["seeds_per_job"])
    ]


def main_runs(policies, lset="paper"):
    return {p: run_files(MAIN, p, lset) for p in policies}
