"""The sensitivity studies as they are: their tables' paired comparisons and bit-identical runs
(known answers), their findings drawn from the paired intervals, and what each study changes beside
its own parameter, read from its scenarios and said the same way by the README and docs/studies.md.
"""

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from uavmaneuver import names
from uavmaneuver.analysis.aggregate import study_table
from uavmaneuver.ensembles import studies
from uavmaneuver.pipeline.validation import layered_config
from uavmaneuver.report.study_findings import identical_groups, studies_scope_phrase, study_finding

REPO = Path(__file__).resolve().parents[1]
SEEDS, SLOTS = 6, 5
CAUSAL = ["rl", "enhanced_plos", "heuristic"]


def run(per_seed, slots=SLOTS, seeds=None):
    """A run whose seed s averages per_seed[s] over its slots (the slots vary around it)."""
    per_seed = np.asarray(per_seed, float)
    wiggle = np.linspace(-1, 1, slots)  # mean 0 over the slots
    return {"rate": per_seed[:, None] + wiggle[None, :], "seeds": np.arange(len(per_seed)) if seeds is None else seeds}


def t_interval(x):
    """Mean and 95% t interval of `x`, written out."""
    x = np.asarray(x, float)
    half = stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / np.sqrt(len(x))
    return x.mean(), x.mean() - half, x.mean() + half


# --- the study tables -----------------------------------------------------------------------------

BASE = np.array([10.0, 4.0, 12.0, 7.0, 9.0, 5.0])  # seeds differ a lot: unpaired CIs are wide
GAIN = np.array([0.5, 0.7, 0.4, 0.6, 0.5, 0.6])  # the learner's per-seed gain: small and steady


def policy_study():
    parts = []
    for value, shift in ((0.0, 0.0), (1.0, -1.0)):
        parts += [(value, "heuristic", run(BASE)), (value, "enhanced_plos", run(BASE + GAIN + shift)),
                  (value, "rl", run(BASE - 2)), (value, "oracle", run(BASE + 3))]
    return study_table("speed", names.STUDIES["speed"], parts, versus_policy="heuristic", causal=CAUSAL)


def test_study_table_pairs_each_causal_learner_with_the_heuristic_seed_by_seed():
    table = policy_study().set_index(["value", "policy"])
    for value, shift in ((0.0, 0.0), (1.0, -1.0)):
        row = table.loc[(value, "enhanced_plos")]
        expected = t_interval(GAIN + shift)  # the per-seed differences, not the two means' intervals
        assert (row.paired_gain_bps_hz_mean, row.paired_gain_bps_hz_ci_low, row.paired_gain_bps_hz_ci_high) == \
            pytest.approx(expected)
        assert row.paired_against == "heuristic"
        assert table.loc[(value, "rl")].paired_gain_bps_hz_mean == pytest.approx(-2)
        for policy in ("heuristic", "oracle"):  # the reference itself, and a clairvoyant policy
            assert np.isnan(table.loc[(value, policy)].paired_gain_bps_hz_mean)
    unpaired = t_interval(BASE + GAIN)
    assert unpaired[1] < t_interval(BASE)[2]  # the unpaired intervals overlap, the paired one is clear of 0
    assert (table.horizon_slots == SLOTS).all() and (table.n_seeds == SEEDS).all()


def test_study_table_pairs_every_cell_with_the_reference_cell():
    parts = [("C5", "enhanced_plos", run(BASE + 0.3)), ("C10", "enhanced_plos", run(BASE)),
             ("C15", "enhanced_plos", run(BASE - GAIN))]
    table = study_table("mismatch", names.STUDIES["mismatch"], parts, versus_value="C10").set_index("value")
    assert table.loc["C5"].paired_gain_bps_hz_mean == pytest.approx(0.3)
    assert table.loc["C5"].paired_gain_bps_hz_ci_high - table.loc["C5"].paired_gain_bps_hz_ci_low == pytest.approx(0)
    columns = ["paired_gain_bps_hz_mean", "paired_gain_bps_hz_ci_low", "paired_gain_bps_hz_ci_high"]
    assert table.loc["C15", columns].tolist() == pytest.approx(t_interval(-GAIN))
    assert np.isnan(table.loc["C10"].paired_gain_bps_hz_mean) and table.loc["C15"].paired_against == "C10"


def test_study_table_finds_the_bit_identical_runs():
    same = run(BASE)
    almost = copy.deepcopy(same)
    almost["rate"][3, 2] = np.nextafter(almost["rate"][3, 2], np.inf)  # one slot of one seed, one ulp
    parts = [("a", "enhanced_plos", run(BASE + 1)), ("b", "enhanced_plos", same),
             ("c", "enhanced_plos", copy.deepcopy(same)), ("d", "enhanced_plos", almost), ("e", "rl", same)]
    table = study_table("mismatch", "expert", parts)
    assert table.identical_to.tolist() == ["a", "b", "b", "d", "e"]  # another policy's equal run is no match
    assert [g.value.tolist() for g in identical_groups(table)] == [["b", "c"]]


def test_study_table_refuses_to_pair_runs_of_other_seeds():
    parts = [(0, "heuristic", run(BASE)), (0, "rl", run(BASE, seeds=np.arange(1, SEEDS + 1)))]
    with pytest.raises(ValueError, match="seeds differ"):
        study_table("speed", "speed", parts, versus_policy="heuristic")


# --- the findings ---------------------------------------------------------------------------------


def finding_table(gains):
    """A policy study whose best learner's paired gain over the heuristic is (mean, low, high) at
    each value, and whose oracle (not causal) has the highest mean everywhere."""
    rows = []
    for value, (mean, low, high) in gains.items():
        rows += [{"value": value, "policy": "heuristic", "throughput_bps_hz_mean": 10.0},
                 {"value": value, "policy": "enhanced_plos", "throughput_bps_hz_mean": 10.0 + mean,
                  "paired_against": "heuristic", "paired_gain_bps_hz_mean": mean, "paired_gain_bps_hz_ci_low": low,
                  "paired_gain_bps_hz_ci_high": high},
                 {"value": value, "policy": "rl", "throughput_bps_hz_mean": 5.0, "paired_against": "heuristic",
                  "paired_gain_bps_hz_mean": -5.0, "paired_gain_bps_hz_ci_low": -6.0, "paired_gain_bps_hz_ci_high": -4.0},
                 {"value": value, "policy": "oracle", "throughput_bps_hz_mean": 20.0}]
    return pd.DataFrame(rows).assign(n_seeds=16, horizon_slots=4000, throughput_bps_hz_ci_low=0.0,
                                     throughput_bps_hz_ci_high=30.0)  # unpaired CIs: all overlap


def test_study_finding_names_the_leader_at_each_setting_from_the_paired_interval():
    text = study_finding(finding_table({0: (-1.0, -1.5, -0.5), 1: (0.5, 0.2, 0.8), 2: (0.1, -0.2, 0.4)}), CAUSAL,
                         "user speed")
    assert text.startswith("At each setting of the user speed, the best learner, "
                           "enhanced_plos, compared with the heuristic seed by seed:")  # never the oracle
    assert "the heuristic is ahead at 0 and enhanced_plos at 1 and 2;" in text
    assert "gain runs from -1 [-1.5, -0.5] to 0.5 [0.2, 0.8] bps/Hz" in text
    assert "excluding 0 at 2 of the 3 settings (not at 2)." in text  # though every unpaired interval overlaps


def test_study_finding_names_each_settings_best_learner_when_it_changes():
    table = finding_table({0: (0.5, 0.2, 0.8), 1: (0.5, 0.2, 0.8)})
    table.loc[(table.value == 1) & (table.policy == "rl"), ["throughput_bps_hz_mean", "paired_gain_bps_hz_mean",
                                                            "paired_gain_bps_hz_ci_low", "paired_gain_bps_hz_ci_high"]] = [11, 1, 0.5, 1.5]
    text = study_finding(table, CAUSAL, "K")
    assert "the best learner (enhanced_plos or rl) compared with the heuristic" in text
    assert "enhanced_plos is ahead at 0 and rl at 1;" in text and "excluding 0 at all 2 settings." in text


def test_mismatch_finding_states_the_paired_differences_and_the_identical_cells():
    parts = [(f"C{c}", "enhanced_plos", run(BASE + d)) for c, d in ((5, 0.0), (10, 0.0), (15, 0.4), (20, 0.0))]
    parts[3] = ("C20", "enhanced_plos", run(BASE + np.array([0.2, -0.2, 0.1, -0.1, 0.0, 0.0])))
    table = study_table("mismatch", "expert (C, D)", parts, versus_value="C10").assign(C=[5, 10, 15, 20], D=0.6)
    text = study_finding(table, CAUSAL, "expert (C, D)")
    assert text.startswith("At each of its 4 settings of the expert (C, D)")
    assert "paired with the cell (C, D) = (10, 0.6) seed by seed" in text
    assert "excludes 0 at 1 of the 3 ((15, 0.6): 0.4 [0.4, 0.4])" in text
    assert "2 settings fly bit-identical runs, seed by seed ((C, D) = (5, 0.6) and (10, 0.6))" in text


def test_studies_scope_phrase_groups_the_studies_by_seeds_and_horizon():
    one = pd.DataFrame({"n_seeds": [16, 16], "horizon_slots": [10000, 10000]})
    other = pd.DataFrame({"n_seeds": [16], "horizon_slots": [4000]})
    phrase = studies_scope_phrase({"mismatch": one, "speed": other, "users": other, "density": other})
    assert phrase == ("the mismatch study runs 16 seeds over 10,000 slots and the speed, users and density studies "
                      "run 16 seeds over 4,000 slots")


# --- what each study changes ------------------------------------------------------------------------


def test_study_changes_of_the_default_config():
    config = layered_config()
    assert studies.study_changes(config, "mismatch") == []
    assert studies.study_changes(config, "speed") == ["its own channel draws"]
    assert studies.study_changes(config, "users") == [
        "the users on seeded random-waypoint walks, not the city's paths", "its own channel draws"]
    assert studies.study_changes(config, "density") == [
        "the buildings: a seeded Manhattan grid (40 m blocks, 10 m streets, 40 m tall), 1 layout per setting",
        "3 users on seeded random-waypoint walks, not the city's paths", "its own channel draws"]


def test_study_changes_follow_the_scenarios_they_are_read_from(tiny_config, monkeypatch):
    assert studies.study_changes(tiny_config, "density")[0] == (
        "the buildings: a seeded Manhattan grid (10 m blocks, 10 m streets, 20 m tall (spread 5 m)), 2 layouts per "
        "setting")
    real = studies.scenario_section

    def users_keep_their_paths(config, name):  # a users study that changed only K
        section, horizon = real(config, name)
        if name.startswith("users"):
            section["users"] = copy.deepcopy(config["scenario"]["users"])
        return section, horizon

    monkeypatch.setattr(studies, "scenario_section", users_keep_their_paths)
    assert studies.study_changes(tiny_config, "users") == ["its own channel draws"]


def test_changes_phrase_is_one_sentence_per_study():
    config = layered_config()
    assert studies.changes_phrase(config, "mismatch") == "It runs on the illustrative city itself, as its main runs fly it."
    assert studies.changes_phrase(config, "speed") == (
        f"Beside the {names.STUDIES['speed']}, it changes: its own channel draws.")


@pytest.mark.parametrize("study", [s for s in names.STUDIES if s != "mismatch"])
def test_readmes_say_what_each_study_changes_as_its_figure_does(study):
    """The README's row of the study's figure and docs/studies.md name every change the default
    config's study makes, in the words its figure and the report use."""
    config = layered_config()
    row = next(line for line in (REPO / "README.md").read_text().splitlines()
               if line.startswith(f"| `figures/study_{study}.*`"))
    section = (REPO / "docs" / "studies.md").read_text().split("## What each study changes")[1].split("\n## ")[0]
    section = " ".join(section.split())  # the page's lines are wrapped
    for change in studies.study_changes(config, study):
        assert change in row, f"README's study_{study} row does not say {change!r}"
        assert change in section, f"docs/studies.md does not say {change!r} for {study}"


def test_readmes_say_the_mismatch_study_runs_the_illustrative_city_itself():
    row = next(line for line in (REPO / "README.md").read_text().splitlines()
               if line.startswith("| `figures/study_mismatch.*`"))
    assert "illustrative city itself" in row and "paired" in row and "bit-identical" in row
    assert "on the illustrative city itself, as its main runs fly it" in " ".join(
        (REPO / "docs" / "studies.md").read_text().split())


def test_mixed_phrase_names_the_studies_that_change_more_than_their_quantity():
    config = layered_config()
    assert studies.mixed_phrase(config, list(names.STUDIES)) == (
        "The users and density studies thus change more than the quantity they vary, so their results mix the two.")
    assert studies.mixed_phrase(config, ["mismatch", "speed"]) == ""
