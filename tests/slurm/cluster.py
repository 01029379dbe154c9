"""Start and stop a throw-away, one-node SLURM cluster on the loopback interface.

The cluster exists only to check that the pipeline behaves the same when its
jobs are submitted through the SLURM executor as when they run locally.  It is
deliberately small and self-contained: no Snakemake code is imported here.

Usage::

    with slurm_cluster(tmp_path) as info:
        subprocess.run(["sbatch", "-p", info.partition, "--wrap", "true"])

Requirements (checked up front, ``SlurmUnavailable`` is raised otherwise):

* the process runs as root (the daemons, the munge key and
  ``/etc/slurm/slurm.conf`` all need it);
* ``slurmctld``, ``slurmd``, ``munged`` and the client tools are on ``PATH``
  (``bash tests/slurm/install.sh`` installs them on Debian/Ubuntu);
* a system user ``munge`` exists (created by the Debian ``munge`` package).

Why ``/etc/slurm/slurm.conf`` and not ``SLURM_CONF``: the executor plugin
starts each job step with most ``SLURM_*`` variables removed, so ``srun``
inside a job only finds the configuration at its compiled-in default path.
Any file already there is moved aside and put back when the cluster stops.

Only processes started by this module are ever signalled, and always by the
PID that ``subprocess.Popen`` returned.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import pwd
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import time
from pathlib import Path
from typing import Iterator

__all__ = ["SlurmUnavailable", "ClusterInfo", "slurm_cluster", "SLURM_CONF"]

SLURM_CONF = Path("/etc/slurm/slurm.conf")
PARTITION = "debug"
CLUSTER_NAME = "uavmtest"
REQUIRED_TOOLS = (
    "munged",
    "munge",
    "unmunge",
    "slurmctld",
    "slurmd",
    "sinfo",
    "squeue",
    "sbatch",
    "srun",
    "scancel",
    "scontrol",
)


class SlurmUnavailable(RuntimeError):
    """The machine cannot host the test cluster; ``reason`` says why."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


class ClusterStartError(RuntimeError):
    """A daemon was started but the cluster did not become usable."""


@dataclasses.dataclass(frozen=True)
class ClusterInfo:
    """What a caller needs to know about the running cluster."""

    partition: str
    nodename: str
    cpus: int
    real_memory_mb: int
    conf_path: Path
    workdir: Path
    munge_socket: Path
    logs: dict[str, Path]

    def env(self, base: dict[str, str] | None = None) -> dict[str, str]:
        """An environment for client commands: stale SLURM_* variables removed."""
        env = dict(os.environ if base is None else base)
        for key in list(env):
            if key.startswith("SLURM_") or key.startswith("SBATCH_") or key.startswith("SRUN_"):
                del env[key]
        env["SLURM_CONF"] = str(self.conf_path)
        return env

    def read_logs(self, tail_chars: int = 4000) -> str:
        """The end of every daemon log, for error messages."""
        parts = []
        for name, path in self.logs.items():
            try:
                text = path.read_text(errors="replace")
            except OSError as exc:  # pragma: no cover - diagnostic only
                text = f"<unreadable: {exc}>"
            parts.append(f"----- {name} ({path}) -----\n{text[-tail_chars:]}")
        return "\n".join(parts)


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------


def _which(tool: str) -> str | None:
    """Like ``shutil.which`` but also looks in the sbin dirs, where the daemons live."""
    path = os.pathsep.join([os.environ.get("PATH", os.defpath), "/usr/sbin", "/sbin"])
    return shutil.which(tool, path=path)


def check_available() -> dict[str, str]:
    """Raise ``SlurmUnavailable`` unless the cluster can be started here.

    Returns the absolute path of every required tool.
    """
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        raise SlurmUnavailable("the test SLURM cluster must be started as root")
    found = {tool: _which(tool) for tool in REQUIRED_TOOLS}
    missing = [tool for tool, path in found.items() if path is None]
    if missing:
        raise SlurmUnavailable(
            "missing on PATH: " + ", ".join(missing) + " (run: bash tests/slurm/install.sh)"
        )
    try:
        pwd.getpwnam("munge")
    except KeyError:
        raise SlurmUnavailable("no 'munge' system user (install the munge package)") from None
    return found


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _node_hardware(slurmd: str = "slurmd") -> dict[str, str]:
    """Parse the first line of ``slurmd -C`` into key/value pairs."""
    out = subprocess.run(
        [slurmd, "-C"], capture_output=True, text=True, timeout=30, check=True
    ).stdout
    first = out.strip().splitlines()[0]
    fields = dict(item.split("=", 1) for item in first.split() if "=" in item)
    if "NodeName" not in fields or "CPUs" not in fields:
        raise ClusterStartError(f"unexpected 'slurmd -C' output: {out!r}")
    return fields


def render_slurm_conf(
    *,
    controller: str,
    hardware: dict[str, str],
    state_dir: Path,
    spool_dir: Path,
    log_dir: Path,
    munge_socket: Path,
    ctld_port: int,
    slurmd_port: int,
) -> str:
    """Text of a slurm.conf for one node that is both controller and worker."""
    node = hardware["NodeName"]
    # Leave a little head-room below the detected memory: if the configured
    # value exceeded what slurmd measures, the node would be marked invalid.
    real_memory = max(int(int(hardware.get("RealMemory", "1024")) * 0.95), 256)
    hw_keys = ("CPUs", "Boards", "SocketsPerBoard", "CoresPerSocket", "ThreadsPerCore")
    hw = " ".join(f"{key}={hardware[key]}" for key in hw_keys if key in hardware)
    return f"""\
# Generated by tests/slurm/cluster.py for a temporary one-node test cluster.
ClusterName={CLUSTER_NAME}
SlurmctldHost={controller}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={munge_socket}
MpiDefault=none
SwitchType=switch/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
# A job whose launch fails must fail, not sit requeued-and-held forever.
JobRequeue=0
MailProg=/bin/true
# Keep finished jobs visible to squeue long enough for the executor plugin,
# which polls squeue because there is no accounting database.
MinJobAge=600
InactiveLimit=0
KillWait=5
Waittime=0
SlurmctldTimeout=30
SlurmdTimeout=60
StateSaveLocation={state_dir / "ctld"}
SlurmdSpoolDir={spool_dir}
SlurmctldPidFile={state_dir / "slurmctld.pid"}
SlurmdPidFile={state_dir / "slurmd.pid"}
SlurmctldLogFile={log_dir / "slurmctld.log"}
SlurmdLogFile={log_dir / "slurmd.log"}
SlurmctldDebug=info
SlurmdDebug=info
NodeName={node} NodeAddr=127.0.0.1 NodeHostname={node} {hw} RealMemory={real_memory} State=UNKNOWN
PartitionName={PARTITION} Nodes={node} Default=YES MaxTime=INFINITE State=UP
"""


def _stop_process(proc: subprocess.Popen | None, timeout: float = 10.0) -> None:
    """SIGTERM the given child by PID, then SIGKILL if it does not exit."""
    if proc is None or proc.poll() is not None:
        return
    try:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(timeout=timeout)
    except ProcessLookupError:  # already gone
        pass


def _cancel_jobs(env: dict[str, str], timeout: float = 15.0) -> None:
    """Cancel every job still known to *our* controller and wait for them."""
    try:
        out = subprocess.run(
            ["squeue", "-h", "-o", "%i %T"], capture_output=True, text=True, env=env, timeout=10
        ).stdout
    except (OSError, subprocess.SubprocessError):
        return
    active = [
        line.split()[0]
        for line in out.splitlines()
        if line.split() and line.split()[-1] in {"PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "SUSPENDED"}
    ]
    if not active:
        return
    subprocess.run(["scancel", *active], env=env, timeout=10, capture_output=True)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        out = subprocess.run(
            ["squeue", "-h", "-t", "PD,R,CF,CG,S", "-o", "%i"],
            capture_output=True, text=True, env=env, timeout=10,
        ).stdout
        if not out.strip():
            return
        time.sleep(0.5)


def _raise_system_exit(signum, frame):
    raise SystemExit(128 + signum)


def _wait_until(predicate, timeout: float, interval: float = 0.5) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(interval)
    return predicate()


# --------------------------------------------------------------------------
# the context manager
# --------------------------------------------------------------------------


@contextlib.contextmanager
def slurm_cluster(workdir: os.PathLike | str, timeout: float = 30.0) -> Iterator[ClusterInfo]:
    """Run munged, slurmctld and slurmd for the duration of the ``with`` block.

    ``workdir`` receives the controller state and all logs.  Two things live
    in a short private directory under ``/tmp`` instead: the munge files,
    because ``munged`` runs as user ``munge`` and may not be able to reach
    ``workdir`` (pytest's temp dirs are private to root), and the slurmd
    spool, because slurmstepd puts Unix sockets there and their paths must
    stay below 108 bytes.

    While the block runs, SIGTERM is turned into ``SystemExit`` (main thread
    only) so that a terminated test run still stops the daemons.
    """
    tools = check_available()
    workdir = Path(workdir).resolve()
    base = workdir / "slurm-cluster"
    state_dir, log_dir = base / "state", base / "log"
    for path in (state_dir / "ctld", log_dir):
        path.mkdir(parents=True, exist_ok=True)

    munge_user = pwd.getpwnam("munge")
    short_tmp = "/tmp" if os.path.isdir("/tmp") else None
    runtime_dir = Path(tempfile.mkdtemp(prefix="uavm-slurm-", dir=short_tmp))
    runtime_dir.chmod(0o755)
    spool_dir = runtime_dir / "spool"
    spool_dir.mkdir()
    munge_dir = runtime_dir / "munge"
    munge_dir.mkdir()
    munge_socket = munge_dir / "munge.socket"
    # slurmstepd creates sockets named like "<node>_<jobid>.<stepid>" there
    if len(str(spool_dir)) + 40 > 107:
        shutil.rmtree(runtime_dir, ignore_errors=True)
        raise SlurmUnavailable(f"temp dir path too long for Unix sockets: {spool_dir}")
    logs = {
        "munged": munge_dir / "munged.log",
        "slurmctld": log_dir / "slurmctld.log",
        "slurmd": log_dir / "slurmd.log",
        "slurmctld-stdout": log_dir / "slurmctld.out",
        "slurmd-stdout": log_dir / "slurmd.out",
    }

    procs: dict[str, subprocess.Popen] = {}
    handles = []
    backup: Path | None = None
    conf_written = False
    conf_dir_created = False
    info: ClusterInfo | None = None
    previous_sigterm = None
    if threading.current_thread() is threading.main_thread():
        previous_sigterm = signal.signal(signal.SIGTERM, _raise_system_exit)

    def _fail(message: str) -> ClusterStartError:
        details = info.read_logs() if info is not None else ""
        for name, proc in procs.items():
            code = proc.poll()
            if code is not None:
                message += f"\n{name} exited with code {code}"
        return ClusterStartError(f"{message}\n{details}")

    try:
        # ---- munge -------------------------------------------------------
        key = munge_dir / "munge.key"
        key.write_bytes(os.urandom(1024))
        for path in (munge_dir, key):
            os.chown(path, munge_user.pw_uid, munge_user.pw_gid)
        # 0755: munged refuses group/world-writable dirs, root clients need to
        # reach the socket.  The key itself stays private to munge.
        munge_dir.chmod(0o755)
        key.chmod(0o600)
        procs["munged"] = subprocess.Popen(
            [
                tools["munged"], "--foreground", "--force",
                f"--socket={munge_socket}",
                f"--key-file={key}",
                f"--pid-file={munge_dir / 'munged.pid'}",
                f"--log-file={logs['munged']}",
                f"--seed-file={munge_dir / 'munged.seed'}",
            ],
            user=munge_user.pw_uid,
            group=munge_user.pw_gid,
            extra_groups=[],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )

        def _munge_ok() -> bool:
            if procs["munged"].poll() is not None:
                raise _fail("munged exited during start-up")
            if not munge_socket.exists():
                return False
            cred = subprocess.run(
                [tools["munge"], "-n", "-S", str(munge_socket)], capture_output=True, timeout=10
            )
            if cred.returncode != 0:
                return False
            check = subprocess.run(
                [tools["unmunge"], "-S", str(munge_socket)], input=cred.stdout,
                capture_output=True, timeout=10,
            )
            return check.returncode == 0

        if not _wait_until(_munge_ok, timeout):
            raise _fail("munged did not answer on its socket in time")

        # ---- slurm.conf ----------------------------------------------------
        hardware = _node_hardware(tools["slurmd"])
        controller = socket.gethostname().split(".")[0]
        conf_text = render_slurm_conf(
            controller=controller,
            hardware=hardware,
            state_dir=state_dir,
            spool_dir=spool_dir,
            log_dir=log_dir,
            munge_socket=munge_socket,
            ctld_port=_free_port(),
            slurmd_port=_free_port(),
        )
        if not SLURM_CONF.parent.exists():
            SLURM_CONF.parent.mkdir(parents=True)
            conf_dir_created = True
        if SLURM_CONF.exists() or SLURM_CONF.is_symlink():
            backup = SLURM_CONF.with_name(f"slurm.conf.uavm-backup-{os.getpid()}")
            os.replace(SLURM_CONF, backup)
        SLURM_CONF.write_text(conf_text)
        conf_written = True
        (base / "slurm.conf").write_text(conf_text)  # copy kept for debugging

        info = ClusterInfo(
            partition=PARTITION,
            nodename=hardware["NodeName"],
            cpus=int(hardware["CPUs"]),
            real_memory_mb=int(conf_text.split("RealMemory=")[1].split()[0]),
            conf_path=SLURM_CONF,
            workdir=base,
            munge_socket=munge_socket,
            logs=logs,
        )
        env = info.env()

        # ---- slurm daemons -------------------------------------------------
        for name, cmd in (
            ("slurmctld", [tools["slurmctld"], "-D", "-i", "-f", str(SLURM_CONF)]),
            ("slurmd", [tools["slurmd"], "-D", "-f", str(SLURM_CONF)]),
        ):
            handle = open(logs[f"{name}-stdout"], "wb")
            handles.append(handle)
            procs[name] = subprocess.Popen(
                cmd,
                env=env,
                stdin=subprocess.DEVNULL,
                stdout=handle,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )

        def _node_idle() -> bool:
            for name, proc in procs.items():
                if proc.poll() is not None:
                    raise _fail(f"{name} exited during start-up")
            res = subprocess.run(
                ["sinfo", "-h", "-N", "-n", info.nodename, "-o", "%t"],
                capture_output=True, text=True, env=env, timeout=10,
            )
            return res.returncode == 0 and res.stdout.strip() == "idle"

        if not _wait_until(_node_idle, timeout):
            state = subprocess.run(
                ["scontrol", "show", "node", info.nodename],
                capture_output=True, text=True, env=env, timeout=10,
            )
            raise _fail(
                f"node {info.nodename} did not become idle within {timeout:.0f} s\n"
                f"scontrol show node:\n{state.stdout}{state.stderr}"
            )

        yield info

    finally:
        if previous_sigterm is not None:
            signal.signal(signal.SIGTERM, previous_sigterm)
        if info is not None and "slurmctld" in procs and procs["slurmctld"].poll() is None:
            with contextlib.suppress(Exception):
                _cancel_jobs(info.env())
        for name in ("slurmd", "slurmctld", "munged"):
            with contextlib.suppress(Exception):
                _stop_process(procs.get(name))
        for handle in handles:
            with contextlib.suppress(Exception):
                handle.close()
        if conf_written:
            with contextlib.suppress(FileNotFoundError):
                SLURM_CONF.unlink()
        if backup is not None:
            os.replace(backup, SLURM_CONF)
        elif conf_dir_created:
            with contextlib.suppress(OSError):
                SLURM_CONF.parent.rmdir()
        # keep the munge log next to the others, then drop the private dir
        with contextlib.suppress(Exception):
            if logs["munged"].exists():
                shutil.copy(logs["munged"], log_dir / "munged.log")
        shutil.rmtree(runtime_dir, ignore_errors=True)


if __name__ == "__main__":  # manual smoke test: python tests/slurm/cluster.py [DIR]
    import sys

    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="uavm-slurm-"))
    try:
        with slurm_cluster(target) as cluster:
            print(f"cluster up: node={cluster.nodename} cpus={cluster.cpus} "
                  f"mem={cluster.real_memory_mb} MB, state in {cluster.workdir}")
            subprocess.run(["sinfo"], env=cluster.env(), check=False)
            job = subprocess.run(
                ["srun", "-p", cluster.partition, "-n1", "--mem=100", "hostname"],
                env=cluster.env(), capture_output=True, text=True, timeout=60,
            )
            print(f"srun rc={job.returncode} out={job.stdout.strip()!r} err={job.stderr.strip()!r}")
    except SlurmUnavailable as exc:
        print(f"SLURM unavailable: {exc.reason}")
        sys.exit(2)
