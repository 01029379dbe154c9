"""The report's generated wording follows the claims table: verdict words, counts, parts."""

import pandas as pd
import pytest

from uavmaneuver.report import macros as tex_macros
from uavmaneuver.report import claim_labels, multiverse_text, phrases, report_tables
from uavmaneuver.analysis.claims import sort_key


def claims_table(rows):
    """A claims table in the ensemble's columns, from (id, holds, share, holds_at) tuples."""
    return pd.DataFrame([{
        "claim_id": cid, "claim": f"Claim {cid} says something.", "metric": f"metric {cid}",
        "definition": f"per seed, gain of rl over heuristic; pooled: 95% CI by a two-stage bootstrap "
                      f"(cities, then seeds within each; 50 resamples); per city: t-based CI; holds if above {cid}",
        "value": 1.5, "ci_low": 0.5, "ci_high": 2.5, "n_seeds": 16, "holds": holds,
        "verdict": "holds" if str(holds) == "True" else "refuted",
        "source": "paper" if str(cid)[0] in "5678" else "ours", "n_cities": 32,
        "share_of_cities_holding": share, "share_ci_low": 0.1, "share_ci_high": 0.6, "holds_at": at,
    } for cid, holds, share, at in rows])


TABLE = claims_table([(9, True, 1.0, ""), ("6", False, 0.25, "N >= 100"), ("5", False, 0.0, "none"),
                      ("5a", False, 0.0, "none"), ("5b", True, 11 / 32, "N >= 250"), (7, "True", 0.5, "")])


def test_claim_ids_sort_parts_after_their_parent_and_get_letter_suffixes():
    assert sorted(["6", "10", "5b", "5", "5a"], key=sort_key) == ["5", "5a", "5b", "6", "10"]
    assert [claim_labels.claim_suffix(c) for c in ("5", "5a", "6b", 14)] == ["V", "Va", "VIb", "XIV"]
    with pytest.raises(ValueError, match="claim_id"):
        claim_labels.claim_suffix("5-a")


def test_verdict_macros_follow_holds_for_every_row_of_the_table():
    macros = tex_macros.claim_macros(TABLE, durations=[100, 250, 500])
    for r in TABLE.itertuples():
        body = macros[f"ClaimHolds{claim_labels.claim_suffix(r.claim_id)}"][1]
        assert body == ("holds" if str(r.holds) == "True" else "is refuted"), r.claim_id
        assert macros[f"ClaimIfHolds{claim_labels.claim_suffix(r.claim_id)}"] == (2, "#1" if str(r.holds) == "True" else "#2")
    assert macros["ClaimCitiesVb"][1] == "11 of 32"
    assert macros["NClaims"][1] == "4" and macros["NClaimsHold"][1] == "2"  # whole claims: 5, 6, 7, 9
    # the parts are not claims of the paper of their own: 5, 6, 7 are; of them only 7 holds
    assert macros["NPaperClaims"][1] == "3"
    assert macros["PaperClaimsHoldPhrase"][1] == "claim VII holds and claims V and VI are refuted"
    assert macros["PaperClaimItems"][1] == (r"\claimverdict{V}{V}\claimverdict{Va}{V(a)}"
                                            r"\claimverdict{Vb}{V(b)}\claimverdict{VI}{VI}\claimverdict{VII}{VII}")


def test_parts_sentence_names_each_part_with_its_own_verdict():
    parts = tex_macros.claim_macros(TABLE, durations=[100, 250, 500])["ClaimPartsV"][1]
    assert "Part V(a), claim 5a says something, is refuted" in parts
    assert "Part V(b), claim 5b says something, holds" in parts
    assert "(by itself on 11 of 32 cities)" in parts
    assert "ClaimPartsVI" not in tex_macros.claim_macros(TABLE)  # claim 6 has no part rows here


def test_durations_and_levels_in_words():
    assert phrases.durations_phrase("none", [100, 500]) == "at none of the flight durations"
    assert phrases.durations_phrase("N >= 100", [100, 500]) == "at every flight duration"
    assert phrases.durations_phrase("N >= 2,000", [100, 2000, 4000]) == "from a flight of N = 2,000 slots on"
    assert phrases.durations_phrase("100, 300", [100, 300, 600]) == "only at N = 100 and 300 slots"
    assert phrases.levels_phrase([], [0.1, 0.5]) == "at no built-up share"
    assert phrases.levels_phrase([0.5, 0.1], [0.1, 0.5]) == "at every built-up share"
    assert phrases.levels_phrase([0.3, 0.1], [0.1, 0.3, 0.5]) == "at built-up shares 0.1 and 0.3"


def test_each_definition_and_ci_method_is_written_once():
    table = claims_table([(c, True, 1.0, "") for c in (11, 12, 13)])
    table["definition"] = [f"per seed, oracle minus {p}; pooled: 95% CI (a; b); holds if above 0"
                           for p in ("rl", "heuristic", "random")]
    groups, methods, key_of = report_tables.definition_groups(table, ["rl", "heuristic", "random", "oracle"])
    assert groups == [(["11", "12", "13"], "per seed, oracle minus rl; holds if above 0")]
    assert methods == ["pooled: 95% CI (a; b)"]  # the ";" inside parentheses does not split
    assert set(key_of.values()) == {"D1"}
    latex = report_tables.definitions_table_latex(table, ["rl", "heuristic", "random", "oracle"], "c", "tab:d")
    assert latex.count("oracle minus rl") == 1 and latex.count("95\\% CI (a; b)") == 1


def test_definition_keys_list_non_adjacent_rows_one_by_one():
    table = claims_table([(c, True, 1.0, "") for c in (7, 8, 9, 10, 11, 26)])
    table["definition"] = ["gain of a over b", "other", "gain of a over c", "gain of a over rl",
                           "gain of a over heuristic", "gain of a over random"]
    latex = report_tables.definitions_table_latex(table, ["rl", "heuristic", "random", "b", "c"], "c", "tab:d")
    assert "D1 & VII, IX--XI, XXVI & gain of a over b" in latex  # not "VII--XXVI": VIII is not D1


def test_locations_phrase_measures_the_nearest_user():
    locations = pd.DataFrame([
        {"policy": "rl", "slot": 9, "who": "uav", "index": 0, "x_m": 0.0, "y_m": 0.0, "los_users": 1},
        {"policy": "rl", "slot": 5, "who": "uav", "index": 0, "x_m": 50.0, "y_m": 0.0, "los_users": 3},
        {"policy": "", "slot": 9, "who": "user", "index": 0, "x_m": 30.0, "y_m": 40.0, "los_users": 0},
        {"policy": "", "slot": 9, "who": "user", "index": 1, "x_m": -60.0, "y_m": 80.0, "los_users": 0},
    ])
    assert phrases.locations_phrase(locations, {"rl": "zero-Q"}) == (
        "at slot 9, the zero-Q UAV is 50~m from the nearest user and sees 1 of 2 users in LoS")


# -- every user's rate and the multiverse ---------------------------------------------------------

def fairness_rows(values):
    return pd.DataFrame([{"policy": p, "metric": m, "user": u, "value": v, "ci_low": v - 0.1, "ci_high": v + 0.1,
                          "unit": "ratio", "n_cities": 32, "n_seeds": 16} for p, m, u, v in values])


def test_fairness_phrase_quotes_the_design_totals_in_the_order_asked_and_skips_missing_designs():
    table = fairness_rows([("rl", "jain_index", -1, 0.5), ("rl", "jain_index", 0, 9.0),  # a per-user row: not quoted
                           ("rl_fair", "jain_index", -1, 0.75), ("rl", "sum_rate", -1, 8.0)])
    text = phrases.fairness_phrase(table, "jain_index", ["rl_fair", "oracle", "rl"])
    assert text == "0.75 [0.65, 0.85] for fair zero-initialised Q-learning and 0.5 [0.4, 0.6] for zero-initialised Q-learning"


def robustness_rows(rows):
    """robustness.csv rows from (claim, holds pre-registered, k, flipped_by, fresh, wording)."""
    return pd.DataFrame([{"claim_id": c, "holds_preregistered": h, "joint_holding": k, "joint_total": 64,
                          "joint_share_ci_low": k / 64 - 0.05, "joint_share_ci_high": k / 64 + 0.05,
                          "flipped_by": f, "favourable_spec_id": "spec-b", "holds_favourable_fresh": fresh,
                          "verdict_preregistered": "holds" if h else "refuted", "joint_refuted": 64 - k,
                          "joint_not_shown": 0, "verdict_favourable_fresh": "holds" if fresh else "refuted",
                          "wording": w, "joint_holding_t": k // 2, "joint_null_p": 0.5} for c, h, k, f, fresh, w in rows])


MV = robustness_rows([
    ("5", False, 0, "", False, "fails under every reading"),
    ("5a", False, 0, "", False, "fails under every reading"),
    ("6", False, 3, "", False, "depends on combinations of choices"),
    ("7", False, 0, "", False, "fails under every reading"),
    ("9", True, 64, "", True, "holds under every reading"),
    ("8", True, 20, "a.b;c.d", True, "depends on `a.b`, `c.d`"),  # not in TABLE: left out
])


def test_robustness_table_has_one_row_per_paper_claim_and_part_with_counts_and_flipping_keys():
    tex = multiverse_text.robustness_table_latex(MV.assign(claim_id=["5", "5a", "6", "7", "9", "8"]), TABLE, "cap", "tab:r")
    rows = [line for line in tex.splitlines() if line.endswith(r"\\") and line[:1] in "V"]
    assert [r.split(" & ")[0] for r in rows] == ["V", "V(a)", "VI", "VII"]
    assert rows[2].split(" & ")[2].startswith("3 of 64 [")
    assert rows[0].split(" & ")[1] == "refuted"


def test_ours_robustness_phrase_counts_our_rows_by_wording():
    assert multiverse_text.ours_robustness_phrase(MV, TABLE) == ("of our 1 numbered checks, 1 holds under every reading, "
                                                    "0 fail under every reading and 0 depend on the choices")


def test_favourable_phrase_names_the_choices_it_changes_and_both_counts():
    keys = ["a.b", "c.d"]
    rows = []
    for spec, design, a, held in (("spec-a", "preregistered", 1, {"5": False, "6": False, "7": False}),
                                  ("spec-b", "joint", 2, {"5": True, "6": True, "7": False}),
                                  ("spec-b", "favourable_fresh", 2, {"5": True, "6": False, "7": False})):
        for cid, h in held.items():  # c.d is missing (the null reading) in both: the same reading
            rows.append({"spec_id": spec, "design": design, "a.b": a, "c.d": float("nan"), "claim_id": cid, "holds": h,
                         "verdict": "holds" if h else "not shown", "n_cities": 32 if design == "favourable_fresh" else 8})
    text = multiverse_text.favourable_phrase(pd.DataFrame(rows), MV, TABLE, keys)
    assert text == (r"it differs from the pre-registered reading in \texttt{a.b} = 2 (pre-registered 1); under it "
                    "2 of the original's 3 claims hold on the joint design's cities and 1 on 32 fresh cities")


def test_choices_phrase_names_known_choices_in_words_and_others_by_key():
    assert multiverse_text.choices_phrase(["channel.los.rician_k_db", "learning.offgrid_penalty"]) == (
        "the LoS Rician factor and the out-of-grid penalty")
    assert multiverse_text.choices_phrase(["a.new_key"]) == r"\texttt{a.new\_\allowbreak{}key}"


def test_verdicts_phrase_counts_each_verdict_in_number_with_its_predicate():
    rows = pd.DataFrame({"claim_id": ["1", "2", "4", "5", "7"],
                         "verdict": ["refuted", "holds", "refuted", "refuted", "not shown"]})
    assert phrases.verdicts_phrase(rows) == ("claim II holds, claims I, IV and V are refuted and claim VII is not shown")
    assert phrases.verdicts_phrase(rows, named=False) == "1 holds, 3 are refuted and 1 is not shown"
    assert phrases.verdicts_phrase(rows.iloc[:0]) == "none is decided"
