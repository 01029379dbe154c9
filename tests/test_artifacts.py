"""Artifacts: byte-reproducible, pickle-free .npz files written atomically, with provenance."""

import json
import os
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

import uavmaneuver
from uavmaneuver.core.artifacts import (
    DamagedArtifactError,
    atomic_path,
    load_npz,
    provenance,
    read_table,
    save_npz,
    write_table,
    write_text,
)
from uavmaneuver.core.sources import tree_digest, tree_files
from uavmaneuver.physics.scenario import Scenario

ARRAYS = {
    "rate": np.linspace(0.0, 1.0, 12, dtype=np.float32).reshape(3, 4),
    "cell": np.arange(12, dtype=np.int16).reshape(3, 4),
    "flags": np.array([True, False, True]),
    "scalar": np.float64(2.5),
}
META = {"config": {"alpha": 0.3, "seeds": [0, 1, 2]}, "n": np.int64(3), "grid": np.arange(2)}


def files_in(folder):
    return sorted(p.name for p in Path(folder).iterdir())


def stamped_zip(path):
    """A zip whose member carries the current time, as zipfile does for a member given by name."""
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("x.npy", b"data")


def test_save_npz_is_byte_reproducible(tmp_path, monkeypatch):
    save_npz(tmp_path / "a.npz", ARRAYS, META)
    stamped_zip(tmp_path / "guard1.zip")
    # a later clock (a day on): a time-stamping writer would now produce other bytes
    later = time.time() + 86_400
    monkeypatch.setattr(time, "time", lambda: later)
    stamped_zip(tmp_path / "guard2.zip")
    # same content, members and meta keys given in another order
    save_npz(tmp_path / "b.npz", dict(reversed(list(ARRAYS.items()))), dict(reversed(list(META.items()))))
    monkeypatch.undo()
    assert (tmp_path / "guard1.zip").read_bytes() != (tmp_path / "guard2.zip").read_bytes()  # the clock moved
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()


def test_save_npz_content_changes_change_the_bytes(tmp_path):
    save_npz(tmp_path / "a.npz", ARRAYS, META)
    save_npz(tmp_path / "b.npz", {**ARRAYS, "rate": ARRAYS["rate"] + 1}, META)
    save_npz(tmp_path / "c.npz", ARRAYS, {**META, "n": 4})
    blobs = {(tmp_path / f"{x}.npz").read_bytes() for x in "abc"}
    assert len(blobs) == 3


def test_saved_files_load_without_pickle(tmp_path):
    path = tmp_path / "run.npz"
    save_npz(path, ARRAYS, META)
    arrays, meta = load_npz(path)
    assert set(arrays) == set(ARRAYS)
    for name, value in ARRAYS.items():
        np.testing.assert_array_equal(arrays[name], value)
        assert arrays[name].dtype == np.asarray(value).dtype
    assert meta == {"config": {"alpha": 0.3, "seeds": [0, 1, 2]}, "n": 3, "grid": [0, 1]}
    with np.load(path, allow_pickle=False) as data:  # plain numpy reads it without pickling
        assert sorted(data.files) == sorted([*ARRAYS, "meta_json"])
        assert json.loads(str(data["meta_json"]))["n"] == 3
    with zipfile.ZipFile(path) as zf:
        assert all(info.date_time == (1980, 1, 1, 0, 0, 0) for info in zf.infolist())


def test_object_arrays_are_refused_and_leave_nothing_behind(tmp_path):
    path = tmp_path / "bad.npz"
    with pytest.raises(ValueError):
        save_npz(path, {"obj": np.array([{"a": 1}], dtype=object)}, {})
    assert files_in(tmp_path) == []


def test_failure_inside_atomic_path_leaves_no_file(tmp_path):
    target = tmp_path / "sub" / "out.bin"
    with pytest.raises(RuntimeError, match="boom"):
        with atomic_path(target) as tmp:
            assert tmp.parent == target.parent and tmp != target
            tmp.write_bytes(b"partial")
            raise RuntimeError("boom")
    assert not target.exists()
    assert files_in(target.parent) == []


def test_failure_inside_atomic_path_keeps_the_existing_file(tmp_path):
    target = tmp_path / "out.npz"
    save_npz(target, ARRAYS, META)
    before = target.read_bytes()
    with pytest.raises(KeyboardInterrupt):
        with atomic_path(target) as tmp:
            tmp.write_bytes(b"half-written")
            raise KeyboardInterrupt
    assert target.read_bytes() == before
    with pytest.raises(ValueError):
        save_npz(target, {"obj": np.array([None, 1], dtype=object)}, {})
    assert target.read_bytes() == before
    assert files_in(tmp_path) == ["out.npz"]


def test_atomic_path_success_replaces_the_file(tmp_path):
    target = tmp_path / "t.txt"
    target.write_text("old")
    with atomic_path(target) as tmp:
        tmp.write_text("new")
        assert target.read_text() == "old"  # not visible before the block ends
    assert target.read_text() == "new"
    write_text(tmp_path / "u.txt", "hello")
    assert (tmp_path / "u.txt").read_text() == "hello"
    assert files_in(tmp_path) == ["t.txt", "u.txt"]


def test_provenance_records_config_version_and_source_hash():
    """The source hash is of every module of the package tree, the gym subpackage's included
    (uavmaneuver.core.sources.tree_digest, checked against a known answer in test_sources.py)."""
    prov = provenance({"scenario": {"area_m": 60}})
    assert prov["config"] == {"scenario": {"area_m": 60}}
    assert prov["package_version"] == uavmaneuver.__version__
    assert prov["source_sha256"] == tree_digest(Path(uavmaneuver.__file__).parent)
    assert provenance({})["source_sha256"] == prov["source_sha256"]
    assert "gym/flight.py" in tree_files(Path(uavmaneuver.__file__).parent)


def test_provenance_keeps_the_job_apart_from_the_config():
    """A wildcard named like a config key (a city batch's cities) does not overwrite the key."""
    section = {"count": 32, "families": {"urban": {"alpha": 0.3}}}
    prov = provenance({"cities": section}, family="urban", indices=[0, 1])
    assert prov["config"] == {"cities": section}
    assert prov["job"] == {"family": "urban", "indices": [0, 1]}


def test_scenario_round_trips_through_an_artifact(tmp_path, scenario):
    path = tmp_path / "scenario.npz"
    scenario.save(path, provenance({"name": "tiny"}))
    back = Scenario.load(path)
    assert back.grid == scenario.grid
    assert back.uav_height_m == scenario.uav_height_m and back.start_cell == scenario.start_cell
    for name in ("buildings", "users_xy", "los"):
        np.testing.assert_array_equal(getattr(back, name), getattr(scenario, name))
        assert getattr(back, name).dtype == getattr(scenario, name).dtype
    assert load_npz(path)[1]["config"] == {"name": "tiny"}
    scenario.save(tmp_path / "again.npz", provenance({"name": "tiny"}))
    assert (tmp_path / "again.npz").read_bytes() == path.read_bytes()


def test_atomic_writes_get_the_permissions_of_a_plain_write(tmp_path):
    """An artifact must be readable by whoever could read a file written the ordinary way (other
    pipeline users, a cluster's shared group): the temporary file must not leak its private mode."""
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    expected = os.stat(plain).st_mode & 0o777
    save_npz(tmp_path / "a.npz", ARRAYS, META)
    write_text(tmp_path / "b.txt", "x")
    assert os.stat(tmp_path / "a.npz").st_mode & 0o777 == expected
    assert os.stat(tmp_path / "b.txt").st_mode & 0o777 == expected


# -- damaged artifacts --------------------------------------------------------------------------


def damages(data):
    """Ways a file gets damaged: emptied, cut short (a full disk, an interrupted copy), overwritten
    with other bytes, a run of bytes flipped inside."""
    flipped = bytearray(data)
    for i in range(len(data) // 3, len(data) // 3 + 40):
        flipped[i] ^= 0xFF
    return {"empty": b"", "cut_in_half": data[: len(data) // 2], "cut_at_the_end": data[:-7],
            "garbage": np.random.default_rng(3).bytes(len(data)), "flipped": bytes(flipped)}


@pytest.mark.parametrize("damage", damages(b"0" * 100))
def test_a_damaged_npz_names_the_file_and_how_to_rebuild_it(tmp_path, damage):
    save_npz(tmp_path / "good.npz", ARRAYS, META)
    path = tmp_path / "results" / "run.npz"
    path.parent.mkdir()
    path.write_bytes(damages((tmp_path / "good.npz").read_bytes())[damage])
    with pytest.raises(DamagedArtifactError) as err:
        Scenario.load(path) if damage == "garbage" else load_npz(path)
    message = str(err.value)
    assert message.startswith(f"{path} is damaged (") and "delete it and rerun snakemake" in message, message
    assert "\n" not in message and isinstance(err.value, ValueError) and err.value.path == str(path)


def test_a_missing_npz_is_not_called_damaged(tmp_path):
    with pytest.raises(FileNotFoundError):
        load_npz(tmp_path / "none.npz")


TABLE = "policy,duration_slots,value\nrl,100,1.5\n\"a, b\",200,\n"


def test_read_table_reads_what_write_table_writes(tmp_path):
    import pandas as pd

    df = pd.DataFrame({"policy": ["rl", "a, b"], "n": [1, 2], "value": [0.25, float("nan")]})
    write_table(df, tmp_path / "t.csv")
    pd.testing.assert_frame_equal(read_table(tmp_path / "t.csv"), pd.read_csv(tmp_path / "t.csv"))
    (tmp_path / "u.csv").write_text(TABLE)
    assert read_table(tmp_path / "u.csv", dtype={"policy": str}).shape == (2, 3)


@pytest.mark.parametrize("content, reason", [
    (b"", "the file is empty"),
    (TABLE.encode()[:-9], "cut short"),
    (b"\xff\xfe\x00garbage", "not UTF-8 text"),
    (TABLE.replace("rl,100,1.5", "rl,100,1.5,7").encode(), "row 2 has 4 fields, its header 3"),
    (TABLE.replace("rl,100,1.5", "rl,100").encode(), "row 2 has 2 fields, its header 3"),
])
def test_a_damaged_table_names_the_file_and_how_to_rebuild_it(tmp_path, content, reason):
    path = tmp_path / "aggregates" / "duration.csv"
    path.parent.mkdir()
    path.write_bytes(content)
    with pytest.raises(DamagedArtifactError, match=reason) as err:
        read_table(path)
    assert str(err.value).startswith(f"{path} is damaged (") and "delete it and rerun snakemake" in str(err.value)
