"""A damaged artifact in a finished run (config/test.yaml with its multiverse): the job that reads
it stops with one line naming the file, saying it is damaged and how to rebuild it; deleting it
and running Snakemake again gives back the same bytes. Run with::

    python -m pytest tests/test_damaged_artifacts.py -q
"""

from __future__ import annotations

import os

import numpy as np
import pytest
import workflow_helpers as wh

pytestmark = pytest.mark.workflow


def cut_in_half(data):
    return data[: len(data) // 2]


def cut_mid_line(data):
    return data[: data.index(b"\n", len(data) // 2) - 3]


def flipped(data):
    out = bytearray(data)
    for i in range(len(data) // 3, len(data) // 3 + 40):
        out[i] ^= 0xFF
    return bytes(out)


def garbage(data):
    return np.random.default_rng(29).bytes(len(data))


def emptied(data):
    return b""


#: One artifact of each kind (under results/test/), how it is damaged, and a cheap job that reads
#: it first (its output, under results/test/): none of these jobs needs another's output, and
#: each reads no other damaged file, so each stops at its own.
CASES = {
    "scenario": ("scenarios/users1.npz", cut_in_half, "expected/users1.npz"),
    "expected rates": ("expected/paper.npz", garbage, "runs/paper/paper/oracle_fair/none/seeds0-3.npz"),
    "pre-training": ("pretrain/paper/plos.fair/paper.npz", emptied, "runs/paper/paper/enhanced_fair/plos/seeds0-3.npz"),
    "run": ("runs/paper/paper/rl/none/seeds0-3.npz", flipped, "aggregates/duration.csv"),
    "city batch": ("cities/dense_urban_40m/cities2-2.npz", lambda d: d[:-7], "aggregates/ensemble_duration.csv"),
    "multiverse part": ("multiverse/parts/preregistered/headline.csv", cut_mid_line, "multiverse/specifications.csv"),
    "aggregate table": ("aggregates/convergence.csv", garbage, "figures/fig2_convergence.csv"),
}


def results(path):
    return f"{wh.RESULTS}/{path}"


@pytest.fixture(scope="module")
def damaged_run(multiverse_run, tmp_path_factory):
    """A copy of the finished run with the multiverse, each artifact of CASES damaged in place
    (its time kept: nothing but its bytes tells), then the jobs that read them run (forced, going
    on past failures); then the damaged files deleted and those jobs asked for again.
    Returns (the copy, the original bytes by path, the first run, the second)."""
    copy = wh.copy_finished_run(multiverse_run.workdir, tmp_path_factory.mktemp("harmed") / "wf")
    readers = [results(reader) for _, _, reader in CASES.values()]
    original = {}
    for path, damage, _ in CASES.values():
        file = copy / results(path)
        original[results(path)], st = file.read_bytes(), file.stat()
        file.write_bytes(damage(original[results(path)]))
        os.utime(file, ns=(st.st_atime_ns, st.st_mtime_ns))
    original.update({reader: (copy / reader).read_bytes() for reader in readers})
    failed = wh.run_snakemake(copy, "--keep-going", *readers, "--forcerun", *readers)
    for path, _, _ in CASES.values():
        (copy / results(path)).unlink()
    rebuilt = wh.run_snakemake(copy, *readers)
    return copy, original, failed, rebuilt


@pytest.mark.parametrize("kind", CASES)
def test_the_job_reading_a_damaged_artifact_names_it_and_how_to_rebuild_it(damaged_run, kind):
    _, _, failed, _ = damaged_run
    path = results(CASES[kind][0])
    assert failed.returncode != 0, wh.tail(failed.stdout)
    assert f"DamagedArtifactError: {path} is damaged (" in failed.stdout, wh.tail(failed.stdout, 200)
    line = next(line for line in failed.stdout.splitlines() if f"{path} is damaged" in line)
    assert line.endswith("delete it and rerun snakemake (the same command), which runs the job that writes it again")


def test_deleting_the_damaged_artifacts_and_rerunning_gives_the_same_bytes(damaged_run):
    copy, original, _, rebuilt = damaged_run
    wh.assert_ok(rebuilt, "the run after deleting the damaged artifacts")
    assert " is damaged (" not in rebuilt.stdout, wh.tail(rebuilt.stdout)
    rerun = {o.strip() for job in wh.planned_jobs(rebuilt.stdout) for o in job.get("output", "").split(",")}
    assert {results(path) for path, _, _ in CASES.values()} <= rerun, sorted(rerun)
    different = [path for path, data in original.items() if (copy / path).read_bytes() != data]
    assert not different, different
