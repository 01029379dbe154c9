"""What a SLURM job costs the machine, next to the same job run locally: the SLURM test's targets.

    python benchmarks/bench_slurm_jobs.py    # as root, after bash tests/slurm/install.sh

The SLURM test (``tests/test_slurm.py``) builds its targets on a one-node test cluster on this
machine. Its jobs are started by the cluster's daemons, not by Snakemake, so ``time`` and
``getrusage`` of the test's process tree do not see their CPU time. This benchmark builds the same
targets twice in fresh copies of the workflow, as the test does: locally with ``-j2``, then through
the test cluster with the test's profile. For each it prints the CPU time the whole machine spent
(``/proc/stat``, so run it on an otherwise idle machine), the part its own process tree spent,
and the wall time; then the machine's CPU time per SLURM job beyond the local run's.
"""

import re
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import test_slurm as slurm  # noqa: E402
import workflow_helpers as wh  # noqa: E402
from cpu_time import children_cpu_s, machine_cpu_s  # noqa: E402


def timed(run):
    """(Snakemake's output, machine CPU-s, this process tree's CPU-s, wall s) of `run()`."""
    machine, tree, start = machine_cpu_s(), children_cpu_s(), time.perf_counter()
    proc = run()
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        sys.exit(f"snakemake failed ({proc.returncode}):\n{wh.tail(proc.stdout)}")
    return proc.stdout, machine_cpu_s() - machine, children_cpu_s() - tree, wall


def main():
    try:
        slurm.cluster.check_available()
    except slurm.cluster.SlurmUnavailable as exc:
        sys.exit(f"the SLURM test cluster is unavailable: {exc.reason}")
    targets = slurm.targets()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        snapshot = wh.snapshot(tmp / "snapshot")
        local_copy, slurm_copy = wh.copy_workflow(tmp / "local", snapshot), wh.copy_workflow(tmp / "slurm", snapshot)
        local = timed(lambda: wh.run_snakemake(local_copy, *targets))
        with slurm.cluster.slurm_cluster(tmp / "cluster") as info:
            on_slurm = timed(lambda: slurm.run_on_cluster(slurm_copy, info))
    n_jobs = len(re.findall(r"submitted with SLURM jobid \d+", on_slurm[0]))
    for name, (_, machine, tree, wall) in (("local -j2", local), ("SLURM", on_slurm)):
        print(f"{name:9s} {' '.join(targets)}: machine {machine:.1f} CPU-s, of which its own process tree "
              f"{tree:.1f}; wall {wall:.1f} s")
    extra = on_slurm[1] - local[1]
    print(f"{n_jobs} SLURM jobs: {extra / max(n_jobs, 1):.1f} machine CPU-s per SLURM job beyond the local run; "
          f"{on_slurm[1] - on_slurm[2]:.1f} CPU-s ({(on_slurm[1] - on_slurm[2]) / on_slurm[1]:.0%}) of the SLURM "
          f"run outside its process tree; SLURM/local machine CPU {on_slurm[1] / local[1]:.2f}")


if __name__ == "__main__":
    main()
