# Config checks, wildcard constraints, result paths and the helpers every rule uses.

import copy
import os
import re
import sys

from snakemake.utils import validate

from uavmaneuver.pipeline import configuration as conf
from uavmaneuver import names
from uavmaneuver.pipeline import validation
from uavmaneuver.agents.learning import FAIR_SUFFIX, fair_expert_key
from uavmaneuver.core.sources import code_digest, script_imports
from uavmaneuver.report.figure_names import INFERENCE_FIGURES, MANEUVER_FIGURES

# config/config.yaml is the base (Snakefile); --configfile files and --config values layer over it.
BASE_CONFIG = validation.read_yaml(f"{workflow.basedir}/config/config.yaml")
SCHEMA = validation.read_yaml(f"{workflow.basedir}/workflow/schemas/config.schema.yaml")
validation.coerce_strings(config, SCHEMA)
RUN = validation.run_name(copy.deepcopy(config), BASE_CONFIG)
validation.drop_removed_entries(config)
if (problem := validation.schema_error(config, SCHEMA)) is not None:
    raise ValueError(problem)
validation.add_plugins(config)  # the additive plug-in list joins `policies`
validation.check_alternatives(config)
sys.path.insert(
    0, workflow.basedir
)  # plug-in agents import from the repository root, like examples/
validate(config, schema="../schemas/config.schema.yaml", set_default=True)
for note in validation.fit_to_horizon(config):
    logger.info(f"config: {note}")
conf.check_config(
    config
)  # semantic checks (cells, files, names): ValueError naming the key
logger.info(f"run '{RUN}': results in results/{RUN}/")


def check_targets():
    """Stop at an unknown rule-like target with the valid ones (Snakemake's own error lists none).
    Called by the Snakefile once every rule exists; file targets are left to Snakemake.
    """
    import difflib

    from snakemake.cli import get_argument_parser

    try:
        args, _ = get_argument_parser().parse_known_args(sys.argv[1:])
    except (
        Exception,
        SystemExit,
    ):  # not a command line of ours (e.g. the API): nothing to check
        return
    known = sorted(r.name for r in workflow.rules)
    for target in args.targets or []:
        if target == "multiverse" and multiverse_unavailable() is not None:
            raise ValueError(
                f"the multiverse is not defined for this config: {multiverse_unavailable()}"
            )
        if not os.path.dirname(target) and "." not in target and target not in known:
            close = difflib.get_close_matches(target, known, n=3)
            hint = f" (did you mean {' or '.join(close)}?)" if close else ""
            raise ValueError(
                f"unknown target {target!r}{hint}; targets: {', '.join(known)}, "
                f"or a file under results/{RUN}/"
            )


def multiverse_unavailable():
    """Why this config has no multiverse (None if it has one): its readings are checked against
    the config's own values, which a layered config or --config may have changed. A multiverse
    section wrong in itself (a typo in a key path, one reading written twice) is an error of
    every run: every build of the DAG asks this (the Snakefile, paper.smk)."""
    from uavmaneuver.analysis.multiverse import Choices, MultiverseUnavailable

    try:
        Choices.from_config(config, SCHEMA)
    except MultiverseUnavailable as err:
        return str(err)
    return None


# User agents (name -> {"entry", "params"}), run like any policy; and the city ensemble's families
# (name -> (generator parameters, number of cities, seeds per city)).
PLUGINS = conf.plugin_policies(config)
CITIES = config["cities"]
FAMILIES = conf.city_families(config)


def results(path):
    """Where this run's artifacts go: results/<run>/..., so two configs never overwrite each other."""
    return f"results/{RUN}/{path}"


def logs(path):
    return f"logs/{RUN}/{path}"


def benchmarks(path):
    return f"benchmarks/{RUN}/{path}"


wildcard_constraints:
    scenario=r"[A-Za-z0-9.]+",
    expert=r"[A-Za-z0-9.]+",
    lset=r"[A-Za-z0-9.]+",
    policy="|".join(
        [*names.POLICIES, *names.FAIR_POLICIES, *names.NETWORK_LEARNERS, *PLUGINS]
    ),
    first=r"\d+",
    last=r"\d+",


MAIN = names.MAIN_SCENARIO
# Policies each figure and table shows: the registry's, then the plug-ins.
CONVERGENCE_POLICIES = names.CONVERGENCE_POLICIES + tuple(PLUGINS)
DURATION_POLICIES = names.DURATION_POLICIES + tuple(PLUGINS)
ALL_POLICIES = names.POLICIES + tuple(PLUGINS)
# Designs of the fairness table and fig7: the city ensemble's, the fair ones, the plug-ins.
FAIR_TABLE_POLICIES = names.CITY_POLICIES + names.FAIR_POLICIES + tuple(PLUGINS)
MAIN_FAIR_POLICIES = ALL_POLICIES + names.FAIR_POLICIES
MAIN_SCENARIO_FILE = results(f"scenarios/{MAIN}.npz")
STUDIES = config["studies"]
FIG = config["figures"]
EXPERTS = conf.expert_sections(config)
LEARNING_SETS = list(config["learning_sweep"])


def code(script, *modules, plugins=()):
    """A digest of the code a workflow script runs, as a rule's `code` param: the package modules
    its imports reach (uavmaneuver.core.sources), `modules` it loads at run time and the modules of the
    plug-in agents `plugins` (names) it runs, by content. Editing one of them reruns exactly the
    jobs that run it; the same code installed anywhere keeps the cache."""
    files = tuple(conf.plugin_source(PLUGINS[name]["entry"]) for name in plugins)
    script = f"{workflow.basedir}/workflow/scripts/{script}"
    return f"code sha256:{code_digest(script, *modules, files=files)}"


def run_files(
    scenario, policy, lset=names.PAPER_LEARNING_SET, expert=None, n_seeds=None
):
    """All seed-batch artifacts of one (scenario, learning set, policy, expert) run."""
    expert = expert or names.DEFAULT_EXPERT.get(policy, "none")
    n_seeds = n_seeds or (config["seeds"] if scenario == MAIN else STUDIES["seeds"])
    return [
        results(f"runs/{scenario}/{lset}/{policy}/{expert}/seeds{first}-{last}.npz")
        for first, last in conf.seed_batches(n_seeds, config["seeds_per_job"])
    ]


def main_runs(policies):
    """Named inputs: the main scenario's runs of each policy, by policy."""
    return {policy: run_files(MAIN, policy) for policy in policies}


# Every figure's name by target: the name registry's, the multiverse inference's, the extension's.
FIGURE_NAMES = {**names.FIGURES, **INFERENCE_FIGURES, **MANEUVER_FIGURES}


def figure_outputs(target):
    """PDF, PNG (in `snakemake --report`, with the caption named after the figure) and the CSV of
    exactly what is drawn."""
    name = FIGURE_NAMES[target]
    return {
        "pdf": results(f"figures/{name}.pdf"),
        "png": report(
            results(f"figures/{name}.png"),
            caption=f"../report/{name}.rst",
            category="Figures",
        ),
        "csv": results(f"figures/{name}.csv"),
    }


def figure_files(targets):
    return [
        results(f"figures/{FIGURE_NAMES[t]}.{ext}")
        for t in targets
        for ext in ("pdf", "png", "csv")
    ]


# --- simulate -----------------------------------------------------------------------------------


def simulate_inputs(w):
    """The scenario, and what the policy starts from."""
    learner = w.policy in names.LEARNERS + names.FAIR_LEARNERS
    inputs = {"scenario": results(f"scenarios/{w.scenario}.npz")}
    if learner and w.policy not in ("rl", "rl_fair"):
        reward = "symmetric_rate" if w.policy in names.FAIR_LEARNERS else "sum_rate"
        expert = fair_expert_key(w.expert, reward)
        inputs["q0"] = results(f"pretrain/{w.scenario}/{expert}/{w.lset}.npz")
    if w.policy in names.CLAIRVOYANT + (names.FAIR_ORACLE,):
        inputs["expected"] = results(f"expected/{w.scenario}.npz")
    return inputs


def simulate_code(w):
    """The code a simulation runs: the online learner is loaded only for learners, the Q-network
    only for its designs, a plug-in's module only for that plug-in, so editing one reruns only
    their jobs."""
    if w.policy in names.LEARNERS + names.FAIR_LEARNERS:
        return code("simulate.py", "online", "learning")
    if w.policy in names.NETWORK_LEARNERS:
        return code("simulate.py", "dqn")
    if w.policy in PLUGINS:
        return code("simulate.py", "plugins", plugins=[w.policy])
    return code("simulate.py")


# --- sensitivity studies: (value, policy, run files) per point ---------------------------------


def study_groups(study):
    """(value, policy, run files) for every point of a study; density pools its layouts."""
    n = STUDIES["seeds"]
    scenarios = conf.study_scenarios(config)
    if study == "mismatch":
        experts = [conf.mismatch_expert_name(C, D) for C, D in mismatch_grid()]
        return [
            (
                e,
                names.SHOWCASE_LEARNER,
                run_files(MAIN, names.SHOWCASE_LEARNER, expert=e, n_seeds=n),
            )
            for e in experts
        ]
    if study == "speed":
        values = zip(STUDIES["user_speed_m_per_slot"], scenarios["speed"])
    elif study == "users":
        values = zip(STUDIES["n_users"], scenarios["users"])
    else:  # density: the layouts of one density pooled
        d = STUDIES["density"]
        return [
            (
                v,
                p,
                [
                    f
                    for j in range(d["layouts"])
                    for f in run_files(f"density{v:g}layout{j}", p, n_seeds=n)
                ],
            )
            for v in d["fill_probability"]
            for p in STUDIES["policies"]
        ]
    return [
        (v, p, run_files(s, p, n_seeds=n))
        for v, s in values
        for p in STUDIES["policies"]
    ]


def mismatch_grid():
    grid = STUDIES["mismatch"]
    return [(C, D) for C in grid["C"] for D in grid["D"]]


def mismatch_reference():
    """The mismatch study's cell of the paper's expert (experts.plos), which every other cell is
    paired with; None when the grid does not hold it."""
    plos = config["experts"]["plos"]
    on_grid = (plos.get("C"), plos.get("D")) in mismatch_grid()
    return conf.mismatch_expert_name(plos["C"], plos["D"]) if on_grid else None


def study_files(study):
    return [f for _, _, files in study_groups(study) for f in files]


# --- notebooks ----------------------------------------------------------------------------------


def notebook_code(w):
    """What a notebook runs: the package modules it imports, and the renderer's."""
    renderer = script_imports(f"{workflow.basedir}/workflow/scripts/render_notebook.py")
    notebook = f"{workflow.basedir}/notebooks/{w.notebook}.py"
    return f"code sha256:{code_digest(notebook, *renderer)}"


# --- cities ---------------------------------------------------------------------------------------


def city_batches(family):
    """Batch artifacts of one family of cities: cities first..last of it, several per job."""
    return [
        results(f"cities/{family}/cities{first}-{last}.npz")
        for first, last in conf.seed_batches(
            FAMILIES[family][1], CITIES["cities_per_job"]
        )
    ]
