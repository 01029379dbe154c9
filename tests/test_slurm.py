"""The pipeline gives the same results on SLURM as on a single machine.

The test starts a real one-node SLURM cluster on 127.0.0.1 (see
``tests/slurm/cluster.py``), runs the workflow twice on ``config/test.yaml``
-- once with the local executor, once through the SLURM executor plugin with
the profile in ``tests/slurm/profile`` -- and requires every result file to be
byte-identical between the two runs.

It needs root, the SLURM daemons and munge (``bash tests/slurm/install.sh``)
and ``snakemake-executor-plugin-slurm``; without them it is skipped with the
reason.  Run it with::

    python -m pytest tests/test_slurm.py -m slurm -x -q

Environment variables:

``UAVMANEUVER_SLURM_TARGET``
    Snakemake target(s) to build instead of ``TARGET`` (space separated).
``UAVMANEUVER_SLURM_TIMEOUT``
    Time limit in seconds for each Snakemake run (default 900).
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
CLUSTER_MODULE = REPO / "tests" / "slurm" / "cluster.py"
TEST_PROFILE = REPO / "tests" / "slurm" / "profile"
CONFIGFILE = "config/test.yaml"

#: Default target; override with $UAVMANEUVER_SLURM_TARGET.
TARGET = "all"
#: Seconds each Snakemake invocation may take before it is stopped.
SNAKEMAKE_TIMEOUT = float(os.environ.get("UAVMANEUVER_SLURM_TIMEOUT", 15 * 60))

#: What the workflow consists of, relative to the repository root.  The
#: package is installed in the environment; in addition its source tree
#: (``src/``) is snapshotted once and put first on PYTHONPATH, so that both
#: runs use the very same code even if the checkout changes while the test
#: runs (with an editable install they would otherwise see the live tree).
PACKAGE_SRC = "src"
REQUIRED_ITEMS = ("Snakefile", "workflow", "config")
OPTIONAL_ITEMS = ("profiles", "notebooks", "paper")
COPY_IGNORE = shutil.ignore_patterns(
    "__pycache__", "*.pyc", ".snakemake", ".ipynb_checkpoints", "results", "logs"
)

pytestmark = pytest.mark.slurm


def _load_cluster_module():
    spec = importlib.util.spec_from_file_location("uavmaneuver_test_slurm_cluster", CLUSTER_MODULE)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look the module up by name
    spec.loader.exec_module(module)
    return module


cluster = _load_cluster_module()


def targets() -> list[str]:
    chosen = os.environ.get("UAVMANEUVER_SLURM_TARGET", "").split()
    return chosen or [TARGET]


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------


def copy_workflow(dest: Path) -> Path:
    """Copy the workflow (not its results) into ``dest``."""
    dest.mkdir(parents=True)
    for name in REQUIRED_ITEMS + OPTIONAL_ITEMS:
        src = REPO / name
        if not src.exists():
            if name in REQUIRED_ITEMS:
                raise AssertionError(f"workflow item missing from the repository: {src}")
            continue
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=COPY_IGNORE, symlinks=True)
        else:
            shutil.copy2(src, dest / name)
    return dest


def snapshot_package(dest: Path) -> Path | None:
    """Copy the package source to ``dest`` (once) and return it, if there is one."""
    src = REPO / PACKAGE_SRC
    if not src.is_dir():
        return None
    if not dest.exists():
        shutil.copytree(src, dest, ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info"))
    return dest


def base_env(env: dict[str, str] | None = None, package_dir: Path | None = None) -> dict[str, str]:
    """Environment shared by both runs.

    The venv's ``bin`` goes first on PATH so that scripts and notebooks find
    the same tools in local and SLURM jobs (sbatch exports the environment),
    and the package snapshot, if given, goes first on PYTHONPATH.
    ``SOURCE_DATE_EPOCH`` pins the timestamps matplotlib writes into PDF/SVG
    files, and ``PYTHONHASHSEED`` pins str hashing, so that both runs see the
    same conditions.
    """
    env = dict(os.environ if env is None else env)
    for key in list(env):
        if key.startswith(("SLURM_", "SBATCH_", "SRUN_")) and key != "SLURM_CONF":
            del env[key]
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    if package_dir is not None:
        env["PYTHONPATH"] = os.pathsep.join(
            [str(package_dir)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
        )
    env.setdefault("SOURCE_DATE_EPOCH", "1700000000")
    env.setdefault("PYTHONHASHSEED", "0")
    env.setdefault("MPLBACKEND", "Agg")
    return env


def run_snakemake(workdir: Path, extra_args: list[str], env: dict[str, str], label: str) -> str:
    """Run Snakemake in ``workdir``; fail with its output if it fails or hangs."""
    cmd = [sys.executable, "-m", "snakemake", "--configfile", CONFIGFILE, *extra_args, *targets()]
    log_path = workdir.parent / f"snakemake-{label}.log"  # outside the moved tree
    started = time.monotonic()
    with open(log_path, "wb") as log:
        proc = subprocess.Popen(
            cmd, cwd=workdir, env=env, stdin=subprocess.DEVNULL,
            stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
        )
        timed_out = False
        try:
            proc.wait(timeout=SNAKEMAKE_TIMEOUT)
        except subprocess.TimeoutExpired:
            timed_out = True
            # SIGTERM lets Snakemake cancel its SLURM jobs and local children;
            # if it does not exit, kill the process group it leads (and only it).
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=30)
        finally:
            if proc.poll() is None:  # e.g. KeyboardInterrupt during wait()
                proc.kill()
                proc.wait()
    elapsed = time.monotonic() - started
    output = log_path.read_text(errors="replace")
    print(f"[{label}] {' '.join(cmd)}\n[{label}] exit code {proc.returncode} after {elapsed:.1f} s")
    if timed_out or proc.returncode != 0:
        reason = f"timed out after {SNAKEMAKE_TIMEOUT:.0f} s" if timed_out else f"exit code {proc.returncode}"
        pytest.fail(
            f"snakemake ({label}) {reason} in {workdir}\n"
            f"command: {' '.join(cmd)}\n"
            f"----- output (last 20000 chars of {log_path}) -----\n{output[-20000:]}",
            pytrace=False,
        )
    return output


def is_compared(rel: Path) -> bool:
    """Result files that must agree: everything except logs and benchmarks."""
    parts = {p.lower() for p in rel.parts[:-1]}
    name = rel.name.lower()
    if parts & {"log", "logs"} or name.endswith(".log"):
        return False
    if name.endswith(".tsv") and (parts & {"benchmark", "benchmarks"} or "benchmark" in name):
        return False
    return True


def result_files(root: Path) -> dict[str, Path]:
    results = root / "results"
    if not results.is_dir():
        return {}
    return {
        str(path.relative_to(results)): path
        for path in sorted(results.rglob("*"))
        if path.is_file() and is_compared(path.relative_to(results))
    }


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


# --------------------------------------------------------------------------
# the test
# --------------------------------------------------------------------------


def test_slurm_run_matches_local_run(tmp_path):
    try:
        cluster.check_available()
    except cluster.SlurmUnavailable as exc:
        pytest.skip(f"SLURM test cluster unavailable: {exc.reason}")
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        pytest.skip("snakemake-executor-plugin-slurm is not installed (pip install '.[slurm]')")
    if not (REPO / "Snakefile").exists():
        pytest.skip(f"no workflow yet: {REPO / 'Snakefile'} does not exist")
    assert (TEST_PROFILE / "config.yaml").is_file(), TEST_PROFILE

    # Both runs happen in the same absolute directory (one after the other,
    # each in a fresh copy), so outputs that happen to embed the working
    # directory cannot make them differ.  Each tree is moved aside afterwards.
    workdir = tmp_path / "wf"
    local_dir, slurm_dir = tmp_path / "local", tmp_path / "slurm"

    package_dir = snapshot_package(tmp_path / "src")

    # 1. plain local run
    copy_workflow(workdir)
    run_snakemake(workdir, ["-j2"], base_env(package_dir=package_dir), "local")
    workdir.rename(local_dir)

    # 2. the same workflow through SLURM; the context manager stops every
    #    daemon it started even when Snakemake fails or the test is interrupted.
    copy_workflow(workdir)
    with cluster.slurm_cluster(tmp_path / "cluster") as info:
        output = run_snakemake(
            workdir,
            ["--workflow-profile", str(TEST_PROFILE)],
            base_env(info.env(), package_dir=package_dir),
            "slurm",
        )
        queue = subprocess.run(
            ["squeue", "-h", "-t", "all", "-o", "%i %j %T"],
            capture_output=True, text=True, env=info.env(), timeout=30,
        ).stdout
    workdir.rename(slurm_dir)

    # 3. at least one job really went through the scheduler
    submitted = re.findall(r"submitted with SLURM jobid (\d+)", output)
    slurm_logs = sorted((slurm_dir / ".snakemake" / "slurm_logs").rglob("*.log"))
    assert submitted, "no job was submitted to SLURM (were all rules local?)\n" + output[-5000:]
    assert slurm_logs, "the SLURM executor left no job logs in .snakemake/slurm_logs"
    completed = [line for line in queue.splitlines() if line.split()[-1:] == ["COMPLETED"]]
    assert completed, f"squeue shows no completed job:\n{queue}"
    print(f"{len(submitted)} SLURM jobs submitted, {len(completed)} completed, "
          f"{len(slurm_logs)} job logs")

    # 4. identical results
    local_files, slurm_files = result_files(local_dir), result_files(slurm_dir)
    assert local_files, f"the local run produced no result files under {local_dir / 'results'}"
    only_local = sorted(set(local_files) - set(slurm_files))
    only_slurm = sorted(set(slurm_files) - set(local_files))
    assert not only_local and not only_slurm, (
        f"result sets differ; only local: {only_local}; only SLURM: {only_slurm}"
    )
    different = [
        f"{rel}: {describe_difference(local_files[rel], slurm_files[rel])}"
        for rel in sorted(local_files)
        if local_files[rel].read_bytes() != slurm_files[rel].read_bytes()
    ]
    assert not different, (
        f"{len(different)} of {len(local_files)} result files differ between the local "
        f"and the SLURM run (kept in {tmp_path}):\n  " + "\n  ".join(different)
    )
