"""What each target's simulation jobs cost, read from a finished run's benchmark records.

    python benchmarks/target_costs.py [--configfile config/test.yaml] [TARGET ...]

For each target (default: the ones of the README's "Reproducing each figure and claim" table; a
quoted "fig6 regime_map" is one row for two targets), a forced dry run lists every job it needs
from an empty ``results/``; the script sums the recorded run time (``s``, seconds on one core) of
its simulation jobs (scenarios, expected rates, pre-trainings, simulations, city batches, the
decline test's batches) and,
for comparison, Snakemake's own ``cpu_time``, which samples a job's processes every half second
for 15 s and then every 30 s, so a job that runs 15 to 45 s is counted as its first 15 s. Run it
in the checkout of the run.
"""

import argparse
import csv
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import workflow_helpers as wh  # noqa: E402

SIMULATION_RULES = ("scenario", "expected_rate", "pretrain", "simulate", "city_batch", "decline_batch")
README_TARGETS = ("fig1", "fig2", "fig2_ensemble", "fig3", "fig4", "fig4_ensemble", "fig5", "claims",
                  "fig6 regime_map", "fig7", "decline", "all")


def planned_jobs(targets, configfiles=()):
    """Every job a forced dry run of `targets` lists, as :func:`workflow_helpers.planned_jobs` parses it."""
    command = [sys.executable, "-m", "snakemake", "-n", "--forceall", *targets]
    if configfiles:
        command += ["--configfile", *configfiles]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"target_costs: the dry run of {' '.join(targets)} failed:\n{result.stdout}{result.stderr}")
    return wh.planned_jobs(result.stdout)


def cost(jobs):
    """(simulation jobs, their seconds, their cpu_time) from the benchmark records of `jobs`."""
    count, seconds, cpu = 0, 0.0, 0.0
    for job in jobs:
        path = job.get("benchmark")
        if job["rule"] not in SIMULATION_RULES or path is None:
            continue
        if not Path(path).exists():
            raise SystemExit(f"target_costs: {path} is missing: run the target first (the benchmark records "
                             "come from a finished run)")
        with open(path, newline="") as f:
            record = next(csv.DictReader(f, delimiter="\t"))
        count, seconds, cpu = count + 1, seconds + float(record["s"]), cpu + float(record["cpu_time"])
    return count, seconds, cpu


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("targets", nargs="*", default=README_TARGETS)
    parser.add_argument("--configfile", nargs="*", default=())
    args = parser.parse_args(argv)
    print("target\tjobs\tsimulation_jobs\tsimulation_s\tsnakemake_cpu_time")
    for target in args.targets:
        jobs = planned_jobs(target.split(), args.configfile)
        count, seconds, cpu = cost(jobs)
        print(f"{target}\t{len(jobs)}\t{count}\t{seconds:.1f}\t{cpu:.1f}")


if __name__ == "__main__":
    main()
