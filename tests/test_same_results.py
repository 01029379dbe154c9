"""The refactor check (tests/same_results.py) finds a changed table, a changed array, a missing
file, and ignores the renderings and the source hash."""

import numpy as np
from same_results import differences

from uavmaneuver.core.artifacts import save_npz


def make(root, value=1.0, source="a", table="x,y\n1,2\n"):
    (root / "claims").mkdir(parents=True)
    (root / "claims" / "claims.csv").write_text(table)
    (root / "figure.pdf").write_bytes(source.encode())  # a rendering: never compared
    save_npz(root / "run.npz", {"rate": np.array([value, np.nan]), "policy": np.array(["rl", "oracle"])}, {"config": {"k": 1}, "source_sha256": source})
    return root


def test_the_same_results_under_other_code_are_the_same(tmp_path):
    assert differences(make(tmp_path / "a"), make(tmp_path / "b", source="b")) == []


def test_each_kind_of_difference_is_found(tmp_path):
    base = make(tmp_path / "a")
    assert differences(base, make(tmp_path / "b", value=1.5)) == ["run.npz: differs"]
    assert differences(base, make(tmp_path / "c", table="x,y\n1,3\n")) == ["claims/claims.csv: differs"]
    other = make(tmp_path / "d")
    (other / "claims" / "claims.csv").unlink()
    assert differences(base, other) == [f"claims/claims.csv: only in {base}"]
