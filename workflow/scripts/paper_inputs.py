"""The report's generated LaTeX: setup table, claims and definitions tables, macros, figure path.

Every number and every verdict word the report's text quotes is defined here, from the config
and the outputs, with its wording chosen by the data (uavmaneuver.report: macros, phrases, report_tables,
multiverse_text).
"""
import os

import numpy as np

from uavmaneuver import names
from uavmaneuver.core.artifacts import read_table, write_text
from uavmaneuver.core.progress import log, log_to
from uavmaneuver.ensembles.studies import changes_phrase, mixed_phrase
from uavmaneuver.physics.channel import elevation_deg, los_probability
from uavmaneuver.physics.scenario import Scenario
from uavmaneuver.pipeline.configuration import n_users
from uavmaneuver.report import decline_text, design_text, maneuver_text, multiverse_text, phrases, report_tables
from uavmaneuver.report import report_verdicts
from uavmaneuver.report import study_findings, why
from uavmaneuver.report.claim_labels import claim_suffix, macro_name
from uavmaneuver.report.macros import claim_macros, macros_to_latex
from uavmaneuver.report.render import latex_escape

log_to(snakemake.log[0])
i, p, out = snakemake.input, snakemake.params, snakemake.output
config, durations = p.config, [int(n) for n in p.durations]
claims, illustrative = read_table(i.claims, dtype={"claim_id": str}), read_table(i.illustrative, dtype={"claim_id": str})
sc = Scenario.load(i.scenario)
duration = read_table(i.duration)
full = duration[duration.duration_slots == duration.duration_slots.max()].set_index("policy")
regret = read_table(i.regret)
vs_oracle = regret[regret.reference == "oracle"].set_index("policy")
scenario, learning, channel = config["scenario"], config["learning"], config["channel"]
numbers = {
    "NSeeds": config["seeds"], "HorizonSlots": config["horizon_slots"],
    "CILevelPct": 95, "NUsers": n_users(config), "UavHeightM": scenario["uav_height_m"],
    "AreaSizeM": scenario["area_m"], "GridCells": scenario["grid_cells"], "StepM": scenario["step_m"],
    "BuildingHeightM": float(sc.buildings[:, 4].max()) if len(sc.buildings) else 0,
    "EpsilonInit": learning["epsilon"],
    "LoSSharePct": 100 * sc.los_fraction(),
}
cities, regime, effects = config["cities"], read_table(i.regime_map), read_table(i.cities)
regime["claim_id"] = regime.claim_id.astype(str)
head = cities["families"][cities["headline"]]
headline = effects[effects.family == cities["headline"]].drop_duplicates("city")
plos = config["experts"]["plos"]
farthest = np.sqrt(2) * scenario["area_m"]  # corner to corner: the lowest elevation in the area
levels = sorted(regime.built_share.unique())
numbers.update({
    "NCities": cities["count"], "NCitySeeds": cities["seeds"], "HeadlineAlpha": head["alpha"],
    "HeadlineHeightM": head.get("height_m", 0),
    "HeadlineLoSSharePct": 100 * headline.los_share.mean(),
    "HeadlineNoLoSTargetPct": 100 * headline.heuristic_no_los_share.mean(),
    "MapSizes": phrases.map_sizes_phrase(regime, {cities["map"]["count"]: cities["map"]["seeds"],
                                             cities["count"]: cities["seeds"]}),
    "PaperPLoSC": plos["C"], "PaperPLoSD": plos["D"],
    "PaperPLoSMinPct": 100 * float(los_probability(elevation_deg(farthest, scenario["uav_height_m"]), plos["C"], plos["D"])),
})
for cid, rows in regime.groupby("claim_id"):  # the paper's claims, level by level
    held = rows.built_share[rows.verdict == "holds"]
    numbers[f"MapHolds{claim_suffix(cid)}"] = phrases.levels_phrase(held, levels)
for policy, row in full.iterrows():
    numbers[macro_name("avg", policy)] = row.throughput_bps_hz_mean
for policy, row in vs_oracle.iterrows():
    numbers[macro_name("regret", "pct", policy)] = row.regret_pct_mean
numbers["LocationsPhrase"] = phrases.locations_phrase(read_table(i.locations), names.UAV_WORDS)
numbers["EnsembleRegretPhrase"] = phrases.regret_phrase(claims, "oracle", {})
numbers["IllusAgreePhrase"] = phrases.agreement_phrase(claims, illustrative)
numbers["NLearningSets"] = len(config["learning_sweep"])
# The slot at which the exploration probability epsilon exp(-decay n) falls to 1 %.
numbers["EpsilonOnePctSlot"] = int(np.ceil(np.log(learning["epsilon"] / 0.01) / learning["epsilon_decay_per_slot"]))
causal = [q for q in (*names.POLICIES, *names.CITY_LEARNERS) if q not in names.CLAIRVOYANT]
# The studies: what each changes beside its own parameter (config), what it found (its table, paired).
study_tables = {study: read_table(path) for study, path in zip(p.studies, i.studies)}
numbers["StudiesScopePhrase"] = study_findings.studies_scope_phrase(study_tables)
numbers["StudiesMixedPhrase"] = latex_escape(mixed_phrase(config, list(study_tables)))
for study, table in study_tables.items():
    numbers[macro_name("study", "finding", study)] = latex_escape(
        study_findings.study_finding(table, causal, names.STUDIES[study]))
    numbers[macro_name("study", "changes", study)] = latex_escape(changes_phrase(config, study))
# Every user's rate (ours): the fairness table of the headline ensemble.
fair = read_table(i.fairness)
numbers["FairSharePhraseFair"] = phrases.fairness_phrase(fair, "equal_share_ratio", names.FAIR_POLICIES)
numbers["FairJainPhrase"] = phrases.fairness_phrase(fair, "jain_index", ["rl", *names.FAIR_LEARNERS])
numbers["FairSumRatePhrase"] = phrases.fairness_phrase(fair, "sum_rate", [*names.FAIR_COUNTERPART.values(), *names.FAIR_LEARNERS])
# Every design against every other over the headline cities (registered wording, design_text).
numbers["DesignsPhrase"] = latex_escape(design_text.designs_sentences(read_table(i.interquartile_mean),
                                                                      read_table(i.improvement)))
# The paper's extension (ours): every design under four and under full, and claims M1-M5 as a verdict list.
extension = read_table(i.maneuver_designs)
numbers.update({
    "ManeuverScopePhrase": latex_escape(maneuver_text.scope_sentence(extension, config["maneuvers"]["altitudes_m"])),
    "ManeuverRegretPhrase": latex_escape(maneuver_text.regret_sentence(extension)),
    "ManeuverAltitudePhrase": latex_escape(maneuver_text.altitude_sentence(extension)),
})
write_text(out.maneuvers, report_verdicts.verdict_paragraph(read_table(i.maneuver_claims, dtype={"claim_id": str}),
                                                           maneuver_text.cities_scope(extension)))
# The multiverse: would the verdicts survive another reading of the original? Where this config has one.
mv = config["multiverse"]
if p.multiverse_absent is None:
    from uavmaneuver.analysis.multiverse import Choices

    robustness, specs, choices = read_table(i.robustness), read_table(i.specifications), Choices.parse(mv)
    numbers.update({
        "MvNChoices": len(choices.simulation), "MvNAnalysis": len(choices.analysis),
        "MvChoicesPhrase": multiverse_text.choices_phrase(choices.simulation), "MvAnalysisPhrase": multiverse_text.choices_phrase(choices.analysis),
        "MvNReadings": sum(len(v) for v in choices.readings.values()),
        "MvNJoint": mv["joint"]["samples"], "MvJointCities": mv["joint"]["cities"], "MvJointSeeds": mv["joint"]["seeds"],
        "MvFreshCities": mv["favourable"]["cities"], "MvFreshSeeds": mv["favourable"]["seeds"],
        "MvFavourablePhrase": multiverse_text.favourable_phrase(specs, robustness, claims, [*choices.simulation, *choices.analysis]),
        "MvOursPhrase": multiverse_text.ours_robustness_phrase(robustness, claims),
        "MvNullPhrase": multiverse_text.null_test_phrase(robustness, claims),
        "MvSensitivityPhrase": multiverse_text.sensitivity_phrase(read_table(i.sensitivity), claims),
    })
    write_text(out.robustness, multiverse_text.robustness_table_latex(
        robustness, claims, label="tab:robustness",
        caption=rf"The original's claims under the multiverse: registered verdict, in how many of the "
                rf"{mv['joint']['samples']} joint readings it holds (then by the t rule, with the null test's $p$), "
                r"the favourable reading on fresh cities, and its robustness (naming the single choices that flip it)."))
else:
    robustness = None
    numbers["MvAbsent"] = latex_escape(p.multiverse_absent)
    write_text(out.robustness, "% Generated: this configuration has no multiverse.\n")
# The verdicts, each stated once, with why; the late decline and the illustrative heuristic's collapse.
shortest = min(durations)
exploration = max(learning["epsilon"] * np.exp(-learning["epsilon_decay_per_slot"] * shortest),
                  learning.get("epsilon_min", 0.0))
trend, mechanism, predictions = (read_table(path) for path in i.decline)
verdict_list, findings_list, verdict_macros = report_verdicts.verdict_inputs(
    claims, *(read_table(path, dtype={"claim_id": str}) for path in (i.pairs, i.survival, i.censoring)),
    illustrative, regime, robustness, durations, exploration, trend)
write_text(out.verdicts, verdict_list)
write_text(out.findings, findings_list)
numbers.update(verdict_macros)
numbers["DeclinePhrase"] = latex_escape(decline_text.decline_sentences(trend, mechanism, predictions, floor=p.floor))
collapse = why.collapse_sentence(read_table(i.convergence))  # "" where the heuristic never collapses
numbers["HeuristicCollapsePhrase"] = latex_escape(
    f"{collapse} A comparison with the heuristic on that city therefore depends on the horizon, one reason the "
    "verdicts rest on the ensemble." if collapse else "")
numbers["CensoringSlot"] = int(read_table(i.survival).censoring_slot.iloc[0])
macros = {**claim_macros(claims, durations=durations),
          **claim_macros(illustrative, prefix="Illus", durations=durations), **numbers}

policy_names = [*names.CITY_POLICIES, *p.plugins]
write_text(out.params, report_tables.params_table_latex(
    config, caption=r"Setup of the run behind this report, from its configuration, one row per section (units "
                    r"in the key names; the multiverse's readings are in docs/preregistration.md).",
    label="tab:params", skip=("multiverse",)))
write_text(out.claims, report_tables.definitions_table_latex(
    claims, policy_names, label="tab:definitions",
    caption=r"Each claim's measure and each interval method, once; claims that share a key differ only by the "
            r"policies their measures name. Every value, interval and verdict is in Section~\ref{sec:verdicts} "
            r"(and, as one table, in results/<run>/claims/claims.md)."))
write_text(out.numbers, macros_to_latex(macros))
relative = os.path.relpath(os.path.dirname(i.figures[0])).replace(os.sep, "/").rstrip("/") + "/"
write_text(out.paths, f"% Generated: where the report finds the figures.\n\\graphicspath{{{{{relative}}}}}\n")
log.info("report inputs: %d claims, %d macros", len(claims), len(macros))
