"""The report's verdict items, on known tables: each part, the illustrative city, the regime map and
the sanity checks say their own verdicts (the fast suite's check of what tests/test_paper.py reads
in the built PDF)."""

import pandas as pd

from uavmaneuver.report.report_verdicts import map_sentence, sanity_sentence, verdict_list


def row(cid, verdict, value, low, high, **more):
    base = {"source": "paper", "kind": "paper", "claim_id": cid, "claim": f"Claim {cid} says so.", "metric": "gain",
            "verdict": verdict, "holds": verdict == "holds", "value": value, "ci_low": low, "ci_high": high,
            "n_cities": 8, "share_of_cities_in_direction": 0.5, "share_of_cities_holding": 0.25,
            "share_of_cities_refuted": 0.125, "holds_at": "", "censored_share": float("nan")}
    return {**base, **more}


# Claim 5 is refuted by its part 5b; part 5a holds, from N = 200 on. Each item must say its own word.
CLAIMS = pd.DataFrame([
    row("5", "refuted", -1.0, -1.5, -0.5, holds_at="none"),
    row("5a", "holds", 0.5, 0.25, 0.75, holds_at="N >= 200"),
    row("5b", "refuted", -1.0, -1.5, -0.5, holds_at="N >= 500"),
    row("7", "not shown", -0.25, -0.5, 0.25),
])
ILLUSTRATIVE = pd.DataFrame([row("7", "holds", 0.75, 0.5, 1.0)])


def test_each_part_states_its_own_verdict_and_where_a_failing_part_holds_one_duration_at_a_time():
    text = verdict_list(CLAIMS, durations=[100, 200, 500, 1000])
    five_a = text[text.index("Part~V(a)"):text.index("Part~V(b)")]
    five_b = text[text.index("Part~V(b)"):]
    assert "claim 5a says so, holds (0.5 [0.25, 0.75])." in five_a  # not the whole claim's "is refuted"
    assert "one duration at a time" not in five_a  # a part that holds needs no durations of its own
    assert "is refuted (-1 [-1.5, -0.5]); one duration at a time its comparison holds" in five_b


def test_the_illustrative_city_states_its_own_verdict():
    text = verdict_list(CLAIMS, illustrative=ILLUSTRATIVE)
    item = text[text.index("Claim~VII"):]
    assert "\\textbf{is not shown}" in item
    assert "On the illustrative city alone it holds (0.75 [0.5, 1])." in item


def test_the_regime_map_sentence_counts_holding_refuted_and_not_shown_levels():
    regime = pd.DataFrame({"claim_id": ["7"] * 4, "built_share": [0.2, 0.3, 0.4, 0.5], "n_cities": [6] * 4,
                           "verdict": ["holds", "refuted", "not shown", "refuted"]})
    assert map_sentence(regime, "7") == ("On the regime map it holds at built-up share 0.2 (6 cities); is refuted at "
                                         "built-up shares 0.3, 0.5 (6 cities each), and is not shown at the other 1.")


def test_the_sanity_sentence_counts_only_checks_that_hold():
    rows = pd.DataFrame([row(c, v, 1.0, 0.5, 1.5, source="ours", kind="sanity")
                         for c, v in (("11", "holds"), ("12", "not shown"), ("13", "holds"))])
    assert sanity_sentence(rows).endswith("are not findings; 2 of them hold over the headline cities.")
