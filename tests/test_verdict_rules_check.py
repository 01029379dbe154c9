"""The check of a fresh run against the committed numbers (``uavmaneuver.report.digest.compare``): identical,
consistent or different, its tolerance in half-widths of the committed CI, the columns it compares
and a change of claim ids, on small claims tables whose answers are plain arithmetic."""

import io

import numpy as np
import pandas as pd
import pytest

from uavmaneuver.report.digest import compare

# every committed CI has half-width 0.5: a tolerance t allows a value to move by 0.5 t
COMMITTED = pd.DataFrame({
    "claim_id": ["1", "5", "5a", "5b", "F1"], "source": ["paper"] * 4 + ["ours"],
    "claim": ["One.", "Five.", "Five a.", "Five b.", "Fair."],
    "value": [1.0, -2.0, -2.0, 0.25, 0.6], "ci_low": [0.5, -2.5, -2.5, -0.25, 0.1],
    "ci_high": [1.5, -1.5, -1.5, 0.75, 1.1], "holds": [True, False, False, False, True], "n_seeds": 4,
    "n_cities": 8, "share_of_cities_holding": [0.5, 0.0, 0.0, 0.25, np.nan],
    "share_ci_low": [0.2, 0.0, 0.0, 0.05, np.nan], "share_ci_high": [0.8, 0.3, 0.3, 0.6, np.nan],
    "holds_at": ["", "none", "none", "N >= 500", ""], "censored_share": [0.25, np.nan, np.nan, np.nan, np.nan]})


def fresh(**changes):
    """The committed table with `changes`: column -> {claim id: new value}."""
    out = COMMITTED.copy()
    for column, by_claim in changes.items():
        for claim, value in by_claim.items():
            out.loc[out.claim_id == claim, column] = value
    return out


def test_the_same_table_is_identical_even_with_missing_numbers():
    assert compare(fresh(), COMMITTED) == ("identical", [])
    missing = fresh(ci_low={"F1": np.nan}, ci_high={"F1": np.nan})
    assert compare(missing, missing.copy()) == ("identical", [])


def test_a_table_read_back_from_its_csv_is_identical_to_itself():
    # the round trip turns the empty holds_at cells into NaN: still the same (empty) words
    buffer = io.StringIO()
    COMMITTED.to_csv(buffer, index=False)
    back = pd.read_csv(io.StringIO(buffer.getvalue()))
    assert back.holds_at.isna().sum() == 2
    assert compare(fresh(), back) == ("identical", [])


def test_row_order_and_id_type_do_not_matter():
    shuffled = fresh().iloc[[4, 2, 0, 3, 1]]
    assert compare(shuffled, COMMITTED) == ("identical", [])


@pytest.mark.parametrize("tolerance, moved, status", [
    (0.5, 0.2, "consistent"),   # 0.4 half-widths
    (0.5, 0.3, "different"),    # 0.6 half-widths
    (2.0, 0.75, "consistent"),  # 1.5 half-widths
    (2.0, 1.05, "different"),   # 2.1 half-widths
    (0.1, 0.04, "consistent"),
    (0.1, 0.06, "different"),
])
def test_a_value_may_move_by_the_tolerance_in_half_widths_of_the_committed_ci(tolerance, moved, status):
    got, lines = compare(fresh(value={"1": 1.0 + moved}), COMMITTED, tolerance=tolerance)
    assert got == status
    assert (lines == []) if status == "consistent" else (len(lines) == 1 and lines[0].startswith("claim 1: value"))


def test_the_tolerance_is_measured_on_the_committed_ci_not_the_fresh_one():
    wide = fresh(value={"1": 1.3}, ci_low={"1": 0.0}, ci_high={"1": 2.6})  # fresh half-width 1.3
    assert compare(wide, COMMITTED, tolerance=0.5)[0] == "different"


def test_the_default_tolerance_is_half_a_half_width():
    assert compare(fresh(value={"5b": 0.45}), COMMITTED)[0] == "consistent"
    assert compare(fresh(value={"5b": 0.55}), COMMITTED)[0] == "different"


@pytest.mark.parametrize("column, claim, value", [
    ("ci_low", "1", 0.55), ("ci_high", "5", -1.4), ("share_of_cities_holding", "5b", 0.375),
    ("share_of_cities_holding", "F1", 0.5), ("value", "F1", 0.61), ("censored_share", "1", 0.375),
])
def test_every_number_is_compared_for_identical(column, claim, value):
    assert compare(fresh(**{column: {claim: value}}), COMMITTED, tolerance=0.5) == ("consistent", [])


def test_a_flipped_verdict_is_different_even_with_the_same_numbers():
    status, lines = compare(fresh(holds={"5b": True}), COMMITTED)
    assert status == "different" and lines == ["claim 5b: holds False expected, True now"]


def test_a_flipped_verdict_is_different_even_within_tolerance():
    status, lines = compare(fresh(holds={"1": False}, value={"1": 1.1}), COMMITTED, tolerance=0.5)
    assert status == "different" and lines == ["claim 1: holds True expected, False now"]


@pytest.mark.parametrize("value", [0.25, 0.3])
def test_a_changed_holds_at_is_a_changed_verdict(value):
    # 5b's deciding pair unchanged (or moved within tolerance), another duration's CI now above 0
    status, lines = compare(fresh(holds_at={"5b": "N >= 200"}, value={"5b": value}), COMMITTED)
    assert status == "different" and any(line.startswith("claim 5b:") for line in lines)


def test_other_claim_ids_are_different_and_said_so():
    renamed = fresh()
    renamed.loc[renamed.claim_id == "5b", "claim_id"] = "5c"  # as many rows, one id changed
    status, lines = compare(renamed, COMMITTED)
    assert status == "different" and len(lines) == 1 and "claim ids" in lines[0] and "'5c'" in lines[0]
    status, lines = compare(fresh().iloc[:4], COMMITTED)
    assert status == "different" and "claim ids" in lines[0]
