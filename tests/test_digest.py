"""The headline digest: comparing a run with committed numbers, and the README's glance."""

from pathlib import Path

import pandas as pd
import pytest

from uavmaneuver.digest import (compare, digest, glance_markdown, glance_of, main, map_path, multiverse_path,
                                robustness_words, with_glance)

REPO = Path(__file__).resolve().parents[1]


def claims(values=(1.0, -2.0, 3.0), halves=(0.5, 0.5, 0.5), holds=(True, False, True)):
    return pd.DataFrame({
        "claim_id": [1, 2, 9], "source": ["paper", "paper", "ours"], "claim": ["A holds.", "B holds.", "Ours."],
        "value": values, "ci_low": [v - h for v, h in zip(values, halves)],
        "ci_high": [v + h for v, h in zip(values, halves)], "holds": holds, "n_seeds": 4})


def test_same_numbers_are_identical():
    assert compare(claims(), claims()) == ("identical", [])


def test_small_drift_with_the_same_verdicts_is_consistent():
    status, notes = compare(claims(values=(1.2, -2.0, 3.0)), claims(), tolerance=0.5)
    assert status == "consistent" and len(notes) == 0


def test_a_flipped_verdict_or_a_large_drift_is_different():
    status, notes = compare(claims(holds=(False, False, True)), claims())
    assert status == "different" and "claim 1" in notes[0]
    status, notes = compare(claims(values=(1.3, -2.0, 3.0)), claims(), tolerance=0.5)
    assert status == "different" and "claim 1" in notes[0]
    status, _ = compare(claims().iloc[:2], claims())
    assert status == "different"


def test_glance_lists_only_the_papers_claims_with_verdict_and_ci():
    text = glance_markdown(claims())
    assert "A holds." in text and "B holds." in text and "Ours." not in text
    assert "| 1 | A holds. | holds | 1 [0.5, 1.5] |" in text and "does not hold" in text


def test_update_writes_the_expected_numbers_and_the_readme_glance(tmp_path):
    run = tmp_path / "results" / "paper"
    (run / "claims").mkdir(parents=True)
    claims().to_csv(run / "claims" / "claims.csv", index=False)
    readme = tmp_path / "README.md"
    readme.write_text("# x\n<!-- results-at-a-glance:start -->\nold\n<!-- results-at-a-glance:end -->\nrest\n")
    main(["update", str(run), "--expected", str(tmp_path / "expected" / "paper.csv"), "--readme", str(readme)])
    assert glance_of(readme.read_text()) == glance_markdown(claims())
    assert readme.read_text().endswith("<!-- results-at-a-glance:end -->\nrest\n")
    assert compare(pd.read_csv(tmp_path / "expected" / "paper.csv"), claims())[0] == "identical"


def test_the_readme_glance_matches_the_committed_numbers():
    """The README's "Results at a glance" is generated from expected/paper.csv, never typed."""
    expected = REPO / "expected" / "paper.csv"
    if not expected.is_file():
        pytest.fail("expected/paper.csv is missing: run the default pipeline, then "
                    "python -m uavmaneuver.digest update results/paper")
    readme = (REPO / "README.md").read_text()
    regime = pd.read_csv(map_path(expected))
    multiverse = multiverse_path(expected)
    robustness = pd.read_csv(multiverse, dtype={"claim_id": str}) if multiverse.is_file() else None
    assert glance_of(readme) == glance_markdown(pd.read_csv(expected), regime, robustness)
    assert with_glance(readme, glance_of(readme)) == readme


def parted():
    """Claims 5 and 6 with their parts, and ours 10 (ids as a CSV gives them back: strings)."""
    ids = ["5", "5a", "5b", "6", "6a", "6b", "10"]
    return pd.DataFrame({
        "claim_id": ids, "source": ["paper"] * 6 + ["ours"],
        "claim": ["Every design beats H at every duration.",
                  "Zero-initialised Q-learning beats H at every duration.",
                  "Each enhanced design beats H at every duration.",
                  "The enhanced designs beat Q, most for short durations.",
                  "Each enhanced design beats Q at every duration.",
                  "Each enhanced design's gain over Q is larger at the shortest duration than at the longest.",
                  "Ours."],
        "value": [-4.0, -4.0, 0.5, 1.0, 1.0, -0.2, 2.0], "ci_low": [-5.0, -5.0, -0.5, 0.5, 0.5, -0.4, 1.0],
        "ci_high": [-3.0, -3.0, 1.5, 1.5, 1.5, 0.1, 3.0], "holds": [False, False, False, False, True, False, True],
        "n_seeds": 4, "holds_at": ["none", "none", "N >= 2,000", "N >= 100", "N >= 100", float("nan"), float("nan")]})


def test_glance_says_which_part_fails_in_the_tables_words():
    lines = {line.split(" | ")[0].lstrip("| "): line for line in glance_markdown(parted()).splitlines()[2:]}
    assert set(lines) == {"5", "6"}  # parts inside their claim's line, ours left out
    assert ("| does not hold: zero-initialised Q-learning beats H (5a): holds at no duration; "
            "each enhanced design beats H (5b): holds only from N >= 2,000 |") in lines["5"]
    assert ("| does not hold: each enhanced design beats Q (6a): holds at every duration; each enhanced design's "
            "gain over Q is larger at the shortest duration than at the longest (6b): does not hold |") in lines["6"]
    assert "holds at N >= 100" not in lines["6"]  # the whole claim's durations are its first part's


def test_compare_reads_claim_ids_as_labels_in_table_order(tmp_path):
    parted().to_csv(tmp_path / "claims.csv", index=False)
    back = pd.read_csv(tmp_path / "claims.csv")
    assert compare(back, parted()) == ("identical", [])
    assert digest(back).claim_id.tolist() == ["5", "5a", "5b", "6", "6a", "6b", "10"]
    assert compare(claims(), claims().astype({"claim_id": str})) == ("identical", [])  # ints or strings
    flipped = parted()
    flipped.loc[5, "holds"] = True
    status, notes = compare(flipped, parted())
    assert status == "different" and notes[0].startswith("claim 6b:")


def test_robustness_words_follow_the_preregistered_wording():
    """The glance's multiverse column: k of M joint readings and the wording fixed in advance."""
    digest_rows = pd.DataFrame({
        "claim_id": ["1", "2", "3", "4"], "holds_preregistered": [True, False, True, False],
        "joint_holding": [4, 0, 2, 3], "joint_total": [4, 4, 4, 4],
        "flipped_by": ["", "", "learning.offgrid_penalty", ""],
        "favourable_spec_id": ["s"] * 4, "holds_favourable_fresh": [True, False, True, False]})
    assert robustness_words(digest_rows, "1") == "4 of 4; holds under every reading"
    assert robustness_words(digest_rows, "2") == "0 of 4; fails under every reading"
    assert robustness_words(digest_rows, "3") == "2 of 4; depends on `learning.offgrid_penalty`"
    assert robustness_words(digest_rows, "4") == "3 of 4; depends on combinations of choices"
    assert robustness_words(digest_rows, "9") == "not run"


def test_glance_adds_our_fairness_claims_as_a_second_table_only_when_the_table_has_them():
    table = claims()
    assert "fairness" not in glance_markdown(table)
    fair = pd.DataFrame([{"claim_id": "F2", "source": "ours", "claim": "Fair beats unfair.", "value": 0.16,
                          "ci_low": 0.05, "ci_high": 0.28, "holds": True}])
    text = glance_markdown(pd.concat([table, fair], ignore_index=True))
    first, _, second = text.partition("fairness claims")
    assert "Fair beats unfair." not in first
    assert "| F2 | Fair beats unfair. | holds | 0.16 [0.05, 0.28] |" in second
