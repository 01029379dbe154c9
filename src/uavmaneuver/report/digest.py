"""A run's headline numbers, how a fresh run compares with the numbers committed in
``expected/<run>.csv``, and committing them (with the README's glance, :mod:`uavmaneuver.report.glance`).

On the same machine a rerun gives the same bytes. Elsewhere, vectorised math libraries may round
the last bit of a transcendental function differently; a learner's argmax can then take another
branch and its flight drifts apart, so values change at the level of the seed-to-seed noise. A
fresh run is therefore *identical* (every number as written), *consistent* (every verdict the
same and every value within `tolerance` half-widths of the committed CI) or *different*.
"""

import numpy as np
import pandas as pd

from ..analysis.claims import sort_key

COLUMNS = ("claim_id", "source", "claim", "value", "ci_low", "ci_high", "holds", "verdict")
OPTIONAL = ("kind", "n_cities", "n_seeds", "share_of_cities_holding", "share_ci_low", "share_ci_high",
            "share_of_cities_in_direction", "direction_ci_low", "direction_ci_high", "share_of_cities_refuted",
            "refuted_ci_low", "refuted_ci_high", "holds_at", "censored_share")
#: The numbers a check compares (the verdicts are compared as words).
NUMBERS = ("value", "ci_low", "ci_high", "share_of_cities_holding", "share_of_cities_in_direction",
           "share_of_cities_refuted", "censored_share")
#: The columns a check compares as words: a verdict, and where in flight duration a claim holds.
WORDS = ("holds", "verdict", "holds_at")
MARKERS = ("<!-- results-at-a-glance:start -->", "<!-- results-at-a-glance:end -->")


def _word(value):
    """A word cell as text, an empty cell (NaN after a CSV round trip) as ""."""
    return "" if value is None or (isinstance(value, float) and np.isnan(value)) else str(value)


def _by_claim(column):
    """Sort key of a column: claim ids in table order ("5" < "5a" < "10"), anything else as it is."""
    return column.map(sort_key) if column.name == "claim_id" else column


def digest(claims):
    """The claims table's headline columns, one row per claim (and part), ``claim_id`` as a string."""
    out = claims[[c for c in COLUMNS + OPTIONAL if c in claims.columns]].astype({"claim_id": str})
    return out.sort_values("claim_id", key=_by_claim, kind="stable")


def compare(fresh, expected, tolerance=0.5):
    """('identical' | 'consistent' | 'different', list of one-line differences)."""
    fresh, expected = digest(fresh).set_index("claim_id"), digest(expected).set_index("claim_id")
    if list(fresh.index) != list(expected.index):
        return "different", [f"claim ids {list(fresh.index)} differ from the expected {list(expected.index)}"]
    numbers = [c for c in NUMBERS if c in expected.columns]
    missing = [c for c in numbers if c not in fresh.columns]
    if missing:
        return "different", [f"the fresh table lacks the columns {missing}"]
    same = all(np.array_equal(fresh[c].to_numpy(float), expected[c].to_numpy(float), equal_nan=True) for c in numbers)
    words = [c for c in WORDS if c in expected.columns]
    missing = [c for c in words if c not in fresh.columns]
    if missing:
        return "different", [f"the fresh table lacks the columns {missing}"]
    flips = [f"claim {i}: {c} {expected[c][i]} expected, {fresh[c][i]} now" for c in words
             for i in expected.index if _word(fresh[c][i]) != _word(expected[c][i])]
    if same and not flips:
        return "identical", []
    half = (expected.ci_high - expected.ci_low) / 2
    off = [f"claim {i}: value {fresh.value[i]:.6g}, expected {expected.value[i]:.6g} "
           f"(allowed +- {tolerance * half[i]:.3g})" for i in expected.index
           if not abs(fresh.value[i] - expected.value[i]) <= tolerance * half[i] + 1e-12]
    return ("consistent" if not flips and not off else "different"), flips + off


MAP_COLUMNS = ("built_share", "claim_id", "holds", "verdict", "share_of_cities_holding", "n_cities", "ci_method")


def map_digest(regime):
    """The regime map's verdicts: one row per (built-up share, claim)."""
    return regime[list(MAP_COLUMNS)].astype({"claim_id": str}).sort_values(["claim_id", "built_share"], key=_by_claim,
                                                                           kind="stable")


def _glance_span(readme):
    """Where the glance block sits in `readme`: (start, end) between its markers."""
    return readme.index(MARKERS[0]) + len(MARKERS[0]), readme.index(MARKERS[1])


def with_glance(readme, block):
    """`readme` with the text between the glance markers replaced by `block`."""
    start, end = _glance_span(readme)
    return readme[:start] + "\n" + block + readme[end:]


def glance_of(readme):
    """The glance block of `readme`."""
    start, end = _glance_span(readme)
    return readme[start:end].lstrip("\n")


def main(argv=None):
    """``python -m uavmaneuver.report.digest update results/paper``: commit a finished run's headline
    numbers as ``expected/paper.csv`` and its glance into the README (maintainers, after a run)."""
    import argparse
    from pathlib import Path

    from .glance import glance_markdown

    parser = argparse.ArgumentParser(prog="python -m uavmaneuver.report.digest", description=main.__doc__)
    parser.add_argument("action", choices=["update"])
    parser.add_argument("run_folder", help="a finished run's folder, e.g. results/paper")
    parser.add_argument("--expected", default=None, help="default: expected/<run>.csv")
    parser.add_argument("--readme", default="README.md", help="the README whose glance to rewrite; 'none' skips it")
    args = parser.parse_args(argv)
    folder = Path(args.run_folder)
    claims = pd.read_csv(folder / "claims" / "claims.csv")
    expected = Path(args.expected or f"expected/{folder.name}.csv")
    expected.parent.mkdir(parents=True, exist_ok=True)
    digest(claims).to_csv(expected, index=False, float_format="%.6g")
    regime = None
    if (folder / "aggregates" / "regime_map.csv").is_file():
        regime = map_digest(pd.read_csv(folder / "aggregates" / "regime_map.csv"))
        regime.to_csv(map_path(expected), index=False, float_format="%.6g")
    censoring = None
    if (folder / "claims" / "censoring.csv").is_file():
        censoring = pd.read_csv(folder / "claims" / "censoring.csv", dtype={"claim_id": str})
        censoring.to_csv(censoring_path(expected), index=False, float_format="%.6g")
    robustness = None
    if (folder / "multiverse" / "robustness.csv").is_file():  # after `snakemake multiverse`
        from ..analysis.multiverse import robustness_digest

        robustness = robustness_digest(pd.read_csv(folder / "multiverse" / "robustness.csv", dtype={"claim_id": str}))
        robustness.to_csv(multiverse_path(expected), index=False)
    maneuvers = None
    if (folder / "maneuvers" / "claims.csv").is_file():  # after `snakemake maneuvers`
        maneuvers = digest(pd.read_csv(folder / "maneuvers" / "claims.csv"))
        maneuvers.to_csv(maneuvers_path(expected), index=False, float_format="%.6g")
    print(f"wrote {expected}")
    if args.readme != "none":
        readme = Path(args.readme)
        glance = glance_markdown(claims, regime, robustness, censoring, maneuvers)
        readme.write_text(with_glance(readme.read_text(), glance))
        print(f"wrote the glance in {readme}")


def multiverse_path(expected):
    """Where the multiverse's committed verdict counts sit next to a run's committed numbers."""
    return expected.with_name(expected.stem + "-multiverse.csv")


def maneuvers_path(expected):
    """Where the extension's committed claims (M1-M5) sit next to a run's committed numbers."""
    return expected.with_name(expected.stem + "-maneuvers.csv")


def censoring_path(expected):
    """Where the convergence claims' committed censoring-aware readings sit next to a run's numbers."""
    return expected.with_name(expected.stem + "-censoring.csv")


def map_path(expected):
    """Where the regime map's committed verdicts sit next to a run's committed numbers."""
    return expected.with_name(expected.stem + "-map.csv")


if __name__ == "__main__":
    main()
