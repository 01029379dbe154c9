"""Report-side pipeline steps: tidy tables, claims, figures, the report's inputs, notebooks.

Nothing here simulates: every step reads run artifacts or tables and writes tables, figures or text.
"""

import time

import numpy as np

from .artifacts import write_text
from .steps import log, write_table


def runs_by_policy(paths_by_policy):
    from .runs import load_runs

    return {policy: load_runs(paths) for policy, paths in paths_by_policy.items()}


def aggregate_step(table, run_paths, options, output):
    """Build one tidy table (see the TABLES spec in workflow/rules/aggregate.smk)."""
    from . import aggregate
    from .learning import QLearningParams
    from .scenario import Scenario

    runs = runs_by_policy(run_paths)
    if table == "convergence":
        df = aggregate.convergence_table(runs, options["window"], options["stride"])
    elif table == "duration":
        df = aggregate.duration_table(runs, options["durations"])
    elif table == "regret":
        df = aggregate.regret_table(runs)
    elif table == "learning":
        df = aggregate.learning_table(runs, {k: QLearningParams(**v) for k, v in options["learning"].items()})
    elif table == "locations":
        sc = Scenario.load(options["scenario_path"])
        row = int(np.flatnonzero(next(iter(runs.values()))["seeds"] == options["seed"])[0])
        df = aggregate.locations_table(sc, runs, options["slots"], row)
    elif table == "occupancy":
        sc = Scenario.load(options["scenario_path"])
        df = aggregate.occupancy_table(sc, runs[options["policy"]], options["from_slot"])
    else:
        raise ValueError(f"unknown aggregate table {table!r}")
    write_table(df, output)


def study_step(study, groups, parameter, values_cd, output):
    """Average throughput per study point; a point may pool several layouts' runs."""
    from . import aggregate
    from .runs import load_runs

    parts = [(value, policy, load_runs(paths)) for value, policy, paths in groups]
    df = aggregate.study_table(study, parameter, parts)
    if study == "mismatch":
        df["C"], df["D"] = [c for c, _ in values_cd], [d for _, d in values_cd]
    write_table(df, output)


def claims_step(inputs, sweep_inputs, durations, claims_cfg, root_seed, n_users, outputs):
    from .claims import evaluate_claims
    from .streams import stream
    from .tables import claims_to_latex, claims_to_markdown

    runs = runs_by_policy(inputs)
    sweep = runs_by_policy(sweep_inputs)
    df = evaluate_claims(runs, sweep, durations, claims_cfg, stream(root_seed, "claims", "bootstrap"), n_users)
    write_table(df, outputs["csv"])
    write_text(outputs["md"], claims_to_markdown(df))
    write_text(outputs["tex"], claims_to_latex(df))
    log.info("claims: %d of %d hold", int(df.holds.sum()), len(df))


def figure_step(kind, table_paths, params, outputs):
    """Draw one figure from its aggregate table(s); also write the CSV of exactly what is drawn."""
    import pandas as pd

    from . import plotting
    from .scenario import Scenario

    tables = {k: pd.read_csv(v) for k, v in table_paths.items()}
    sc = Scenario.load(params["scenario_path"]) if "scenario_path" in params else None
    data = tables.get("table")  # what is plotted, written next to the figure (setup builds its own)
    if kind == "setup":
        fig = plotting.fig_setup(sc, params["los_slot"])
        k = np.arange(sc.n_users)
        los_user, los_cell = np.nonzero(sc.los[params["los_slot"]])  # (user, cell) pairs in LoS
        data = pd.concat([
            pd.DataFrame({"item": "building", "x_m": sc.buildings[:, 0], "y_m": sc.buildings[:, 1],
                          "x2_m": sc.buildings[:, 2], "y2_m": sc.buildings[:, 3], "value": sc.buildings[:, 4]}),
            pd.DataFrame({"item": "user_start", "x_m": sc.users_xy[0, :, 0], "y_m": sc.users_xy[0, :, 1], "value": k}),
            pd.DataFrame({"item": "user_end", "x_m": sc.users_xy[-1, :, 0], "y_m": sc.users_xy[-1, :, 1], "value": k}),
            pd.DataFrame({"item": "los_cell_user", "x_m": sc.grid.centres[los_cell, 0],
                          "y_m": sc.grid.centres[los_cell, 1], "value": los_user}),
            pd.DataFrame({"item": "uav_start", "x_m": [sc.grid.centres[sc.start_cell, 0]],
                          "y_m": [sc.grid.centres[sc.start_cell, 1]], "value": [0]}),
        ], ignore_index=True)
    elif kind == "convergence":
        fig = plotting.fig_convergence(data, params["policies"])
    elif kind == "locations":
        fig = plotting.fig_locations(sc, data, tables["occupancy"], params["occupancy_policy"])
    elif kind == "duration":
        fig = plotting.fig_duration(data, params["policies"])
    elif kind == "learning":
        fig = plotting.fig_learning(data)
    elif kind == "regret":
        fig = plotting.fig_regret(data)
    elif kind == "mismatch":
        fig = plotting.fig_mismatch(data)
    elif kind == "study":
        fig = plotting.fig_study(data, params["xlabel"])
    else:
        raise ValueError(f"unknown figure kind {kind!r}")
    write_table(data, outputs["csv"])
    plotting.save_figure(fig, outputs["pdf"], outputs["png"])


def paper_inputs_step(claims_csv, scenario_path, duration_csv, regret_csv, config, n_figures, figures_dir, outputs):
    """The report's generated LaTeX: setup table, claims table, number macros, figure path.

    Every number the report's text quotes is defined here, from the config and the outputs.
    """
    import os

    import pandas as pd

    from . import tables
    from .configuration import n_users
    from .scenario import Scenario

    claims = pd.read_csv(claims_csv)
    sc = Scenario.load(scenario_path)
    duration = pd.read_csv(duration_csv)
    full = duration[duration.duration_slots == duration.duration_slots.max()].set_index("policy")
    regret = pd.read_csv(regret_csv)
    vs_oracle = regret[regret.reference == "oracle"].set_index("policy")
    scenario, learning, channel = config["scenario"], config["learning"], config["channel"]
    numbers = {
        "NSeeds": config["seeds"], "HorizonSlots": config["horizon_slots"], "NFigures": n_figures,
        "CILevelPct": 95, "NUsers": n_users(config), "UavHeightM": scenario["uav_height_m"],
        "AreaSizeM": scenario["area_m"], "GridCells": scenario["grid_cells"], "StepM": scenario["step_m"],
        "NBuildings": len(sc.buildings), "BuildingHeightM": float(sc.buildings[:, 4].max()) if len(sc.buildings) else 0,
        "TxPowerDbm": channel["tx_power_dbm"], "NoiseDbm": channel["noise_dbm"],
        "LearningRate": learning["alpha"], "Discount": learning["gamma"], "EpsilonInit": learning["epsilon"],
        "EpsilonDecay": learning["epsilon_decay_per_slot"], "LoSSharePct": 100 * sc.los_fraction(),
        "StudySeeds": config["studies"]["seeds"], "StudyHorizonSlots": config["studies"]["horizon_slots"],
    }
    for policy, row in full.iterrows():
        numbers[tables.macro_name("avg", policy)] = row.throughput_bps_hz_mean
    for policy, row in vs_oracle.iterrows():
        numbers[tables.macro_name("regret", "pct", policy)] = row.regret_pct_mean
    write_text(outputs["params"], tables.params_to_latex(
        config, caption=r"Setup of the run behind this report, generated from its configuration. "
                        r"Units are part of the key names.", label="tab:params"))
    write_text(outputs["claims"], tables.claims_to_latex(
        claims, caption=r"Claims checked on our scenario: measured value, confidence interval over "
                        r"seeds, number of seeds $n$ and verdict.", label="tab:claims", ci_level_pct=95))
    write_text(outputs["numbers"], tables.numbers_to_latex(claims, numbers))
    relative = os.path.relpath(figures_dir).replace(os.sep, "/").rstrip("/") + "/"
    write_text(outputs["paths"], f"% Generated: where the report finds the figures.\n\\graphicspath{{{{{relative}}}}}\n")
    log.info("report inputs: %d claims, %d numbers", len(claims), len(numbers))


def notebook_step(source, html, root, timeout_s=600):
    """Execute a jupytext notebook against the pipeline's outputs and render it to HTML.

    Cell ids are numbered and timings are not recorded, so the same inputs give the same bytes.
    """
    import os
    from pathlib import Path

    import jupytext
    import nbconvert
    from nbclient import NotebookClient

    nb = jupytext.read(source)
    for i, cell in enumerate(nb.cells):
        cell["id"] = f"cell-{i}"
    os.environ["UAVMANEUVER_ROOT"] = str(Path(root).resolve())
    t0 = time.perf_counter()
    NotebookClient(nb, timeout=timeout_s, kernel_name="python3", record_timing=False,
                   resources={"metadata": {"path": str(Path(source).parent)}}).execute()
    body, _ = nbconvert.HTMLExporter().from_notebook_node(nb)
    write_text(html, body)
    log.info("rendered %s in %.1f s", source, time.perf_counter() - t0)
