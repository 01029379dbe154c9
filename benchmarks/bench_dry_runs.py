"""What the tests' dry-run server saves per dry run, measured in one run.

    python benchmarks/bench_dry_runs.py [--repeats 4] [TARGET ...]

Makes a copy of the workflow (as the workflow tests do), then plans the test config's TARGETs
(default: the whole DAG) with ``snakemake -n`` in two ways, in turns: a new ``python -m
snakemake`` process, and a process forked from the server that has imported Snakemake already
(``tests/forked_snakemake.py``, what the suite uses). Prints the fastest wall-clock seconds of
each and their ratio. The first forked run, which starts the server, is not timed.
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import workflow_helpers as wh  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=4)
    parser.add_argument("targets", nargs="*")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        workdir = wh.snapshot(Path(scratch) / "wf")
        plan = ("-n", *args.targets, "--configfile", wh.TEST_CONFIG)
        wh.dry_run(workdir, *plan)  # starts the server
        best = {"subprocess": float("inf"), "forked": float("inf")}
        for _ in range(args.repeats):
            start = time.perf_counter()
            spawned = wh.spawn_snakemake(workdir, *plan)
            best["subprocess"] = min(best["subprocess"], time.perf_counter() - start)
            start = time.perf_counter()
            forked = wh.dry_run(workdir, *plan)
            best["forked"] = min(best["forked"], time.perf_counter() - start)
            if spawned.returncode or forked.returncode:
                sys.exit(f"a dry run failed:\n{wh.tail(spawned.stdout)}\n{wh.tail(forked.stdout)}")
    print(f"dry run of {' '.join(args.targets) or 'the whole DAG'} on {wh.TEST_CONFIG}, fastest of {args.repeats}: "
          f"new process {best['subprocess']:.2f} s, forked from the server {best['forked']:.2f} s, "
          f"ratio {best['subprocess'] / best['forked']:.2f}")


if __name__ == "__main__":
    main()
