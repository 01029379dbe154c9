"""The headline digest: comparing a run with committed numbers, and committing them."""

from pathlib import Path

import pandas as pd
import pytest

from uavmaneuver.report.digest import (
    censoring_path,
    compare,
    digest,
    glance_of,
    main,
    maneuvers_path,
    map_path,
    multiverse_path,
    with_glance,
)
from uavmaneuver.report.glance import glance_markdown

REPO = Path(__file__).resolve().parents[1]


def claims(values=(1.0, -2.0, 3.0), halves=(0.5, 0.5, 0.5), verdicts=("holds", "refuted", "holds")):
    return pd.DataFrame({
        "claim_id": [1, 2, 9], "source": ["paper", "paper", "ours"], "claim": ["A holds.", "B holds.", "Ours."],
        "value": values, "ci_low": [v - h for v, h in zip(values, halves)],
        "ci_high": [v + h for v, h in zip(values, halves)], "holds": [v == "holds" for v in verdicts],
        "verdict": list(verdicts), "n_seeds": 4, "n_cities": 8,
        **{f"share_of_cities_{k}": [0.5, 0.25, 1.0] for k in ("holding", "in_direction", "refuted")},
        **{f"{k}_ci_{b}": [0.2, 0.05, 0.6] if b == "low" else [0.8, 0.6, 1.0]
           for k in ("share", "direction", "refuted") for b in ("low", "high")}})


def test_same_numbers_are_identical():
    assert compare(claims(), claims()) == ("identical", [])


def test_small_drift_with_the_same_verdicts_is_consistent():
    status, notes = compare(claims(values=(1.2, -2.0, 3.0)), claims(), tolerance=0.5)
    assert status == "consistent" and len(notes) == 0


def test_a_changed_verdict_or_a_large_drift_is_different():
    status, notes = compare(claims(verdicts=("refuted", "refuted", "holds")), claims())
    assert status == "different" and notes[0].startswith("claim 1: holds")
    # the registered flag stays, the verdict word changes: still different
    status, notes = compare(claims(verdicts=("holds", "not shown", "holds")), claims())
    assert status == "different" and notes == ["claim 2: verdict refuted expected, not shown now"]
    status, notes = compare(claims(values=(1.3, -2.0, 3.0)), claims(), tolerance=0.5)
    assert status == "different" and "claim 1" in notes[0]
    status, _ = compare(claims().iloc[:2], claims())
    assert status == "different"


def test_the_tolerance_is_half_widths_of_the_committed_interval():
    wide = claims(halves=(2.0, 0.5, 0.5))
    assert compare(claims(values=(1.9, -2.0, 3.0), halves=(2.0, 0.5, 0.5)), wide, tolerance=0.5)[0] == "consistent"
    assert compare(claims(values=(2.1, -2.0, 3.0), halves=(2.0, 0.5, 0.5)), wide, tolerance=0.5)[0] == "different"
    assert compare(claims(values=(2.1, -2.0, 3.0), halves=(2.0, 0.5, 0.5)), wide, tolerance=0.6)[0] == "consistent"


def test_every_compared_number_counts_for_identical():
    moved = claims()
    moved.loc[1, "share_of_cities_refuted"] = 0.375
    assert compare(moved, claims())[0] == "consistent"
    lacking = claims().drop(columns=["share_of_cities_refuted"])
    status, notes = compare(lacking, claims())
    assert status == "different" and "lacks" in notes[0]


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
                    "python -m uavmaneuver.report.digest update results/paper")
    readme = (REPO / "README.md").read_text()
    regime = pd.read_csv(map_path(expected))
    multiverse = multiverse_path(expected)
    robustness = pd.read_csv(multiverse, dtype={"claim_id": str}) if multiverse.is_file() else None
    censoring = pd.read_csv(censoring_path(expected), dtype={"claim_id": str})
    extension = maneuvers_path(expected)
    maneuvers = pd.read_csv(extension, dtype={"claim_id": str}) if extension.is_file() else None
    assert glance_of(readme) == glance_markdown(pd.read_csv(expected), regime, robustness, censoring, maneuvers)
    assert with_glance(readme, glance_of(readme)) == readme


def test_compare_reads_claim_ids_as_labels_in_table_order(tmp_path):
    table = claims().assign(claim_id=["5", "5a", "10"])
    table.to_csv(tmp_path / "claims.csv", index=False)
    back = pd.read_csv(tmp_path / "claims.csv")
    assert compare(back, table) == ("identical", [])
    assert digest(back).claim_id.tolist() == ["5", "5a", "10"]
    assert compare(claims(), claims().astype({"claim_id": str})) == ("identical", [])  # ints or strings
    flipped = table.copy()
    flipped.loc[1, "verdict"] = "not shown"
    status, notes = compare(flipped, table)
    assert status == "different" and notes[0].startswith("claim 5a:")


def test_a_claim_that_holds_at_other_durations_is_different():
    table = claims().assign(holds_at=["N >= 100", "none", float("nan")])
    moved = table.assign(holds_at=["N >= 2,000", "none", float("nan")])
    status, notes = compare(moved, table)
    assert status == "different" and notes == ["claim 1: holds_at N >= 100 expected, N >= 2,000 now"]
    assert compare(table.copy(), table) == ("identical", [])  # an empty cell equals an empty cell
