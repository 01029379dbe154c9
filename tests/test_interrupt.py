"""Interrupt safety and reproducibility: a run of ``TARGETS`` on a fresh copy of the workflow,
interrupted a few seconds in and then completed (with ``$UAVMANEUVER_WORKFLOW_RESUME_JOBS`` cores,
default 1); its results must equal the session's full run (``pipeline_run``, -j2) byte for byte. Run
with::

    python -m pytest tests/test_interrupt.py -q
"""

from __future__ import annotations

import os
import signal

import pytest
import workflow_helpers as wh

pytestmark = pytest.mark.workflow

#: Cores of the run that completes the interrupted one: the first run uses -j2, so the comparison
#: also checks that results do not depend on how many jobs run at once.
RESUME_JOBS = int(os.environ.get("UAVMANEUVER_WORKFLOW_RESUME_JOBS", 1))
#: What the interrupted run builds: every kind of job (scenario, expected rates, pre-training,
#: simulations, city batches, the claims' bootstrap, a figure and the rendered
#: notebooks) in about a quarter of the whole DAG's jobs; ``$UAVMANEUVER_INTERRUPT_TARGET`` (space
#: separated, e.g. ``all``) builds others.
TARGETS = tuple(os.environ.get("UAVMANEUVER_INTERRUPT_TARGET", "").split()) or (
    "claims_illustrative", "fig2_ensemble", "notebooks")


@pytest.fixture(scope="module")
def interrupted_run(workflow_snapshot, tmp_path_factory):
    """A run of ``TARGETS`` on another fresh copy, interrupted (SIGINT to its process group, as
    Ctrl-C does) once two results are written and a job is known to be running (Snakemake has
    marked its outputs incomplete), then completed with ``-j RESUME_JOBS``.

    Returns (the completed run, exit code of the interrupted run, results/ files and leftover
    temporaries right after the interrupt, log of the interrupted run)."""
    workdir = wh.copy_workflow(tmp_path_factory.mktemp("interrupted") / "wf", workflow_snapshot)
    log_path = workdir.parent / "interrupted.log"
    proc = wh.start_snakemake(workdir, *TARGETS, log_path=log_path)
    try:
        started = wh.wait_for(lambda: (len(wh.result_files(workdir)) >= 2 and wh.running_jobs(workdir))
                              or proc.poll() is not None, timeout=300, poll=0.05)
        assert started and proc.poll() is None, f"the run to interrupt did not get going:\n{log_path.read_text()}"
    finally:
        code = wh.interrupt(proc, signal.SIGINT)
    after = {"files": sorted(wh.result_files(workdir)), "temporaries": wh.leftover_temporaries(workdir)}
    completed = wh.run_in(workdir, *TARGETS, jobs=RESUME_JOBS)
    return completed, code, after, log_path.read_text()


# ----------------------------------------------------------------------------------------------
# 7, 8. Interrupt safety and reproducibility
# ----------------------------------------------------------------------------------------------


def test_interrupted_run_resumes_cleanly(interrupted_run):
    completed, code, after, log = interrupted_run
    assert code != 0, f"the run finished before it could be interrupted:\n{wh.tail(log)}"
    assert "100%) done" not in log
    assert after["files"], "the interrupted run had not written anything yet"
    wh.assert_ok(completed.proc, "the run completing the interrupted one")
    assert not wh.leftover_temporaries(completed.workdir), wh.leftover_temporaries(completed.workdir)
    for path in [p for f, p in wh.result_files(completed.workdir).items() if f.endswith(".npz")]:
        wh.load_artifact(path)  # raises on a truncated or corrupt file
    assert wh.NOTHING_TO_DO in wh.run_snakemake(completed.workdir, "-n", *TARGETS).stdout


def test_interrupt_leaves_no_temporaries(interrupted_run):
    """Right after the interrupt (before the rerun), no partial file is left under results/."""
    _, _, after, log = interrupted_run
    assert not after["temporaries"], f"left behind by the interrupt: {after['temporaries']}\n{wh.tail(log, 30)}"


def test_reproducible_across_runs_and_cores(pipeline_run, interrupted_run):
    """The whole DAG with -j2 in one go, and ``TARGETS`` with -j2 interrupted then completed with
    -j RESUME_JOBS, give the same bytes for every file the second run wrote under results/, the
    notebook HTML included (its cell ids are numbered, not random, and it records no timings)."""
    completed = interrupted_run[0]
    wh.assert_ok(completed.proc, "the second run")
    first, second = wh.result_files(pipeline_run.workdir), wh.result_files(completed.workdir)
    assert any(f.endswith(".html") for f in second) and any("/cities/" in f for f in second), sorted(second)
    assert not set(second) - set(first), sorted(set(second) - set(first))
    differ = [f for f in second if first[f].read_bytes() != second[f].read_bytes()]
    assert not differ, f"differ between the two runs: {differ}"
