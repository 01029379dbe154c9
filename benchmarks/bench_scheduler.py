"""What Snakemake's own planning costs a run, at its default rate-limit time span and at ours.

    python benchmarks/bench_scheduler.py [--configfile config/test.yaml] [--jobs 2]

While jobs run, Snakemake plans again once per time span of ``--max-jobs-per-timespan`` (its
default is ``100/1s``), whether or not a job has finished; each time it looks at every ready job
and the sizes of their inputs. The workflow's profile sets a longer span. This benchmark runs the
same DAG from scratch in two fresh copies of the workflow, one with Snakemake's default and one
with the profile's value, in turns, and prints the CPU time of Snakemake's own process (the
planning; jobs run in child processes), the CPU time of the jobs and the wall time of each, and
the ratios. The copies are made and run as the workflow tests make and run theirs
(``tests/workflow_helpers.py``) and share the package's compiled code: where it is not compiled
yet, ``--warm-up`` runs once first, untimed.
"""

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import workflow_helpers as wh  # noqa: E402

#: Snakemake's own process, reporting its CPU time (planning) and its children's (the jobs).
RUNNER = """
import atexit, resource, sys
def report():
    own, jobs = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    print(f"CPU {own.ru_utime + own.ru_stime} {jobs.ru_utime + jobs.ru_stime}", file=sys.stderr)
atexit.register(report)
sys.argv[0] = "snakemake"
from snakemake.cli import main
main()
"""


def run(folder, args):
    """One run from scratch in a fresh copy: (planning CPU-s, jobs CPU-s, wall s)."""
    workdir = wh.snapshot(folder / "wf")
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", RUNNER, *args], cwd=workdir, env=wh.env_for(workdir),
                          capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        sys.exit(f"snakemake {' '.join(args)} failed:\n{proc.stderr[-3000:]}")
    own, jobs = (float(x) for x in proc.stderr.rsplit("CPU ", 1)[1].split()[:2])
    return own, jobs, wall


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", default="config/test.yaml")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--warm-up", action="store_true", help="run once first, to compile the package's loops")
    args = parser.parse_args()
    ours = yaml.safe_load((ROOT / "profiles" / "default" / "config.yaml").read_text())["max-jobs-per-timespan"]
    common = [f"-j{args.jobs}", "--configfile", args.configfile, "--max-jobs-per-timespan"]
    with tempfile.TemporaryDirectory() as tmp:
        if args.warm_up:
            run(Path(tmp) / "warm", common + [ours])
        timed = {span: run(Path(tmp) / span.replace("/", "_"), common + [span]) for span in ("100/1s", ours)}
    for span, (own, jobs, wall) in timed.items():
        print(f"--max-jobs-per-timespan {span}: Snakemake's own process {own:.1f} CPU-s, jobs {jobs:.1f} CPU-s, "
              f"wall {wall:.1f} s")
    (own1, jobs1, wall1), (own2, jobs2, wall2) = timed["100/1s"], timed[ours]
    print(f"planning CPU {own1 / own2:.2f} times less at {ours} than at 100/1s; "
          f"all CPU {(own1 + jobs1) / (own2 + jobs2):.2f} times, wall {wall1 / wall2:.2f} times")


if __name__ == "__main__":
    main()
