"""Tests of the report's table and macro rendering (uavmaneuver.report.tables, .macros, .report_tables, .formatting)."""

import re

import numpy as np
import pandas as pd
import pytest

from uavmaneuver.report import macros as tex_macros
from uavmaneuver.report import claim_labels, formatting, render, report_tables
from uavmaneuver.report import tables


def verdicts_of(holds):
    """Verdict words of `holds` flags: a claim that does not hold is refuted here."""
    return ["holds" if h else "refuted" for h in holds]


def make_claims(n=10, holds=None):
    holds = holds if holds is not None else [i % 3 != 0 for i in range(1, n + 1)]
    return pd.DataFrame({
        "claim_id": list(range(n, 0, -1)),  # deliberately unsorted
        "claim": [f"claim {i}: gain_% & rank #{i}" for i in range(n, 0, -1)],
        "metric": [f"metric_{i}_bps_hz" for i in range(n, 0, -1)],
        "definition": [f"mean over 100% of slots, {{k}} ~ {i}" for i in range(n, 0, -1)],
        "value": np.linspace(0.5, 5.0, n),
        "ci_low": np.linspace(0.4, 4.9, n),
        "ci_high": np.linspace(0.6, 5.1, n),
        "n_seeds": [32] * n,
        "holds": list(reversed(holds)),
        "verdict": verdicts_of(reversed(holds)),
    })


def body_rows(latex):
    """Data rows of a generated longtable: lines after \\endlastfoot ending in \\\\."""
    body = latex.split(r"\endlastfoot", 1)[1]
    return [line for line in body.splitlines() if line.rstrip().endswith("\\\\")]


# -- escaping ----------------------------------------------------------------

@pytest.mark.parametrize("raw, escaped", [
    ("a_b", r"a\_b"),
    ("50%", r"50\%"),
    ("A & B", r"A \& B"),
    ("#3", r"\#3"),
    ("$x$", r"\$x\$"),
    ("{y}", r"\{y\}"),
    ("~", r"\textasciitilde{}"),
    ("^", r"\textasciicircum{}"),
    ("back\\slash", r"back\textbackslash{}slash"),
])
def test_latex_escape_special_characters(raw, escaped):
    assert render.latex_escape(raw) == escaped


def test_latex_escape_does_not_escape_twice():
    # The backslash that escape inserts must not itself be escaped again.
    assert render.latex_escape("a_b%c") == r"a\_b\%c"
    assert "textbackslash" not in render.latex_escape("_%&#")


def test_latex_escape_breakable_allows_breaks_after_underscores():
    out = render.latex_escape("slots_to_final", breakable=True)
    assert out == r"slots\_\allowbreak{}to\_\allowbreak{}final"


def test_no_unescaped_specials_in_claims_latex():
    latex = tables.claims_to_latex(make_claims())
    for row in body_rows(latex):
        for char in "_%#&":
            # every occurrence of the character is preceded by a backslash,
            # except '&' used as column separator " & "
            for m in re.finditer(re.escape(char), row):
                if char == "&" and row[m.start() - 1: m.end() + 1] == " & ":
                    continue
                assert row[m.start() - 1] == "\\", (char, row)


# -- roman numerals and macro names -------------------------------------------

@pytest.mark.parametrize("n, roman", [
    (1, "I"), (2, "II"), (3, "III"), (4, "IV"), (5, "V"), (8, "VIII"),
    (9, "IX"), (10, "X"), (12, "XII"), (14, "XIV"), (40, "XL"), (1994, "MCMXCIV"),
])
def test_to_roman(n, roman):
    assert claim_labels.to_roman(n) == roman


def test_to_roman_rejects_zero():
    with pytest.raises(ValueError):
        claim_labels.to_roman(0)


def test_macro_name_is_letters_only():
    name = claim_labels.macro_name("cfg", "channel.los.beta_db", 2)
    assert name == "CfgChannelLosBetaDbTwo"
    assert re.fullmatch(r"[A-Za-z]+", claim_labels.macro_name("x1.y_23"))


# -- claims tables ---------------------------------------------------------------

def test_claims_latex_one_row_per_claim_sorted():
    df = make_claims(10)
    latex = tables.claims_to_latex(df)
    rows = body_rows(latex)
    assert len(rows) == 10
    ids = [row.split(" & ", 1)[0] for row in rows]
    assert ids == [claim_labels.to_roman(i) for i in range(1, 11)]
    assert latex.count(r"\begin{longtable}") == 1
    assert r"\toprule" in latex and r"\bottomrule" in latex


def test_claims_latex_renders_verdicts():
    df = make_claims(4, holds=[True, False, True, False])
    df.loc[0, "verdict"] = "not shown"  # claim 4 (the table is unsorted)
    rows = body_rows(tables.claims_to_latex(df))
    assert [r.rstrip(" \\").rsplit(" & ", 1)[1] for r in rows] == ["holds", "refuted", "holds", "not shown"]


def test_the_markdown_verdict_is_the_verdict_column_not_the_flag():
    df = make_claims(2)
    df["verdict"] = ["not shown", "holds"]  # claim 2 first (unsorted)
    lines = tables.claims_to_markdown(df).strip().splitlines()[2:]
    assert lines[0].endswith("| holds |") and lines[1].endswith("| not shown |")


def test_missing_verdict_is_na_and_an_unknown_word_is_an_error():
    df = make_claims(2)
    df["verdict"] = pd.Series([np.nan, "holds"], dtype=object)
    assert "n/a" in body_rows(tables.claims_to_latex(df))[1]
    df["verdict"] = ["does not hold", "holds"]
    with pytest.raises(ValueError, match="not a verdict"):
        tables.claims_to_markdown(df)


def test_claims_csv_round_trip_markdown_rows(tmp_path):
    df = make_claims(9)
    path = tmp_path / "claims.csv"
    df.to_csv(path, index=False)
    back = pd.read_csv(path)
    md = tables.claims_to_markdown(back)
    lines = md.strip().splitlines()
    assert len(lines) == 2 + 9
    assert set(lines[1]) <= set("|-: ")
    # every row has the header's number of cells, despite '|' free text elsewhere
    n_cells = lines[0].count("|")
    assert all(line.replace("\\|", "").count("|") == n_cells for line in lines)
    assert lines[2].startswith("| 1 |") and lines[-1].startswith("| 9 |")


def test_markdown_escapes_pipes():
    df = make_claims(1)
    df.loc[0, "claim"] = "a | b"
    row = tables.claims_to_markdown(df).strip().splitlines()[2]
    assert "a \\| b" in row


def test_claims_missing_column_raises():
    with pytest.raises(ValueError, match="ci_high"):
        tables.claims_to_latex(make_claims(2).drop(columns="ci_high"))


def test_duplicate_claim_ids_raise():
    df = make_claims(2)
    df["claim_id"] = 1
    with pytest.raises(ValueError):
        tables.claims_to_markdown(df)


# -- numbers: the report's macros (uavmaneuver.report.macros) ---------------------------------------------

def macros(text):
    return dict(re.findall(r"\\newcommand\{\\([A-Za-z]+)\}(?:\[\d\])?\{(.*)\}$", text, re.M))


def numbers_latex(df, extra=None):
    return tex_macros.macros_to_latex({**tex_macros.claim_macros(df), **(extra or {})})


def test_numbers_macros_per_claim_with_roman_suffixes():
    df = make_claims(12, holds=[True] * 6 + [False] * 6)
    out = macros(numbers_latex(df, {"NSeeds": 32, "HorizonSlots": 10000}))
    for i in range(1, 13):
        r = claim_labels.to_roman(i)
        for stem in ("ClaimValue", "ClaimCIlow", "ClaimCIhigh", "ClaimHolds", "ClaimText"):
            assert stem + r in out
    assert out["ClaimHoldsI"] == "holds" and out["ClaimVerdictI"] == "holds"
    assert out["ClaimHoldsXII"] == "is refuted" and out["ClaimVerdictXII"] == "refuted"
    assert out["ClaimIfHoldsI"] == "#1" and out["ClaimIfHoldsXII"] == "#2"
    assert out["NSeeds"] == "32" and out["HorizonSlots"] == "10000"
    assert out["NClaims"] == "12" and out["NClaimsHold"] == "6" and out["NClaimsRefuted"] == "6"
    assert out["NClaimsNotShown"] == "0"


def test_numbers_values_match_claims():
    df = make_claims(3)
    df["value"] = [0.123456, 12.3456, 1234.5]  # claim ids 3, 2, 1
    out = macros(numbers_latex(df))
    assert out["ClaimValueIII"] == "0.123"
    assert out["ClaimValueII"] == "12.3"
    assert out["ClaimValueI"] == "1235"  # half away from zero


def test_numbers_take_latex_strings_as_they_are_and_reject_bad_names():
    out = numbers_latex(make_claims(1), {"Label": r"a\_b 5\%", "Ratio": 0.25})
    assert r"\newcommand{\Label}{a\_b 5\%}" in out and r"\newcommand{\Ratio}{0.25}" in out
    with pytest.raises(ValueError):
        numbers_latex(make_claims(1), {"Seeds2": 3})


def test_numbers_have_no_digits_in_macro_names():
    text = numbers_latex(make_claims(10))
    names = re.findall(r"\\newcommand\{\\([^}]*)\}", text)
    assert names and all(re.fullmatch(r"[A-Za-z]+", n) for n in names)


@pytest.mark.parametrize("value, text", [
    (10000, "10000"), (32.0, "32"), (0.3, "0.3"), (2.34567, "2.35"),
    (-0.0123456, "-0.0123"), (float("nan"), "n/a"), (np.float64(1.5), "1.5"),
    (np.int64(7), "7"), (True, "true"), (None, "n/a"),
])
def test_format_number(value, text):
    assert formatting.format_number(value) == text


# -- params --------------------------------------------------------------------------

CONFIG = {
    "seeds": 32,
    "horizon_slots": 10000,
    "scenario": {"uav_height_m": 100, "users": {"n": 3, "speed_mps": 0.5}, "start_m": [-95, -95]},
    "channel": {"noise_dbm": -80, "los": {"beta_db": -30, "alpha": 2}},
    "learning": {"alpha": 0.3, "gamma": 0.9, "epsilon": 0.9, "grid": list(range(20))},
    "buildings": [{"x": 1}, {"x": 2}],
    "outputs": {"dir": "results_%_x"},
}


def test_flatten_config_paths():
    flat = dict(formatting.flatten_config(CONFIG))
    assert flat["scenario.users.speed_mps"] == 0.5
    assert flat["channel.los.beta_db"] == -30
    assert flat["scenario.start_m"] == [-95, -95]
    assert len(flat) == 15


def test_params_latex_one_row_per_section_escaped_with_units():
    latex = report_tables.params_table_latex(CONFIG, caption="c", label="tab:p", skip=["outputs"])
    rows = body_rows(latex)
    assert len(rows) == 6  # (top level), scenario, scenario.users, channel, channel.los, learning
    assert r"\texttt{uav\_\allowbreak{}height\_\allowbreak{}m} = 100~m" in latex
    assert r"\texttt{noise\_\allowbreak{}dbm} = -80~dBm" in latex
    assert r"\texttt{beta\_\allowbreak{}db} = -30~dB" in latex
    assert "[-95, -95]" in latex
    assert "(2 entries)" in latex          # list of dicts summarised
    assert "(20 items)" in latex           # long list shortened
    assert "results" not in latex          # skipped section


def test_params_latex_folds_a_one_setting_section_into_its_enclosing_row():
    config = {"sweep": {"paper": {}, "a1": {"alpha": 0.1}, "g5": {"gamma": 0.5, "epsilon": 0.2}},
              "oracle": {"mc_samples": 64}}
    rows = body_rows(report_tables.params_table_latex(config, caption="c", label="tab:p"))
    assert len(rows) == 3  # sweep (with a1 folded in), sweep.g5 (two settings), oracle (nothing encloses it)
    sweep = next(r for r in rows if r.startswith(r"\texttt{sweep} &"))
    assert r"\texttt{a1.alpha} = 0.1" in sweep and "gamma" not in sweep


def test_params_latex_escapes_values():
    latex = report_tables.params_table_latex({"tag_x": "a_b & 5%"}, caption="c", label="tab:p")
    assert r"a\_b \& 5\%" in latex


# -- conjunctive claims: parts after their parent ----------------------------------------------------

def with_parts():
    """Claims 4 ... 7 with the parts of 5 and 6, as a CSV gives them back (ids as strings), shuffled."""
    ids = ["6b", "7", "5", "5a", "6", "4", "6a", "5b"]
    df = make_claims(len(ids))
    df["claim_id"] = ids
    df["holds"] = [False, True, False, False, False, True, True, True]
    df["verdict"] = ["refuted", "holds", "refuted", "not shown", "refuted", "holds", "holds", "holds"]
    df["source"] = "paper"
    return df


def test_parts_follow_their_parent_in_every_table():
    order = ["4", "5", "5a", "5b", "6", "6a", "6b", "7"]
    md = tables.claims_to_markdown(with_parts()).splitlines()[2:]
    assert [line.split(" | ", 1)[0].lstrip("| ") for line in md] == order
    latex = [row.split(" & ", 1)[0] for row in body_rows(tables.claims_to_latex(with_parts()))]
    assert latex == ["IV", "V", "Va", "Vb", "VI", "VIa", "VIb", "VII"]
    assert claim_labels.claim_suffix("10") == "X" and claim_labels.claim_suffix(9) == "IX"


def test_numbers_count_whole_claims_and_name_parts_by_letter():
    out = macros(numbers_latex(with_parts()))
    assert out["ClaimHoldsVa"] == "is not shown" and out["ClaimHoldsVb"] == "holds"
    assert out["ClaimHoldsVIa"] == "holds" and out["ClaimIfHoldsVIb"] == "#2"
    assert out["NClaims"] == "4" and out["NClaimsHold"] == "2" and out["NPaperClaims"] == "4"
    assert out["PaperClaimsHoldPhrase"] == "claims IV and VII hold and claims V and VI are refuted"


def test_a_key_takes_the_unit_of_its_longest_matching_suffix():
    assert formatting.unit_of("decline.vanishes_below_bps_hz") == "bps/Hz"  # not Hz
    assert formatting.unit_of("channel.bandwidth_hz") == "Hz"
    assert formatting.unit_of("channel.noise_power_dbm") == "dBm"
    assert formatting.unit_of("scenario.uav_height_m") == "m"
    assert formatting.unit_of("learning.alpha") == ""

