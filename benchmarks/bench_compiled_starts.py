"""What two pieces of a job's fixed cost take, each against what it replaced, measured in one run.

    python benchmarks/bench_compiled_starts.py [--repeats 5] [--slots 10000]

1. **numba's BLAS probe.** A process that runs one compiled loop, as every simulate, scenario and
   city job does, with the probe skipped (``uavmaneuver.core.jit``) and with it run first (importing
   numba's numpy support before the package, as numba does by itself without ours). CPU time of
   the whole process, fastest of the repeats, in turns.
2. **The oracle's DP.** :func:`~uavmaneuver.agents.oracle.plan_oracle` (compiled) against the numpy
   recursion it replaced (kept here), on a headline-sized table (10,000 slots x 400 cells,
   random), checked equal bit for bit.
"""

import argparse
import subprocess
import sys
import time

import numpy as np
from cpu_time import children_cpu_s

from uavmaneuver.agents.oracle import plan_oracle
from uavmaneuver.physics.geometry import Grid

LOOP = ("import numpy as np\n"
        "from uavmaneuver.agents.online import _row_max\n"
        "_row_max(np.zeros((1, 2, 5)), 0, 1)\n")
PROBE_FIRST = "import numba.np.arraymath\n" + LOOP


def process_cpu(code):
    before = children_cpu_s()
    subprocess.run([sys.executable, "-c", code], check=True)
    return children_cpu_s() - before


def numpy_plan(expected, transitions):
    """The numpy recursion plan_oracle ran before it was compiled."""
    nxt, _ = transitions
    n_slots, n_cells = expected.shape
    policy = np.empty((n_slots, n_cells), dtype=np.int8)
    value = np.zeros(n_cells)
    cells = np.arange(n_cells)
    for n in range(n_slots - 1, -1, -1):
        ahead = value[nxt]
        policy[n] = best = ahead.argmax(axis=1)
        value = expected[n] + ahead[cells, best]
    return policy, value


def fastest(call, repeats):
    times = []
    for _ in range(repeats):
        start = time.process_time()
        out = call()
        times.append(time.process_time() - start)
    return min(times), out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--slots", type=int, default=10_000)
    args = parser.parse_args()

    process_cpu(LOOP)  # compiles the loop once if the cache is cold
    skipped, probed = [], []
    for _ in range(args.repeats):
        skipped.append(process_cpu(LOOP))
        probed.append(process_cpu(PROBE_FIRST))
    a, b = min(skipped), min(probed)
    print(f"a process running one compiled loop (fastest of {args.repeats}, in turns): "
          f"{a:.2f} CPU-s with the probe skipped, {b:.2f} with it: {b - a:.2f} CPU-s saved per job ({b / a:.2f}x)")

    transitions = Grid(200.0, 20).transitions()
    expected = np.random.default_rng(0).random((args.slots, 400)) * 8
    plan_oracle(expected[:2], transitions)  # compiles once if the cache is cold
    compiled, (plan, value) = fastest(lambda: plan_oracle(expected, transitions), args.repeats)
    reference, (ref_plan, ref_value) = fastest(lambda: numpy_plan(expected, transitions), args.repeats)
    same = np.array_equal(plan, ref_plan) and np.array_equal(value, ref_value)
    print(f"oracle DP, {args.slots} slots x 400 cells: {compiled:.3f} CPU-s compiled, {reference:.3f} numpy "
          f"({reference / compiled:.0f}x); identical: {same}")
    if not same:
        sys.exit("the compiled DP differs from the numpy recursion")


if __name__ == "__main__":
    main()
