"""The report's generated LaTeX: setup table, claims table, number macros, figure path.

Every number the report's text quotes is defined here, from the config and the outputs.
"""
import os

import pandas as pd

from uavmaneuver import tables
from uavmaneuver.artifacts import write_text
from uavmaneuver.configuration import n_users
from uavmaneuver.progress import log, log_to
from uavmaneuver.scenario import Scenario

log_to(snakemake.log[0])
i, config, out = snakemake.input, snakemake.params.config, snakemake.output
claims = pd.read_csv(i.claims)
sc = Scenario.load(i.scenario)
duration = pd.read_csv(i.duration)
full = duration[duration.duration_slots == duration.duration_slots.max()].set_index("policy")
regret = pd.read_csv(i.regret)
vs_oracle = regret[regret.reference == "oracle"].set_index("policy")
scenario, learning, channel = config["scenario"], config["learning"], config["channel"]
numbers = {
    "NSeeds": config["seeds"], "HorizonSlots": config["horizon_slots"], "NFigures": len(i.figures),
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
write_text(out.params, tables.params_to_latex(
    config, caption=r"Setup of the run behind this report, generated from its configuration. "
                    r"Units are part of the key names.", label="tab:params"))
write_text(out.claims, tables.claims_to_latex(
    claims, caption=r"Claims checked on our scenario: measured value, confidence interval over "
                    r"seeds, number of seeds $n$ and verdict.", label="tab:claims", ci_level_pct=95))
write_text(out.numbers, tables.numbers_to_latex(claims, numbers))
relative = os.path.relpath(os.path.dirname(i.figures[0])).replace(os.sep, "/").rstrip("/") + "/"
write_text(out.paths, f"% Generated: where the report finds the figures.\n\\graphicspath{{{{{relative}}}}}\n")
log.info("report inputs: %d claims, %d numbers", len(claims), len(numbers))
