"""A run's headline numbers, the README's "Results at a glance", and how a fresh run compares
with the numbers committed in ``expected/<run>.csv``.

On the same machine a rerun gives the same bytes. Elsewhere, vectorised math libraries may round
the last bit of a transcendental function differently; a learner's argmax can then take another
branch and its flight drifts apart, so values change at the level of the seed-to-seed noise. A
fresh run is therefore *identical* (every number as written), *consistent* (every verdict the
same and every value within `tolerance` half-widths of the committed CI) or *different*.
"""

import numpy as np
import pandas as pd

from .claims import is_part, parent, series, sort_key

COLUMNS = ("claim_id", "source", "claim", "value", "ci_low", "ci_high", "holds")
OPTIONAL = ("n_cities", "n_seeds", "share_of_cities_holding", "share_ci_low", "share_ci_high", "holds_at")
MARKERS = ("<!-- results-at-a-glance:start -->", "<!-- results-at-a-glance:end -->")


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
    numbers = [c for c in ("value", "ci_low", "ci_high", "share_of_cities_holding") if c in expected.columns]
    same = all(np.array_equal(fresh[c].to_numpy(float), expected[c].to_numpy(float), equal_nan=True) for c in numbers)
    flips = [f"claim {i}: holds {expected.holds[i]} expected, {fresh.holds[i]} now"
             for i in expected.index if str(fresh.holds[i]) != str(expected.holds[i])]
    if same and not flips:
        return "identical", []
    half = (expected.ci_high - expected.ci_low) / 2
    off = [f"claim {i}: value {fresh.value[i]:.6g}, expected {expected.value[i]:.6g} "
           f"(allowed +- {tolerance * half[i]:.3g})" for i in expected.index
           if not abs(fresh.value[i] - expected.value[i]) <= tolerance * half[i] + 1e-12]
    return ("consistent" if not flips and not off else "different"), flips + off


MAP_COLUMNS = ("built_share", "claim_id", "holds", "share_of_cities_holding", "n_cities")


def map_digest(regime):
    """The regime map's verdicts: one row per (built-up share, claim)."""
    return regime[list(MAP_COLUMNS)].astype({"claim_id": str}).sort_values(["claim_id", "built_share"], key=_by_claim,
                                                                           kind="stable")


def _first_lower(text):
    return text[:1].lower() + text[1:]


def part_words(part):
    """What one part of a conjunctive claim says and where it holds, in the table's words, e.g.
    "zero-initialised Q-learning beats ... in average throughput (5a): holds at no duration"."""
    text, holds = str(part.claim).rstrip("."), str(part.holds) == "True"
    at = part.holds_at if isinstance(part.holds_at, str) else ""
    if not at:  # not a claim over durations
        return f"{_first_lower(text)} ({part.claim_id}): {'holds' if holds else 'does not hold'}"
    if holds:
        where = "at every duration"
    elif at == "none":
        where = "at no duration"
    else:
        where = "only from " + at if at.startswith("N") else "only at N = " + at
    return f"{_first_lower(text.removesuffix(' at every duration'))} ({part.claim_id}): holds {where}"


def verdict_words(row, parts=()):
    """A claim's verdict for a reader: "holds", or "does not hold" followed, for a conjunctive
    claim, by what each of its parts says and where it holds."""
    if str(row.holds) == "True":
        return "holds"
    return "does not hold" + (": " + "; ".join(part_words(p) for p in parts) if len(parts) else "")


def _claim_cells(r, verdict, over_cities):
    """A glance row's first cells: id, claim, verdict, effect with its CI and, over cities, the share of
    cities where it holds with its CI."""
    line = f"| {r.claim_id} | {r.claim} | {verdict} | {r.value:.3g} [{r.ci_low:.3g}, {r.ci_high:.3g}] |"
    if over_cities:
        line += f" {r.share_of_cities_holding:.0%} of {int(r.n_cities)} [{r.share_ci_low:.0%}, {r.share_ci_high:.0%}] |"
    return line


def glance_markdown(claims, regime=None, robustness=None):
    """One line per paper claim: verdict (part by part when it is a conjunction), effect with its CI
    and, over cities, the share of cities where it holds; with the regime map, the built-up shares
    at which it holds over their cities; with the multiverse's robustness digest, in how many of
    the joint readings it holds and the pre-registered wording of its robustness."""
    rows = digest(claims)
    paper = rows[(rows.source == "paper") & ~rows.claim_id.map(is_part)]
    parts = rows[rows.claim_id.map(is_part)]
    over_cities = "n_cities" in paper.columns and int(paper.n_cities.max()) > 1
    mapped = regime is not None
    lines = ["| # | the paper's claim | verdict | effect [95% CI] |" + (" cities where it holds |" if over_cities else "")
             + (" holds at built-up share |" if mapped else "")
             + (" holds in k of M readings (multiverse) |" if robustness is not None else ""),
             "|---:|---|---|---|" + ("---|" if over_cities else "") + ("---|" if mapped else "")
             + ("---|" if robustness is not None else "")]
    for r in paper.itertuples(index=False):
        verdict = verdict_words(r, list(parts[parts.claim_id.map(parent) == r.claim_id].itertuples(index=False)))
        line = _claim_cells(r, verdict, over_cities)
        if mapped:
            levels = regime[(regime.claim_id.astype(str) == r.claim_id)
                            & (regime.holds.astype(str) == "True")].built_share
            line += f" {', '.join(f'{a:g}' for a in sorted(levels)) or 'none'} |"
        if robustness is not None:
            line += f" {robustness_words(robustness, r.claim_id)} |"
        lines.append(line)
    return "\n".join(lines + fairness_lines(rows)) + "\n"


def fairness_lines(rows):
    """Our fairness claims (the F series, pre-registered in config/README.md) as a second table,
    with the same verdict, effect and cities columns; none when the table has no F rows."""
    fair = rows[rows.claim_id.map(series) == "F"]
    if fair.empty:
        return []
    over_cities = "n_cities" in fair.columns and int(fair.n_cities.max()) > 1
    lines = ["", "Our fairness claims on every user's rate (the paper's future work; thresholds fixed before the "
             "first run), on the same cities:", "",
             "| # | our claim | verdict | effect [95% CI] |" + (" cities where it holds |" if over_cities else ""),
             "|---:|---|---|---|" + ("---|" if over_cities else "")]
    for r in fair.itertuples(index=False):
        line = _claim_cells(r, verdict_words(r), over_cities)
        lines.append(line)
    return lines


def robustness_words(robustness, claim_id):
    """"k of M joint readings; <pre-registered wording>" of one claim from the robustness digest."""
    from .multiverse import wording

    row = robustness[robustness.claim_id.astype(str) == str(claim_id)]
    if row.empty:
        return "not run"
    r = row.iloc[0]
    flipped = [p for p in str(r.flipped_by).split(";") if p and p != "nan"]
    verdicts = [str(r.holds_preregistered) == "True"]
    # wording() needs every verdict; the digest keeps counts: k of M joint, and whether any
    # one-at-a-time change flips the pre-registered verdict
    verdicts += [True] * int(r.joint_holding) + [False] * (int(r.joint_total) - int(r.joint_holding))
    verdicts += [not verdicts[0]] if flipped else []
    return f"{int(r.joint_holding)} of {int(r.joint_total)}; {wording(verdicts, flipped)}"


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
    """``python -m uavmaneuver.digest update results/paper``: commit a finished run's headline
    numbers as ``expected/paper.csv`` and its glance into the README (maintainers, after a run)."""
    import argparse
    from pathlib import Path

    parser = argparse.ArgumentParser(prog="python -m uavmaneuver.digest", description=main.__doc__)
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
    robustness = None
    if (folder / "multiverse" / "robustness.csv").is_file():  # after `snakemake multiverse`
        from .multiverse import robustness_digest

        robustness = robustness_digest(pd.read_csv(folder / "multiverse" / "robustness.csv", dtype={"claim_id": str}))
        robustness.to_csv(multiverse_path(expected), index=False)
    print(f"wrote {expected}")
    if args.readme != "none":
        readme = Path(args.readme)
        readme.write_text(with_glance(readme.read_text(), glance_markdown(claims, regime, robustness)))
        print(f"wrote the glance in {readme}")


def multiverse_path(expected):
    """Where the multiverse's committed verdict counts sit next to a run's committed numbers."""
    return expected.with_name(expected.stem + "-multiverse.csv")


def map_path(expected):
    """Where the regime map's committed verdicts sit next to a run's committed numbers."""
    return expected.with_name(expected.stem + "-map.csv")


if __name__ == "__main__":
    main()
