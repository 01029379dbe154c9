"""The report's generated LaTeX: setup table, claims table, number macros, figure path.

Every number the report's text quotes is defined here, from the config and the outputs.
"""
import os

import pandas as pd

import numpy as np

from uavmaneuver import tables
from uavmaneuver.artifacts import write_text
from uavmaneuver.channel import elevation_deg, los_probability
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
cities, regime, effects = config["cities"], pd.read_csv(i.regime_map), pd.read_csv(i.cities)
head = cities["families"][cities["headline"]]
headline = effects[effects.family == cities["headline"]].drop_duplicates("city")
plos = config["experts"]["plos"]
farthest = np.sqrt(2) * scenario["area_m"]  # corner to corner: the lowest elevation in the area
numbers.update({
    "NCities": cities["count"], "NCitySeeds": cities["seeds"], "HeadlineAlpha": head["alpha"],
    "HeadlineBetaPerKm": head["beta_per_km2"], "HeadlineHeightM": head.get("height_m", 0),
    "HeadlineLoSSharePct": 100 * headline.los_share.mean(),
    "HeadlineNoLoSTargetPct": 100 * headline.heuristic_no_los_share.mean(),
    "MapLevels": ", ".join(f"{a:g}" for a in cities["map"]["built_share"]), "MapCities": cities["map"]["count"],
    "MapSeeds": cities["map"]["seeds"],
    "PaperPLoSMinPct": 100 * float(los_probability(elevation_deg(farthest, scenario["uav_height_m"]), plos["C"], plos["D"])),
})
for cid, rows in regime.groupby("claim_id"):  # the paper's claims, level by level
    where = [f"{a:g}" for a, h in zip(rows.built_share, rows.holds) if str(h) == "True"]
    numbers[tables.macro_name("map", "holds", tables.claim_suffix(cid))] = ", ".join(where) or "none"
for policy, row in full.iterrows():
    numbers[tables.macro_name("avg", policy)] = row.throughput_bps_hz_mean
for policy, row in vs_oracle.iterrows():
    numbers[tables.macro_name("regret", "pct", policy)] = row.regret_pct_mean
write_text(out.params, tables.params_to_latex(
    config, caption=r"Setup of the run behind this report, generated from its configuration. "
                    r"Units are part of the key names.", label="tab:params"))
write_text(out.claims, tables.claims_to_latex(
    claims, caption=r"Claims decided over the city ensemble: pooled value, confidence interval over cities "
                    r"and seeds, seeds per city $n$, the share of cities on which the claim holds, and the "
                    r"verdict.", label="tab:claims", ci_level_pct=95))
illustrative = pd.read_csv(i.illustrative)
write_text(out.illustrative, tables.claims_to_latex(
    illustrative, caption=r"The same claims on the illustrative (hand-drawn) city alone: confidence intervals over "
                          r"its seeds.", label="tab:illustrative", ci_level_pct=95))
write_text(out.numbers, tables.numbers_to_latex(claims, numbers)
           + tables.numbers_to_latex(illustrative, prefix="Illus").split("\n", 1)[1])
relative = os.path.relpath(os.path.dirname(i.figures[0])).replace(os.sep, "/").rstrip("/") + "/"
write_text(out.paths, f"% Generated: where the report finds the figures.\n\\graphicspath{{{{{relative}}}}}\n")
log.info("report inputs: %d claims, %d numbers", len(claims), len(numbers))
