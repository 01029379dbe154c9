"""The generated 'why' sentences quote the tables they describe, and say what the numbers show."""

import numpy as np
import pandas as pd

from uavmaneuver.report.why import collapse, collapse_sentence, limits, mechanisms

N = 32


def claim(cid, verdict, value=1.0, low=0.5, high=1.5, direction=0.5, holding=0.25, refuted=0.125):
    return {"claim_id": cid, "verdict": verdict, "value": value, "ci_low": low, "ci_high": high, "n_cities": N,
            "share_of_cities_in_direction": direction, "share_of_cities_holding": holding,
            "share_of_cities_refuted": refuted}


def pair(cid, label, value, low, high, verdict, role="pair"):
    return {"claim_id": cid, "pair": label, "value": value, "ci_low": low, "ci_high": high, "verdict": verdict,
            "role": role}


def test_a_claim_that_holds_gets_no_sentence_and_a_split_one_says_how_the_cities_split():
    claims = pd.DataFrame([claim("2", "holds"), claim("7", "not shown", -0.07, -0.19, 0.05)])
    pairs = pd.DataFrame([pair("7", "", -0.07, -0.19, 0.05, "not shown", "deciding")])
    out = mechanisms(claims, pairs)
    assert set(out) == {"7"}
    assert out["7"] == "The cities disagree: it holds by itself in some and is refuted in others."
    undecided = pd.DataFrame([claim("7", "not shown", -0.07, -0.19, 0.05, holding=0, refuted=0)])
    assert mechanisms(undecided, pairs)["7"] == (
        "The cities do not decide it either way: it holds by itself in 0 of the 32 cities and is refuted in 0, and its "
        "pooled interval, -0.07 [-0.19, 0.05], straddles the threshold.")
    refuted = pd.DataFrame([claim("20", "refuted", -0.1, -0.19, -0.03)])
    assert mechanisms(refuted, pairs) == {}  # a refuted quantity's interval says it all


def test_a_claim_over_pairs_names_its_refuting_pairs():
    claims = pd.DataFrame([claim("8", "refuted", -0.13, -0.17, -0.1)])
    pairs = pd.DataFrame([pair("8", "gamma0.5", -0.13, -0.17, -0.1, "refuted", "deciding"),
                          pair("8", "alpha0.1", 0.02, -0.01, 0.05, "not shown")])
    assert mechanisms(claims, pairs)["8"] == "1 of its 2 pairs lie wholly on the wrong side (gamma0.5: -0.13 [-0.17, -0.1])."


def test_claim_4_says_whether_a_flight_with_most_users_in_los_exists():
    claims = pd.DataFrame([claim("4", "refuted", 0.3, 0.24, 0.37)])
    rows = [pair("4", "rl", 0.3, 0.24, 0.37, "refuted", "deciding"),
            pair("4", "oracle (every slot)", 0.98, 0.97, 0.99, "holds", "context")]
    text = mechanisms(claims, pd.DataFrame(rows))["4"]
    assert "zero-initialised Q-learning 0.3 [0.24, 0.37]" in text and "the oracle 0.98 [0.97, 0.99]" in text
    assert text.endswith("flights that keep most users in LoS exist in these cities, and the learners do not find them.")
    rows[1] = pair("4", "oracle (every slot)", 0.4, 0.3, 0.45, "refuted", "context")
    assert mechanisms(claims, pd.DataFrame(rows))["4"].endswith(
        "in these cities even the clairvoyant flight does not keep most users in LoS.")


def test_claim_6b_compares_the_lead_at_the_shortest_and_longest_duration():
    claims = pd.DataFrame([claim("6b", "refuted", -1.3, -1.9, -0.7)])
    pairs = pd.DataFrame([pair("6", "enhanced_plos at N=100", 1.4, 0.9, 1.9, "holds"),
                          pair("6", "enhanced_plos at N=10000", 2.3, 2.0, 2.6, "holds")])
    text = mechanisms(claims, pairs, durations=[100, 10000], exploration=0.81)["6b"]
    assert "the probabilistic-LoS enhanced learner leads by 1.4 [0.9, 1.9] over the first 100 slots and by " \
           "2.3 [2, 2.6] over the horizon" in text
    assert text.endswith("explores with probability at least 0.81, so a pre-trained table can change little there.")


def test_claim_5s_parts_name_the_durations_each_design_loses_at_and_group_designs_that_agree():
    """Designs below the heuristic at the same durations share a clause; all durations read
    "at every duration", none "at no duration"; each keeps its own horizon interval."""
    pairs = pd.DataFrame([pair("5b", "enhanced_plos at N=100", -1.0, -1.5, -0.5, "refuted"),
                          pair("5b", "enhanced_plos at N=10000", 1.0, 0.5, 1.6, "holds"),
                          pair("5b", "enhanced_los at N=100", -0.9, -1.4, -0.4, "refuted"),
                          pair("5b", "enhanced_los at N=10000", 1.1, 0.6, 1.7, "holds"),
                          pair("5a", "rl at N=100", -4.0, -5.0, -3.0, "refuted"),
                          pair("5a", "rl at N=10000", -1.3, -2.0, -0.5, "refuted")])
    claims = pd.DataFrame([claim("5a", "refuted", -4.0, -5.0, -3.0), claim("5b", "refuted", -1.0, -1.5, -0.5)])
    out = mechanisms(claims, pairs, durations=[100, 10000])
    assert out["5b"] == ("The probabilistic-LoS enhanced learner and the pure-LoS enhanced learner are below the "
                         "heuristic beyond their intervals over the first 100 slots (over the horizon: 1 [0.5, 1.6] "
                         "and 1.1 [0.6, 1.7]).")
    assert out["5a"] == ("Zero-initialised Q-learning is below the heuristic beyond its interval at every duration "
                         "(over the horizon: -1.3 [-2, -0.5]).")
    late = pairs.assign(verdict=np.where(pairs.pair == "enhanced_los at N=100", "holds", pairs.verdict))
    text = mechanisms(claims, late, durations=[100, 10000])["5b"]
    assert "learner is below the heuristic beyond its interval over the first 100 slots (over the horizon: 1 [" in text
    assert text.endswith("the pure-LoS enhanced learner is below the heuristic beyond its interval at no duration "
                         "(over the horizon: 1.1 [0.6, 1.7]).")


def test_a_claim_refuted_by_many_pairs_lists_the_first_and_counts_the_rest():
    claims = pd.DataFrame([claim("8", "refuted", -0.13, -0.17, -0.1)])
    pairs = pd.DataFrame([pair("8", f"set{i}", -0.1 * i, -0.1 * i - 0.05, -0.1 * i + 0.05, "refuted") for i in (1, 2, 3)]
                         + [pair("8", "set4", 0.1, -0.05, 0.2, "not shown")])
    assert mechanisms(claims, pairs)["8"] == ("3 of its 4 pairs lie wholly on the wrong side (set1: -0.1 [-0.15, -0.05]; "
                                              "set2: -0.2 [-0.25, -0.15]; and 1 more).")


def test_a_convergence_claim_quotes_its_censoring():
    claims = pd.DataFrame([claim("1", "refuted", 9400, 9000, 9700)])
    survival = pd.DataFrame({"policy": ["rl"], "censoring_slot": [9000], "censored_share": [0.75],
                             "km_median_slot": [np.inf]})
    censoring = pd.DataFrame({"claim_id": ["1"], "verdict": ["refuted"]})
    text = mechanisms(claims, pd.DataFrame(columns=["claim_id"]), survival, censoring)["1"]
    assert text == ("Zero-initialised Q-learning's convergence slot is censored in 75% of the cities; its Kaplan-Meier "
                    "median is not reached by slot 9,000, and the censoring-aware reading of this claim is refuted.")
    # the claim's item states the same share already: the sentence does not repeat it
    same = mechanisms(claims.assign(censored_share=0.75), pd.DataFrame(columns=["claim_id"]), survival, censoring)["1"]
    assert same == ("Zero-initialised Q-learning's Kaplan-Meier median is not reached by slot 9,000, and the "
                    "censoring-aware reading of this claim is refuted.")
    other = mechanisms(claims.assign(censored_share=0.5), pd.DataFrame(columns=["claim_id"]), survival, censoring)["1"]
    assert "censored in 75% of the cities" in other


def test_a_conjunction_points_at_its_parts():
    claims = pd.DataFrame([claim("5", "refuted"), claim("5a", "refuted"), claim("5b", "not shown")])
    text = mechanisms(claims, pd.DataFrame(columns=["claim_id", "pair", "verdict", "role"]))["5"]
    assert text == "Its verdict is its parts': part 5a is refuted, part 5b is not shown."


def test_limits_inverts_the_flipped_by_column():
    robustness = pd.DataFrame({"claim_id": ["2", "3", "7", "8"],
                               "flipped_by": ["a.speed", "a.speed;b.k", "b.k", np.nan]})
    assert limits(robustness) == {"a.speed": ["2", "3"], "b.k": ["3", "7"]}
    assert limits(robustness, ["7"]) == {"b.k": ["7"]}


def test_a_collapse_is_the_longest_run_below_half_the_median():
    slots = np.arange(0, 1000, 10)
    values = np.full(slots.shape, 10.0)
    values[20:25] = 4.0  # a short dip
    values[80:95] = 0.05  # the collapse: slots 800 ... 940
    table = pd.DataFrame({"policy": "heuristic", "slot": slots, "throughput_bps_hz_mean": values})
    assert collapse(table) == (800, 940, 0.05, 10.0)
    assert collapse_sentence(table) == ("The heuristic's smoothed throughput falls to 0.05 bps/Hz between slots 800 "
                                        "and 940 (its median over the flight is 10 bps/Hz).")
    assert collapse(table.assign(throughput_bps_hz_mean=10.0)) is None and collapse_sentence(table, "rl") == ""


def test_the_decline_joins_claim_1s_why_only_where_its_interval_is_above_0():
    claims = pd.DataFrame([claim("1", "refuted", 9400, 9000, 9700)])
    survival = pd.DataFrame({"policy": ["rl"], "censoring_slot": [9000], "censored_share": [0.75],
                             "km_median_slot": [np.inf]})
    decline = pd.DataFrame({"policy": ["rl"], "peak_slot": [3179], "beyond_oracle_bps_hz": [1.05],
                            "beyond_ci_low": [0.41], "beyond_ci_high": [1.68]})
    text = mechanisms(claims, pd.DataFrame(columns=["claim_id"]), survival, None, decline=decline)["1"]
    assert text.endswith(" Its curve does not settle: after its peak at slot 3,179 its throughput falls by 1.05 "
                         "[0.41, 1.68] bps/Hz beyond the oracle's by the end of the flight.")
    flat = decline.assign(beyond_ci_low=-0.1)
    assert "settle" not in mechanisms(claims, pd.DataFrame(columns=["claim_id"]), survival, None, decline=flat)["1"]


# -- each sentence reads the verdict it is about: refuted, not shown and holds told apart -----------


def test_a_claim_over_pairs_not_shown_is_described_by_its_cities_not_its_refuting_pairs():
    claims = pd.DataFrame([claim("8", "not shown", 0.02, -0.01, 0.05)])
    pairs = pd.DataFrame([pair("8", "gamma0.5", 0.02, -0.01, 0.05, "not shown", "deciding"),
                          pair("8", "alpha0.1", 0.1, 0.05, 0.15, "holds")])
    assert mechanisms(claims, pairs)["8"] == (
        "The cities disagree: it holds by itself in some and is refuted in others.")


def test_claim_4_says_flights_with_most_users_in_los_exist_only_where_the_oracles_share_holds():
    claims = pd.DataFrame([claim("4", "refuted", 0.3, 0.24, 0.37)])
    rows = [pair("4", "rl", 0.3, 0.24, 0.37, "refuted", "deciding"),
            pair("4", "oracle (every slot)", 0.52, 0.45, 0.6, "not shown", "context")]
    assert mechanisms(claims, pd.DataFrame(rows))["4"].endswith(
        "in these cities even the clairvoyant flight does not keep most users in LoS.")


def test_f1_names_every_design_it_does_not_hold_for():
    claims = pd.DataFrame([claim("F1", "not shown", 0.55, 0.45, 0.6)])
    pairs = pd.DataFrame([pair("F1", "enhanced_los", 0.55, 0.45, 0.6, "not shown", "deciding"),
                          pair("F1", "rl", 0.6, 0.52, 0.7, "refuted"),
                          pair("F1", "heuristic", 0.3, 0.2, 0.4, "holds")])
    assert mechanisms(claims, pairs)["F1"] == (
        "It fails on the pure-LoS enhanced learner (0.55 [0.45, 0.6]), zero-initialised Q-learning (0.6 [0.52, 0.7]); "
        "every other sum-rate design's worst user is below the threshold, the highest upper bound among them 0.4.")


def test_claim_5_lists_the_durations_where_a_design_is_refuted_not_merely_not_shown():
    claims = pd.DataFrame([claim("5a", "refuted", -0.5, -0.8, -0.2)])
    pairs = pd.DataFrame([pair("5a", "rl at N=100", -0.5, -0.8, -0.2, "refuted", "deciding"),
                          pair("5a", "rl at N=200", -0.1, -0.3, 0.1, "not shown"),
                          pair("5a", "rl at N=1000", 0.2, 0.1, 0.3, "holds")])
    assert mechanisms(claims, pairs, durations=[100, 200, 1000])["5a"] == (
        "Zero-initialised Q-learning is below the heuristic beyond its interval over the first 100 slots "
        "(over the horizon: 0.2 [0.1, 0.3]).")
