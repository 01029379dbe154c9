"""The pipeline gives the same results on SLURM as on a single machine.

The test starts a real one-node SLURM cluster on 127.0.0.1 (see ``tests/slurm/cluster.py``),
builds ``TARGETS`` of the workflow on ``config/test.yaml`` through the SLURM executor plugin with
the profile in ``tests/slurm/profile``, and requires every result file it wrote to be
byte-identical to the same file of the session's local run of the whole pipeline.

It needs root, the SLURM daemons and munge (``bash tests/slurm/install.sh``) and
``snakemake-executor-plugin-slurm``; without them it is skipped with the reason. Run it with::

    python -m pytest tests/test_slurm.py -m slurm -x -q

Environment variables:

``UAVMANEUVER_SLURM_TARGET``
    Snakemake target(s) to build instead of ``TARGETS`` (space separated), e.g. ``all``.
``UAVMANEUVER_SLURM_TIMEOUT``
    Time limit in seconds for the Snakemake run (default 1800; it takes about 1-2 min, but on a
    saturated machine every job and every status poll of the executor plugin is slower).
``UAVMANEUVER_SLURM_START_TIMEOUT``
    Deadline in seconds of each step of the cluster's start (default 300; polled, so a quiet
    machine starts the cluster in seconds).
``UAVMANEUVER_SLURM_LOCK_TIMEOUT``
    How long to wait for another run's test cluster on this machine to stop (default 1800).
"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import workflow_helpers as wh
import yaml

from uavmaneuver import names
from uavmaneuver.pipeline.configuration import seed_batches

REPO = Path(__file__).resolve().parents[1]
CLUSTER_MODULE = REPO / "tests" / "slurm" / "cluster.py"
TEST_PROFILE = REPO / "tests" / "slurm" / "profile"


def first_batch_runs(*policies: str) -> tuple[str, ...]:
    """The first seed batch's run files of `policies` on the test config's illustrative city."""
    config = wh.load_test_config(REPO)
    first, last = seed_batches(config["seeds"], config["seeds_per_job"])[0]
    return tuple(f"{wh.RESULTS}/runs/{names.MAIN_SCENARIO}/{names.PAPER_LEARNING_SET}/{policy}/"
                 f"{names.DEFAULT_EXPERT[policy]}/seeds{first}-{last}.npz" for policy in policies)


#: What goes through SLURM by default: the illustrative city's runs of a pre-trained learner and of
#: the oracle, five jobs of every kind the profile submits (scenario, expected rates, pre-training,
#: simulation), three deep. A SLURM job costs the machine about 9 CPU-s more than a local one
#: (``benchmarks/bench_slurm_jobs.py``), so the test submits few; ``$UAVMANEUVER_SLURM_TARGET``
#: builds others (``fig2 fig4``: 11 jobs).
TARGETS = first_batch_runs("enhanced_plos", "oracle")
#: Seconds the Snakemake run may take before it is stopped.
SNAKEMAKE_TIMEOUT = float(os.environ.get("UAVMANEUVER_SLURM_TIMEOUT", 30 * 60))
#: Jobs queued at once, as the profile says (the helpers' -j2 would override it). More jobs than
#: the node's cores keep a job pending in SLURM, so it starts the moment a core frees instead of
#: after the plugin's next status poll (whose interval grows by 10 s per poll that finds no job
#: finished).
PROFILE_JOBS = int(yaml.safe_load((TEST_PROFILE / "config.yaml").read_text())["jobs"])

pytestmark = pytest.mark.slurm


def _load_cluster_module():
    spec = importlib.util.spec_from_file_location("uavmaneuver_test_slurm_cluster", CLUSTER_MODULE)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look the module up by name
    spec.loader.exec_module(module)
    return module


cluster = _load_cluster_module()


def targets() -> list[str]:
    return os.environ.get("UAVMANEUVER_SLURM_TARGET", "").split() or list(TARGETS)


def slurm_env(cluster_env: dict[str, str]) -> dict[str, str]:
    """The cluster's environment without job-scoped SLURM variables of an enclosing job."""
    return {k: v for k, v in cluster_env.items() if not k.startswith(("SLURM_", "SBATCH_", "SRUN_")) or k == "SLURM_CONF"}


def run_on_cluster(workdir: Path, info, timeout: float = SNAKEMAKE_TIMEOUT) -> subprocess.CompletedProcess:
    """Snakemake :func:`targets` in the workflow copy `workdir` through the test cluster `info`,
    with the test's profile (``benchmarks/bench_slurm_jobs.py`` runs it too)."""
    return wh.run_snakemake(workdir, *targets(), "--workflow-profile", str(TEST_PROFILE), jobs=PROFILE_JOBS,
                            env=wh.env_for(workdir, base=slurm_env(info.env())), timeout=timeout)


def describe_difference(a: Path, b: Path) -> str:
    da, db = a.read_bytes(), b.read_bytes()
    first = next((i for i, (x, y) in enumerate(zip(da, db)) if x != y), min(len(da), len(db)))
    text = f"sizes {len(da)} vs {len(db)} bytes, first difference at byte {first}"
    if a.suffix == ".npz":  # name the arrays that differ, to point at the cause
        try:
            import numpy as np

            with np.load(a, allow_pickle=False) as na, np.load(b, allow_pickle=False) as nb:
                keys = sorted(set(na.files) | set(nb.files))
                bad = [
                    k for k in keys
                    if k not in na.files or k not in nb.files
                    or not np.array_equal(na[k], nb[k], equal_nan=na[k].dtype.kind in "fc")
                ]
            text += f"; arrays differing: {bad or 'none (container bytes only)'}"
        except Exception as exc:  # diagnostic only
            text += f"; could not compare arrays: {exc}"
    return text


def diagnostics(info, workdir: Path, queue: str | None = None) -> str:
    """What to look at when the SLURM run failed: the queue, the daemons' logs, the last job logs."""
    if queue is None:
        try:
            queue = info.run("squeue", "-h", "-t", "all", "-o", "%i %j %T %r", deadline=120).stdout
        except cluster.SlurmCommandError as exc:
            queue = str(exc)
    parts = [f"----- squeue -t all -----\n{queue}", info.read_logs()]
    job_logs = sorted((workdir / ".snakemake" / "slurm_logs").rglob("*.log"), key=lambda p: p.stat().st_mtime)
    for log in job_logs[-3:]:
        parts.append(f"----- {log.relative_to(workdir)} -----\n{wh.tail(log.read_text(errors='replace'), 30)}")
    return "\n".join(parts)


def test_slurm_run_matches_local_run(workflow_snapshot, tmp_path, request):
    """The local run is asked for only once the SLURM run is done: the two run at the same time,
    and the SLURM run, which spends much of its time waiting for the scheduler, costs the suite
    little more than its own jobs."""
    try:
        cluster.check_available()
    except cluster.SlurmUnavailable as exc:
        pytest.skip(f"SLURM test cluster unavailable: {exc.reason}")
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        pytest.skip("snakemake-executor-plugin-slurm is not installed (pip install '.[slurm]')")
    assert (TEST_PROFILE / "config.yaml").is_file(), TEST_PROFILE

    workdir = wh.copy_workflow(tmp_path / "wf", workflow_snapshot)
    # The context manager stops every daemon it started, also when Snakemake fails.
    with cluster.slurm_cluster(tmp_path / "cluster") as info:
        try:
            proc = run_on_cluster(workdir, info)
        except subprocess.TimeoutExpired as exc:
            pytest.fail(f"the SLURM run took more than {SNAKEMAKE_TIMEOUT:.0f} s (UAVMANEUVER_SLURM_TIMEOUT):\n"
                        f"{wh.tail(exc.output or '')}\n{diagnostics(info, workdir)}")
        # retried with a generous timeout: a loaded controller answers slowly
        queue = info.run("squeue", "-h", "-t", "all", "-o", "%i %j %T").stdout
        details = diagnostics(info, workdir, queue) if proc.returncode != 0 else ""
    assert proc.returncode == 0, (f"the SLURM run failed with exit code {proc.returncode}:\n"
                                  f"{wh.tail(proc.stdout)}\n{details}")

    # at least one job really went through the scheduler
    submitted = re.findall(r"submitted with SLURM jobid (\d+)", proc.stdout)
    slurm_logs = sorted((workdir / ".snakemake" / "slurm_logs").rglob("*.log"))
    assert submitted, "no job was submitted to SLURM (were all rules local?)\n" + wh.tail(proc.stdout)
    assert slurm_logs, "the SLURM executor left no job logs in .snakemake/slurm_logs"
    completed = [line for line in queue.splitlines() if line.split()[-1:] == ["COMPLETED"]]
    assert completed, f"squeue shows no completed job:\n{queue}"
    print(f"{len(submitted)} SLURM jobs submitted, {len(completed)} completed, {len(slurm_logs)} job logs")

    # every file the SLURM run wrote equals the local run's
    pipeline_run = request.getfixturevalue("pipeline_run")
    slurm_files, local_files = wh.result_files(workdir), wh.result_files(pipeline_run.workdir)
    assert slurm_files, "the SLURM run wrote no result files"
    missing = sorted(set(slurm_files) - set(local_files))
    assert not missing, f"written by the SLURM run only: {missing}"
    different = [f"{rel}: {describe_difference(local_files[rel], path)}" for rel, path in slurm_files.items()
                 if local_files[rel].read_bytes() != path.read_bytes()]
    assert not different, (f"{len(different)} of {len(slurm_files)} result files differ between the local "
                           f"and the SLURM run (kept in {tmp_path}):\n  " + "\n  ".join(different))
