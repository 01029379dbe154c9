# Config validation, wildcard constraints, result paths and the helpers every rule uses.

from snakemake.utils import validate

from uavmaneuver import configuration as conf
from uavmaneuver import names
from uavmaneuver.sources import script_sources

validate(config, schema="../schemas/config.schema.yaml", set_default=True)
conf.check_config(
    config
)  # semantic checks (cells, files, names): ValueError naming the key


wildcard_constraints:
    scenario=r"[A-Za-z0-9.]+",
    expert=r"[A-Za-z0-9.]+",
    lset=r"[A-Za-z0-9.]+",
    policy="|".join(names.POLICIES),
    first=r"\d+",
    last=r"\d+",


MAIN = names.MAIN_SCENARIO
MAIN_SCENARIO_FILE = f"results/scenarios/{MAIN}.npz"
STUDIES = config["studies"]
FIG = config["figures"]
EXPERTS = conf.expert_sections(config)
LEARNING_SETS = list(config["learning_sweep"])


def code(script, *modules):
    """The package source a workflow script runs, as tracked inputs: the modules its imports
    reach (uavmaneuver.sources) and `modules` it loads at run time. Editing a module then reruns
    exactly the jobs that run it."""
    return list(
        script_sources(f"{workflow.basedir}/workflow/scripts/{script}", *modules)
    )


def run_files(
    scenario, policy, lset=names.PAPER_LEARNING_SET, expert=None, n_seeds=None
):
    """All seed-batch artifacts of one (scenario, learning set, policy, expert) run."""
    expert = expert or names.DEFAULT_EXPERT[policy]
    n_seeds = n_seeds or (config["seeds"] if scenario == MAIN else STUDIES["seeds"])
    return [
        f"results/runs/{scenario}/{lset}/{policy}/{expert}/seeds{first}-{last}.npz"
        for first, last in conf.seed_batches(n_seeds, config["seeds_per_job"])
    ]


def main_runs(policies):
    """Named inputs: the main scenario's runs of each policy, by policy."""
    return {policy: run_files(MAIN, policy) for policy in policies}


def figure_outputs(target):
    """PDF, PNG (in `snakemake --report`, with the caption named after the figure) and the CSV of
    exactly what is drawn."""
    name = names.FIGURES[target]
    return {
        "pdf": f"results/figures/{name}.pdf",
        "png": report(
            f"results/figures/{name}.png",
            caption=f"../report/{name}.rst",
            category="Figures",
        ),
        "csv": f"results/figures/{name}.csv",
    }


def figure_files(targets):
    return [
        f"results/figures/{names.FIGURES[t]}.{ext}"
        for t in targets
        for ext in ("pdf", "png", "csv")
    ]


# --- simulate -----------------------------------------------------------------------------------


def simulate_inputs(w):
    """The scenario, what the policy starts from, and the code it runs: the online learner is
    loaded only for learners, so editing it reruns only their jobs."""
    learner = w.policy in names.LEARNERS
    inputs = {
        "scenario": f"results/scenarios/{w.scenario}.npz",
        "code": code("simulate.py", *(["online", "learning"] if learner else [])),
    }
    if learner and w.policy != "rl":
        inputs["q0"] = f"results/pretrain/{w.scenario}/{w.expert}/{w.lset}.npz"
    if w.policy in names.CLAIRVOYANT:
        inputs["expected"] = f"results/expected/{w.scenario}.npz"
    return inputs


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


def study_files(study):
    return [f for _, _, files in study_groups(study) for f in files]


# --- notebooks ----------------------------------------------------------------------------------


def notebook_code(w):
    """What a notebook runs: the package modules it imports, and the renderer's."""
    notebook = script_sources(f"{workflow.basedir}/notebooks/{w.notebook}.py")
    return sorted({*notebook, *code("render_notebook.py")})
