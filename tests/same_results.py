"""Whether two results folders hold the same results: the check a refactor must pass.

Usage: ``python tests/same_results.py results/test /tmp/before/results/test``

Every file of either folder is compared, apart from the renderings (``.pdf``, ``.png``, the
notebooks' ``.html``) and Snakemake's and the benchmarks' records: tables and text byte for byte;
stored arrays (``.npz``) array by array, with their provenance equal except for the package's
source hash, which changes with every edit of the code (that is its job). Prints each difference
and exits 1 if there is one.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from uavmaneuver.core.artifacts import load_npz

SKIPPED = {".pdf", ".png", ".html", ".log", ".tmp"}


def files(root):
    """The compared files under `root`: {relative POSIX path: path}."""
    root = Path(root)
    return {p.relative_to(root).as_posix(): p for p in sorted(root.rglob("*"))
            if p.is_file() and p.suffix not in SKIPPED and not p.name.startswith(".")}


def same_npz(a, b):
    """Whether two artifacts hold the same arrays and the same provenance but for the source hash."""
    (arrays_a, meta_a), (arrays_b, meta_b) = load_npz(a), load_npz(b)
    for meta in (meta_a, meta_b):
        meta.pop("source_sha256", None)
    return (arrays_a.keys() == arrays_b.keys() and meta_a == meta_b
            and all(_same_array(arrays_a[k], arrays_b[k]) for k in arrays_a))


def _same_array(a, b):
    """Same dtype, shape and values (NaN equal to NaN in float arrays; strings compared as they are)."""
    return a.dtype == b.dtype and np.array_equal(a, b, equal_nan=a.dtype.kind in "fc")


def differences(first, second):
    """Relative paths that differ between the results folders `first` and `second`, each with why."""
    a, b = files(first), files(second)
    out = [f"{name}: only in {first}" for name in sorted(a.keys() - b.keys())]
    out += [f"{name}: only in {second}" for name in sorted(b.keys() - a.keys())]
    for name in sorted(a.keys() & b.keys()):
        same = same_npz(a[name], b[name]) if name.endswith(".npz") else a[name].read_bytes() == b[name].read_bytes()
        if not same:
            out.append(f"{name}: differs")
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("first")
    parser.add_argument("second")
    args = parser.parse_args(argv)
    found = differences(args.first, args.second)
    print("\n".join(found) or f"same results: {len(files(args.first))} files compared")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
