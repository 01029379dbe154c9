"""Helpers for the workflow integration tests: copy the workflow into a scratch folder, run
Snakemake there as a subprocess and read what it reports.

A test module first takes one snapshot of the repository's workflow and package source
(:func:`snapshot`), then makes every scratch copy from that snapshot (:func:`copy_workflow`), so
that all runs of one test session see the same code even if the repository changes meanwhile
(every artifact records a hash of the package source, and the runs are compared byte for byte).

Each copy is laid out like a checkout: its own package source (``<copy>/src/uavmaneuver``) next
to ``pyproject.toml``, so it can be installed (``pip install -e <copy>``, or without ``-e``), and by
default put first on ``PYTHONPATH`` for Snakemake and every job it starts (the installed package
is an editable install through a ``.pth`` path entry, which ``PYTHONPATH`` precedes). The rules
track the package's code by content (a digest of the modules each script imports is one of its
params, ``uavmaneuver.core.sources``), so in a copy they track the copy's modules, and a test can edit
a module (:func:`edited_module`) without touching the repository's ``src/``: nothing outside the
scratch folder changes, a crash cannot leave the repository edited, and other processes using the
installed package are not disturbed. Only bumping a module's mtime would change nothing: the edit
must change the bytes.
"""

from __future__ import annotations

import json
import os
import queue
import re
import shutil
import signal
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import yaml

from uavmaneuver.pipeline.validation import layered_config

REPO = Path(__file__).resolve().parents[1]
PACKAGE_SRC = REPO / "src" / "uavmaneuver"
TEST_CONFIG = "config/test.yaml"
#: Where the test config's run writes (its ``run`` key), relative to a copy.
RESULTS = "results/test"

#: What a workflow copy consists of (relative to the repository root).
WORKFLOW_ITEMS = ("Snakefile", "workflow", "config", "profiles", "notebooks", "paper", "examples",
                  "expected", "README.md", "LICENSE", "pyproject.toml", "benchmarks/bench_online.py")
_IGNORE = shutil.ignore_patterns("__pycache__", "*.pyc", ".ipynb_checkpoints", ".snakemake", "results", "logs")

#: Where the jobs of every copy keep their compiled code: the repository package's own cache,
#: which the tests in this process fill too. It holds a folder per source hash
#: (``uavmaneuver.core.jit``), so a copy with an edited module compiles afresh.
NUMBA_CACHE = PACKAGE_SRC / "__pycache__"

#: Seconds one Snakemake invocation may take before the test gives up on it.
RUN_TIMEOUT_S = float(os.environ.get("UAVMANEUVER_WORKFLOW_TIMEOUT", 900))


def snapshot(dest: Path) -> Path:
    """Copy the repository's workflow and package source (no results, logs or state) to ``dest``."""
    return _copy(REPO, PACKAGE_SRC, dest)


def copy_workflow(dest: Path, source: Path) -> Path:
    """A fresh scratch copy of the snapshot ``source`` at ``dest``."""
    return _copy(Path(source), package_dir(source), dest)


def _copy(root: Path, package: Path, dest: Path) -> Path:
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    for item in WORKFLOW_ITEMS:
        src, dst = root / item, dest / item
        if not src.exists():
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_dir():
            shutil.copytree(src, dst, ignore=_IGNORE)
        else:
            shutil.copy2(src, dst)
    shutil.copytree(package, package_dir(dest), ignore=_IGNORE)
    return dest


def package_dir(workdir: Path) -> Path:
    """The copy's own package source folder, where a checkout has it."""
    return Path(workdir) / "src" / "uavmaneuver"


@contextmanager
def edited_module(workdir: Path, module: str, package: Path | None = None):
    """Edit the copy's module `module` (its file name without ``.py``, found in whichever layer's
    subpackage holds it: a trailing comment, newer mtime) for the duration of the block; restore
    its bytes and times afterwards, whatever happens. `package`: the package folder the copy's
    jobs import, if not the copy's own ``src/uavmaneuver`` (an installed copy)."""
    with edited_file(workdir, module_file(package or package_dir(workdir), module)) as path:
        yield path


def module_file(package: Path, module: str) -> Path:
    """The one file ``<module>.py`` under the package folder `package`, in any subpackage."""
    found = sorted(Path(package).rglob(f"{module}.py"))
    if len(found) != 1:
        raise LookupError(f"{module}.py: {len(found)} files under {package}: {found}")
    return found[0]


@contextmanager
def edited_file(workdir: Path, path: Path):
    """Edit the file `path` of the copy ``workdir`` (a module: a plug-in agent's) as
    :func:`edited_module` does."""
    with exclusive(workdir):  # no copy of the folder is made meanwhile (copy_finished_run)
        yield from _edited(Path(path), workdir)


@contextmanager
def exclusive(workdir: Path):
    """Hold a lock on ``workdir`` (a file beside it) across test processes, e.g. the workers of
    pytest-xdist."""
    import fcntl

    with open(f"{workdir}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def _edited(path: Path, workdir: Path):
    original, st = path.read_bytes(), path.stat()
    newest = max([p.stat().st_mtime_ns for p in Path(workdir).joinpath("results").rglob("*") if p.is_file()],
                 default=0)
    try:
        path.write_bytes(original + b"\n# edited by a workflow test\n")
        os.utime(path, ns=(st.st_atime_ns, max(time.time_ns(), newest) + 10**9))
        yield path
    finally:
        path.write_bytes(original)
        os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))


def env_for(workdir: Path, base: dict[str, str] | None = None) -> dict[str, str]:
    """Environment for Snakemake in ``workdir``: the copy's own package first on PYTHONPATH, the
    venv's ``bin`` first on PATH, and the shared compiled-code cache (``NUMBA_CACHE``)."""
    env = dict(os.environ if base is None else base)
    package = package_dir(workdir).parent
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(package), env.get("PYTHONPATH")]))
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    env.setdefault("MPLBACKEND", "Agg")
    env.setdefault("NUMBA_CACHE_DIR", str(NUMBA_CACHE))
    return env


def snakemake_cmd(*args: str, configfile: str | list[str] = TEST_CONFIG, jobs: int = 2,
                  python: str = sys.executable) -> list[str]:
    files = [configfile] if isinstance(configfile, str) else list(configfile)
    return [python, "-m", "snakemake", f"-j{jobs}", *args, "--configfile", *files]  # targets first


class Run:
    """One Snakemake run in a scratch copy: where, how it went, what it planned."""

    def __init__(self, workdir: Path, proc, elapsed_s: float):
        self.workdir, self.proc, self.elapsed_s = workdir, proc, elapsed_s
        self.jobs = planned_jobs(proc.stdout)
        self.counts = job_counts(proc.stdout)

    def simulate_outputs(self, policies) -> list[str]:
        return [o for o in outputs_of(self.jobs, "simulate") if Path(o).parts[-3] in policies]


def run_in(workdir: Path, *args: str, jobs: int = 2) -> Run:
    t0 = time.monotonic()
    proc = run_snakemake(workdir, *args, jobs=jobs)
    return Run(workdir, proc, time.monotonic() - t0)


def copy_finished_run(run_dir: Path, dest: Path) -> Path:
    """A copy of a finished run (results, logs and Snakemake's records, times kept), as a user
    copies the folder: more targets can be built on top of it, with its own package, without
    touching the original."""
    with exclusive(run_dir):
        shutil.copytree(run_dir, dest, symlinks=True)
    return dest


def install_checkout(workdir: Path) -> dict[str, str]:
    """Install the copy ``workdir`` into a fresh venv ``<copy>/.venv`` as the README does
    (``pip install -e .``) and return the environment that uses it (its ``bin`` first on PATH, no
    PYTHONPATH). Only the package is installed: its dependencies are the running venv's, reached
    through a path entry, so the one thing that changes is where the package lives."""
    import sysconfig

    venv = Path(workdir) / ".venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    purelib = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    Path(purelib, "dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--quiet", "--no-deps",
                    "-e", str(workdir)], check=True, capture_output=True, text=True)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = os.pathsep.join([str(venv / "bin"), env.get("PATH", "")])
    env.setdefault("MPLBACKEND", "Agg")
    return env


def install_package(workdir: Path, target: Path) -> dict[str, str]:
    """Install the package of the copy ``workdir`` into the folder ``target`` without ``-e``, as
    ``pip install .`` does for a venv (a wheel's files, no link to the checkout), and return the
    environment whose jobs import it from there (``target`` alone on PYTHONPATH, the running venv's
    dependencies)."""
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
                    "--target", str(target), str(workdir)], check=True, capture_output=True, text=True)
    env = env_for(workdir)
    env["PYTHONPATH"] = str(target)
    return env


def run_snakemake(workdir: Path, *args: str, configfile: str | list[str] = TEST_CONFIG, jobs: int = 2,
                  timeout: float = RUN_TIMEOUT_S, env: dict[str, str] | None = None,
                  python: str = sys.executable) -> subprocess.CompletedProcess:
    """Run Snakemake in ``workdir`` with ``python``, ``-j jobs`` and the config files; stdout and
    stderr are merged into ``.stdout``. A dry run (``-n``) in the usual environment goes through
    :func:`dry_run`, anything else through :func:`spawn_snakemake`."""
    args = snakemake_cmd(*args, configfile=configfile, jobs=jobs, python=python)[3:]  # after "python -m snakemake"
    if "-n" in args and env is None and python == sys.executable:
        return dry_run(workdir, *args, timeout=timeout)
    return spawn_snakemake(workdir, *args, timeout=timeout, env=env, python=python)


def spawn_snakemake(workdir: Path, *args: str, timeout: float = RUN_TIMEOUT_S, env: dict[str, str] | None = None,
                    python: str = sys.executable) -> subprocess.CompletedProcess:
    """``python -m snakemake ARGS`` in ``workdir`` as a new process in its own process group, with
    `env` (default :func:`env_for`); stdout and stderr are merged into ``.stdout``. On a timeout
    the whole group (Snakemake and its jobs) is killed and ``TimeoutExpired`` raised."""
    cmd = [python, "-m", "snakemake", *args]
    env = env_for(workdir) if env is None else env
    with subprocess.Popen(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, start_new_session=True) as proc:
        try:
            out, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, _ = proc.communicate()
            raise subprocess.TimeoutExpired(cmd, timeout, output=out) from None
    return subprocess.CompletedProcess(cmd, proc.returncode, out)


#: Idle servers of :func:`dry_run` (``forked_snakemake.py``), started as needed.
_dry_run_servers: queue.SimpleQueue = queue.SimpleQueue()


def dry_run(workdir: Path, *args: str, timeout: float = RUN_TIMEOUT_S) -> subprocess.CompletedProcess:
    """``snakemake ARGS`` (a dry run: ARGS hold ``-n``) in ``workdir`` with :func:`env_for`'s
    environment, in a fresh process forked from a server that has imported Snakemake already
    (``forked_snakemake.py``): what :func:`spawn_snakemake` does, without importing Snakemake
    again. stdout and stderr are merged into ``.stdout``. Safe to call from several
    threads: each call takes an idle server, or starts one."""
    import select
    import tempfile

    assert "-n" in args, args
    cmd = [sys.executable, "-m", "snakemake", *args]
    try:
        server = _dry_run_servers.get_nowait()
    except queue.Empty:
        server = subprocess.Popen([sys.executable, str(Path(__file__).with_name("forked_snakemake.py"))],
                                  stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, start_new_session=True)
    with tempfile.NamedTemporaryFile("r", suffix=".log") as output:
        request = {"args": list(args), "cwd": str(workdir), "env": env_for(workdir), "output": output.name}
        server.stdin.write(json.dumps(request) + "\n")
        server.stdin.flush()
        if not select.select([server.stdout], [], [], timeout)[0]:
            os.killpg(server.pid, signal.SIGKILL)
            server.wait()
            raise subprocess.TimeoutExpired(cmd, timeout, output=output.read())
        reply = server.stdout.readline()
        if not reply:
            raise RuntimeError(f"the dry-run server stopped (exit code {server.wait()}) during {cmd}")
        _dry_run_servers.put(server)
        return subprocess.CompletedProcess(cmd, json.loads(reply)["code"], output.read(), "")


def _interruptible():
    """In the child before it runs: Ctrl-C's signal at its default, as a terminal gives it. A
    process started in the background by a non-interactive shell (``nohup ... &``, some CI
    runners) inherits SIGINT ignored, and Python then installs no KeyboardInterrupt handler."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def start_snakemake(workdir: Path, *args: str, log_path: Path, configfile: str = TEST_CONFIG,
                    jobs: int = 2) -> subprocess.Popen:
    """Start Snakemake in its own process group (so it can be interrupted like Ctrl-C would)."""
    log = open(log_path, "w")  # noqa: SIM115 (closed by the caller through `proc.log`)
    proc = subprocess.Popen(snakemake_cmd(*args, configfile=configfile, jobs=jobs), cwd=workdir, env=env_for(workdir),
                            stdout=log, stderr=subprocess.STDOUT, text=True, start_new_session=True,
                            preexec_fn=_interruptible)
    proc.log = log
    return proc


def interrupt(proc: subprocess.Popen, sig: int = signal.SIGINT, timeout: float = 120) -> int:
    """Send ``sig`` to the process group of ``proc`` and wait for it to exit; return its code."""
    try:
        if proc.poll() is not None:
            return proc.returncode
        os.killpg(proc.pid, sig)
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        raise
    finally:
        proc.log.close()


def wait_for(predicate, timeout: float, poll: float = 0.2) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(poll)
    return predicate()


def running_jobs(workdir: Path) -> list[str]:
    """Outputs of the jobs under way: Snakemake marks a job's outputs incomplete
    (``.snakemake/incomplete/<base64 of the path>``) when it starts the job and clears the mark
    when the job has finished, whatever the rule."""
    import base64

    marks = Path(workdir) / ".snakemake" / "incomplete"
    return sorted(base64.b64decode(p.name).decode() for p in marks.glob("*") if p.is_file()) if marks.is_dir() else []


def assert_ok(proc: subprocess.CompletedProcess, what: str = "snakemake") -> None:
    assert proc.returncode == 0, f"{what} failed with exit code {proc.returncode}:\n{tail(proc.stdout)}"


def tail(text: str, n: int = 80) -> str:
    return "\n".join(text.splitlines()[-n:])


# ----------------------------------------------------------------------------------------------
# Reading what Snakemake says
# ----------------------------------------------------------------------------------------------

NOTHING_TO_DO = "Nothing to be done"


def job_counts(output: str) -> dict[str, int]:
    """The "Job stats" table of a (dry) run as {rule: count}, without the total row."""
    counts: dict[str, int] = {}
    lines = output.splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() == "Job stats:")
    except StopIteration:
        return counts
    for line in lines[start + 1:]:
        m = re.fullmatch(r"\s*(\S+)\s+(\d+)\s*", line)
        if not m:
            continue  # header and rule lines
        if m.group(1) == "total":
            break
        counts[m.group(1)] = int(m.group(2))
    return counts


def planned_jobs(output: str) -> list[dict[str, str]]:
    """Every job block of a dry run as {"rule": ..., "output": ..., "wildcards": ..., "reason": ...,
    "benchmark": ...} (the keys its block has)."""
    jobs: list[dict[str, str]] = []
    for line in output.splitlines():
        m = re.match(r"^(?:local)?rule (\w+):\s*$", line)
        if m:
            jobs.append({"rule": m.group(1)})
            continue
        m = re.match(r"^\s+(output|wildcards|reason|benchmark): (.*)$", line)
        if m and jobs:
            jobs[-1].setdefault(m.group(1), m.group(2))
    return jobs


def outputs_of(jobs: list[dict[str, str]], rule: str) -> list[str]:
    return sorted(o.strip() for job in jobs if job["rule"] == rule for o in job.get("output", "").split(","))


# ----------------------------------------------------------------------------------------------
# Configs and results
# ----------------------------------------------------------------------------------------------


def load_test_config(workdir: Path) -> dict:
    """The test run's whole config: config/test.yaml layered over config/config.yaml."""
    return layered_config(Path(workdir) / TEST_CONFIG, base=Path(workdir) / "config" / "config.yaml")


def write_config(workdir: Path, name: str, config: dict) -> list[str]:
    """Write what an edited :func:`load_test_config` changes as ``config/<name>.yaml``, a layer
    over the test config; return the config files to pass, in order."""
    rel = f"config/{name}.yaml"
    (Path(workdir) / rel).write_text(yaml.safe_dump(changes(load_test_config(workdir), config), sort_keys=False))
    return [TEST_CONFIG, rel]


def changes(old: dict, new: dict) -> dict:
    """The layer that turns ``old`` into ``new``: changed leaves, whole lists, null for removed keys."""
    out = {k: None for k in old if k not in new}
    for key, value in new.items():
        if isinstance(value, dict) and isinstance(old.get(key), dict):
            if sub := changes(old[key], value):
                out[key] = sub
        elif key not in old or old[key] != value:
            out[key] = value
    return out


def result_files(workdir: Path) -> dict[str, Path]:
    """Every file under results/, by path relative to the copy."""
    root = Path(workdir)
    return {str(p.relative_to(root)): p for p in sorted((root / "results").rglob("*")) if p.is_file()}


def leftover_temporaries(workdir: Path) -> list[str]:
    """Temporary files of the atomic writes (``.<name>.<random>.tmp``) still under results/."""
    root = Path(workdir) / "results"
    if not root.exists():
        return []
    return sorted(str(p) for p in root.rglob("*") if p.name.startswith(".") or p.name.endswith(".tmp"))


def load_artifact(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """Load an .npz artifact without pickling: (arrays, provenance dict from meta_json)."""
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    assert "meta_json" in arrays, f"{path}: no meta_json member (members: {sorted(arrays)})"
    return arrays, json.loads(str(arrays.pop("meta_json")))


def package_source_hash(workdir: Path) -> str:
    """``uavmaneuver.core.artifacts.source_hash()`` of the copy's package, as its jobs compute it."""
    out = subprocess.run([sys.executable, "-c", "from uavmaneuver.core.artifacts import source_hash; print(source_hash())"],
                         cwd=workdir, env=env_for(workdir), capture_output=True, text=True, check=True)
    return out.stdout.strip()
