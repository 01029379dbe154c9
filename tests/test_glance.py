"""The README's glance: every verdict in the three words, counts that say what they count, and
the regime map's and the multiverse's verdicts with their sizes."""

import numpy as np
import pandas as pd

from uavmaneuver.report.glance import glance_markdown, map_cell, robustness_cell, tally


def _shares(n):
    return {**{f"share_of_cities_{k}": [0.5] * n for k in ("holding", "in_direction", "refuted")},
            **{f"{k}_ci_{b}": [0.25 if b == "low" else 0.75] * n
               for k in ("share", "direction", "refuted") for b in ("low", "high")}}


def parted():
    """Claims 1, 5 and 6 with their parts, and ours 10 (ids as a CSV gives them back: strings)."""
    ids = ["1", "5", "5a", "5b", "6", "6a", "6b", "10"]
    return pd.DataFrame({
        "claim_id": ids, "source": ["paper"] * 7 + ["ours"],
        "claim": ["Q converges after about 4,000 slots.",
                  "Every design beats H at every duration.",
                  "Zero-initialised Q-learning beats H at every duration.",
                  "Each enhanced design beats H at every duration.",
                  "The enhanced designs beat Q, most for short durations.",
                  "Each enhanced design beats Q at every duration.",
                  "Each enhanced design's gain over Q is larger at the shortest duration than at the longest.",
                  "Ours."],
        "value": [9000.0, -4.0, -4.0, 0.5, 1.0, 1.0, -0.2, 2.0], "ci_low": [8000.0, -5.0, -5.0, -0.5, 0.5, 0.5, -0.4, 1.0],
        "ci_high": [9500.0, -3.0, -3.0, 1.5, 1.5, 1.5, 0.1, 3.0],
        "holds": [False, False, False, False, False, True, False, True],
        "verdict": ["refuted", "refuted", "refuted", "not shown", "not shown", "holds", "not shown", "holds"],
        "n_seeds": 4, "n_cities": 8, **_shares(8),
        "holds_at": [np.nan, "none", "none", "N >= 2,000", "N >= 100", "N >= 100", np.nan, np.nan],
        "censored_share": [0.75, *[np.nan] * 7]})


def _lines(text):
    return {line.split(" | ")[0].lstrip("| "): line for line in text.splitlines() if line.startswith("| ")}


def test_glance_tallies_the_papers_claims_by_verdict_and_leaves_ours_out():
    text = glance_markdown(parted())
    assert text.splitlines()[0] == "Of the paper's 3 claims, over 8 cities: 2 are refuted (1, 5) and 1 is not shown (6)."
    lines = _lines(text)
    assert set(lines) - {"#"} == {"1", "5", "6"}  # parts inside their claim's line, ours left out


def test_glance_says_each_parts_verdict_and_where_its_comparison_holds():
    lines = _lines(glance_markdown(parted()))
    assert ("| refuted: zero-initialised Q-learning beats H (5a): refuted; one duration at a time it holds at no "
            "duration; each enhanced design beats H (5b): not shown; one duration at a time it holds at N >= 2,000 |"
            ) in lines["5"]
    assert ("| not shown: each enhanced design beats Q (6a): holds; each enhanced design's gain over Q is larger at "
            "the shortest duration than at the longest (6b): not shown |") in lines["6"]


def test_a_convergence_claim_says_how_many_cities_are_censored_and_the_censoring_aware_verdict():
    censoring = pd.DataFrame({"claim_id": ["1"], "verdict": ["not shown"]})
    lines = _lines(glance_markdown(parted(), censoring=censoring))
    assert "| refuted (75% of cities censored; censoring-aware reading: not shown) |" in lines["1"]
    assert "| refuted (75% of cities censored) |" in _lines(glance_markdown(parted()))["1"]


def test_the_cities_column_gives_all_three_shares_of_the_n_cities():
    lines = _lines(glance_markdown(parted()))
    assert "| 50% [25%, 75%]; 50% [25%, 75%]; 50% [25%, 75%] of 8 |" in lines["6"]


def test_tally_counts_and_names_claims_by_verdict():
    rows = pd.DataFrame({"claim_id": ["1", "2", "3", "4"], "verdict": ["holds", "refuted", "refuted", "not shown"]})
    assert tally(rows) == "1 holds (1), 2 are refuted (2, 3) and 1 is not shown (4)"
    assert tally(rows.iloc[:1]) == "1 holds (1)"
    assert tally(rows.iloc[:0]) == "none"


def test_the_map_column_names_each_levels_verdict_with_its_cities():
    regime = pd.DataFrame({"built_share": [0.1, 0.2, 0.5, 0.3], "claim_id": ["2"] * 4,
                           "verdict": ["holds", "refuted", "refuted", "not shown"], "n_cities": [6, 6, 32, 6]})
    assert map_cell(regime, "2") == "holds at 0.1 (6); refuted at 0.2 (6), 0.5 (32)"
    regime["verdict"] = "not shown"
    assert map_cell(regime, "2") == "holds at none, refuted at none"


def test_the_multiverse_column_counts_by_verdict_in_the_preregistered_wording():
    digest_rows = pd.DataFrame({
        "claim_id": ["1", "2", "3", "4"], "holds_preregistered": [True, False, True, False],
        "joint_holding": [4, 0, 2, 3], "joint_total": [4, 4, 4, 4], "joint_refuted": [0, 3, 1, 0],
        "joint_not_shown": [0, 1, 1, 1], "flipped_by": ["", "", "learning.offgrid_penalty", ""],
        "favourable_spec_id": ["s"] * 4, "holds_favourable_fresh": [True, False, True, False]})
    assert robustness_cell(digest_rows, "1") == "4 hold, 0 refuted, 0 not shown of 4; holds under every reading"
    assert robustness_cell(digest_rows, "2") == "0 hold, 3 refuted, 1 not shown of 4; fails under every reading"
    assert robustness_cell(digest_rows, "3") == ("2 hold, 1 refuted, 1 not shown of 4; depends on "
                                                 "`learning.offgrid_penalty`")
    assert robustness_cell(digest_rows, "4").endswith("depends on combinations of choices")
    assert robustness_cell(digest_rows, "9") == "not run"
    # read back from a CSV as text cells, "False" is a verdict that fails, not a non-empty string
    as_text = digest_rows.astype(str)
    assert [robustness_cell(as_text, c) for c in "1234"] == [robustness_cell(digest_rows, c) for c in "1234"]


def test_glance_adds_our_fairness_claims_as_a_second_table_only_when_the_table_has_them():
    table = parted()
    assert "fairness" not in glance_markdown(table)
    fair = pd.DataFrame([{"claim_id": "F2", "source": "ours", "claim": "Fair beats unfair.", "value": 0.16,
                          "ci_low": 0.05, "ci_high": 0.28, "holds": True, "verdict": "holds", "n_cities": 8,
                          "n_seeds": 4, **{k: v[0] for k, v in _shares(1).items()}}])
    text = glance_markdown(pd.concat([table, fair], ignore_index=True))
    first, _, second = text.partition("fairness claims")
    assert "Fair beats unfair." not in first
    assert "on the same cities: 1 holds (F2)." in second
    assert "| F2 | Fair beats unfair. | holds | 0.16 [0.05, 0.28] | 50% [25%, 75%]; " in second


def test_glance_adds_the_extensions_claims_last_with_its_sanity_check_apart_from_the_findings():
    table = parted()
    assert "extension" not in glance_markdown(table)
    rows = [{"claim_id": cid, "source": "ours", "claim": f"Claim {cid}.", "value": 0.5, "ci_low": 0.1, "ci_high": 0.9,
             "holds": verdict == "holds", "verdict": verdict, "kind": kind, "n_cities": 16, "n_seeds": 8,
             **{k: v[0] for k, v in _shares(1).items()}}
            for cid, verdict, kind in (("M1", "holds", "sanity"), ("M2", "not shown", "finding"),
                                       ("M3", "holds", "finding"))]
    text = glance_markdown(table, maneuvers=pd.DataFrame(rows))
    before, _, extension = text.partition("paper's extension")
    assert "Claim M1." not in before
    assert "first 16 cities \u00d7 8 seeds each: sanity checks: 1 holds (M1); findings: 1 holds (M3) and 1 is not " \
           "shown (M2)." in extension
    assert "| M1 | Claim M1. | holds (a sanity check) |" in extension and "| M3 | Claim M3. | holds |" in extension
