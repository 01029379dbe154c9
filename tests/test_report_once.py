"""The report layer states each concept once: verdict words (one empty case), claim order, and
the designs' display labels (in the name registry only)."""

import ast
import random
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from uavmaneuver import names
from uavmaneuver.analysis.claims import sort_key
from uavmaneuver.analysis.verdicts import PREDICATES, UNDECIDED, predicate
from uavmaneuver.report import glance, multiverse_render, report_tables, tables
from uavmaneuver.report.claim_labels import claim_suffix, in_claim_order
from uavmaneuver.report.macros import claim_macros
from uavmaneuver.report.render import markdown_table

REPORT = Path(tables.__file__).parent
SCRIPTS = Path(__file__).resolve().parents[1] / "workflow" / "scripts"
IDS = ["10", "5b", "F1", "2", "5", "5a", "F2", "1"]
ORDER = ["1", "2", "5", "5a", "5b", "10", "F1", "F2"]


def claims_table(ids=IDS, verdicts=None):
    n = len(ids)
    return pd.DataFrame({
        "claim_id": ids, "claim": [f"Claim {c}." for c in ids], "metric": [f"m_{c}" for c in ids],
        "definition": [f"measure of {c}; pooled: a bootstrap" for c in ids],
        "value": np.linspace(0.1, 0.8, n), "ci_low": np.zeros(n), "ci_high": np.ones(n), "n_seeds": [4] * n,
        "holds": [True] * n, "verdict": verdicts if verdicts is not None else ["holds"] * n,
        "source": ["paper"] * n, "holds_at": [""] * n})


# -- verdict words: one empty case ----------------------------------------------------------------

@pytest.mark.parametrize("empty", [None, np.nan, "", "nan"])
def test_every_rendering_writes_an_empty_verdict_as_the_one_undecided_word(empty):
    """The claims tables, the macros, the glance and the multiverse table all say UNDECIDED, and the
    prose the one undecided predicate, for an empty verdict cell, however it is empty."""
    df = claims_table(["1", "2"], verdicts=["holds", empty])
    md_row = tables.claims_to_markdown(df).splitlines()[3]
    assert md_row.rstrip(" |").split(" | ")[6] == UNDECIDED
    assert tables.claims_to_latex(df).count(f"& {UNDECIDED} \\\\") == 1
    macros = claim_macros(df)
    assert macros["ClaimVerdictII"] == (0, UNDECIDED)
    assert macros["ClaimHoldsII"] == (0, PREDICATES[UNDECIDED][0])
    assert glance.verdict_cell(df.iloc[1]).startswith(UNDECIDED)
    robustness = pd.DataFrame({"claim_id": ["2"], "verdict_preregistered": [empty], "joint_holding": [0],
                               "joint_refuted": [0], "joint_total": [0], "joint_share_ci_low": [0.0],
                               "joint_share_ci_high": [1.0], "flipped_by": [""], "verdict_favourable_fresh": [empty],
                               "favourable_spec_id": [""], "wording": ["is undecided"]})
    assert f"| 2 | {UNDECIDED} |" in multiverse_render.robustness_markdown(robustness)
    assert f"2 & {UNDECIDED} &" in multiverse_render.robustness_latex(robustness)


def test_the_glance_counts_with_the_registered_predicates():
    rows = claims_table(["1", "2", "3"], verdicts=["refuted", "refuted", "holds"])
    assert glance.tally(rows) == f"1 {predicate('holds', 1)} (3) and 2 {predicate('refuted', 2)} (1, 2)"


def test_no_report_module_spells_a_verdict_word_itself():
    """A verdict word or predicate as a string constant outside analysis.verdicts would be a second copy."""
    words = {w for pair in PREDICATES.values() for w in pair} | set(PREDICATES) - {"holds"}
    for path in [*REPORT.glob("*.py"), *SCRIPTS.rglob("*.py")]:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value != "n/a":
                # "holds" is also the registered flag column's name; the words' comparisons use HOLDS
                assert node.value not in words - {"holds"}, f"{path.name}:{node.lineno} spells {node.value!r}"


def test_word_rejects_a_fourth_word_everywhere():
    df = claims_table(["1"], verdicts=["maybe"])
    for render in (tables.claims_to_markdown, tables.claims_to_latex, claim_macros):
        with pytest.raises(ValueError, match="not a verdict"):
            render(df)


# -- claim order: once ---------------------------------------------------------------------------

def test_in_claim_order_is_the_claims_engines_sort_key():
    shuffled = IDS[:]
    random.Random(3).shuffle(shuffled)
    assert list(in_claim_order(claims_table(shuffled)).claim_id) == sorted(shuffled, key=sort_key) == ORDER


def test_every_rendering_lists_claims_in_the_one_order():
    df = claims_table()
    md_ids = [line.split(" | ")[0].strip("| ") for line in tables.claims_to_markdown(df).splitlines()[2:]]
    assert md_ids == ORDER
    tex_ids = [line.split(" & ")[0] for line in tables.claims_to_latex(df).splitlines() if " & " in line][2:]
    assert tex_ids == [claim_suffix(c) for c in ORDER]
    macros = [name[len("ClaimText"):] for name in claim_macros(df) if name.startswith("ClaimText")]
    assert macros == [claim_suffix(c) for c in ORDER]
    groups, _, _ = report_tables.definition_groups(df, [])
    assert [ids[0] for ids, _ in groups] == ORDER


def test_duplicate_claim_ids_are_an_error():
    with pytest.raises(ValueError, match="unique"):
        in_claim_order(claims_table(["1", "1"]))


# -- the designs' labels: in the name registry only -----------------------------------------------

def _label_dicts(path):
    """Dict literals keyed by two or more policy names whose values are display text (more than a
    colour "#RRGGBB", a marker or a line style)."""
    policies = set(names.CITY_POLICIES) | set(names.FAIR_POLICIES)
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Dict):
            keys = [k.value for k in node.keys if isinstance(k, ast.Constant)]
            values = [v.value for v in node.values if isinstance(v, ast.Constant) and isinstance(v.value, str)]
            if len(set(keys) & policies) >= 2 and values and not all(
                    re.fullmatch(r"#[0-9A-Fa-f]{6}|.{1,2}|none|plos|los|fitted", v) for v in values):
                yield node.lineno


def test_design_labels_live_in_the_name_registry_only():
    for path in [*REPORT.glob("*.py"), *SCRIPTS.rglob("*.py")]:
        assert not list(_label_dicts(path)), f"{path.name} keeps its own labels of the designs"
    assert list(_label_dicts(Path(names.__file__)))  # the check sees the registry's own dicts


def test_the_registry_labels_every_design_the_figures_and_sentences_name():
    for design in (*names.POLICIES, *names.FAIR_POLICIES):
        assert names.DESIGN_LABELS[design] and names.DESIGN_SHORT_LABELS[design] and names.DESIGN_WORDS[design]
    assert set(names.UAV_WORDS) == set(names.LEARNERS)
    lines = markdown_table(["policy"], [[names.DESIGN_SHORT_LABELS[p]] for p in names.POLICIES])
    assert len(set(lines[2:])) == len(names.POLICIES)  # no two designs share a label
