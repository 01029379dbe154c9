"""The report's words on the paper's extension: each sentence from its table, with known answers."""

import numpy as np
import pandas as pd

from uavmaneuver.report import maneuver_text
from uavmaneuver.report.report_verdicts import verdict_paragraph


def _designs():
    rows = []
    for s, altitude in (("four", np.nan), ("full", 1.0)):
        for d, regret, height in (("rl", 3.0, 110.0), ("dqn", 2.0, 109.0), ("oracle", 0.0, 100.5)):
            rows.append({"set": s, "design": d, "throughput": 10 - regret, "throughput_ci_low": 9 - regret,
                         "throughput_ci_high": 11 - regret, "regret": regret + (s == "full"),
                         "regret_ci_low": regret - 0.5, "regret_ci_high": regret + 1.5,
                         "mean_altitude_m": altitude * height, "n_cities": 16, "n_seeds": 8})
    return pd.DataFrame(rows)


def test_the_regret_sentence_gives_each_learner_under_both_sets():
    text = maneuver_text.regret_sentence(_designs())
    assert text == ("Against the oracle of its own set, the learners fall short by rl 3 [2.5, 4.5] with four and "
                    "4 [2.5, 4.5] with full and dqn 2 [1.5, 3.5] with four and 3 [1.5, 3.5] with full bps/Hz.")


def test_the_altitude_sentence_names_the_lowest_and_highest_and_the_oracle_only_between_them():
    table = _designs()
    assert maneuver_text.altitude_sentence(table) == "With full the designs fly 100.5 m (oracle) to 110 m (rl) high on average."
    table.loc[(table.set == "full") & (table.design == "oracle"), "mean_altitude_m"] = 109.5
    assert maneuver_text.altitude_sentence(table).endswith("to 110 m (rl) high on average; the oracle at 109.5 m.")
    assert maneuver_text.altitude_sentence(table[table.set == "four"]) == ""


def test_the_scope_names_the_study_cities_seeds_and_levels():
    text = maneuver_text.scope_sentence(_designs(), [100, 110, 120])
    assert text.startswith("On the headline family's first 16 cities, 8 seeds each,") and "100, 110 and 120 m" in text
    assert maneuver_text.cities_scope(_designs()) == "its 16 cities"


def test_the_verdict_paragraph_states_each_claims_verdict_value_and_cities():
    claims = pd.DataFrame([
        {"claim_id": "M1", "claim": "The oracle gains.", "metric": "gain, bps/Hz", "value": 0.5, "ci_low": 0.25,
         "ci_high": 0.75, "verdict": "holds", "kind": "sanity", "n_cities": 16, "share_of_cities_in_direction": 1.0,
         "share_of_cities_holding": 0.75, "share_of_cities_refuted": 0.0},
        {"claim_id": "M4", "claim": "Tabular does as well.", "metric": "ratio", "value": 0.2, "ci_low": 0.1,
         "ci_high": 0.3, "verdict": "refuted", "kind": "finding", "n_cities": 16,
         "share_of_cities_in_direction": 0.125, "share_of_cities_holding": 0.0625, "share_of_cities_refuted": 0.0625}])
    text = verdict_paragraph(claims, "its 16 cities")
    assert "Claim~MI (a sanity check), \\emph{the oracle gains}, \\textbf{holds} over its 16 cities" in text
    assert "(it holds in 12 of 16 cities and is refuted in 0)" in text
    assert "Claim~MIV, \\emph{tabular does as well}, \\textbf{is refuted}" in text
    assert "(it holds in 1 of 16 cities and is refuted in 1)" in text
