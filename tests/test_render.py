"""Tests of the one table renderer and the one LaTeX escaper (uavmaneuver.report.render), and that
every table the package writes goes through them."""

import ast
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from uavmaneuver.analysis.claims import TEXT
from uavmaneuver.report import render
from uavmaneuver.report.render import latex_escape, latex_longtable, latex_tabular, markdown_table

REPORT = Path(render.__file__).parent
SCRIPTS = Path(__file__).resolve().parents[1] / "workflow" / "scripts"

# Every character TeX treats specially in text mode, written out by hand (not read from the module).
SPECIALS = {"&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_", "{": r"\{", "}": r"\}",
            "~": r"\textasciitilde{}", "^": r"\textasciicircum{}", "\\": r"\textbackslash{}",
            "<": r"\textless{}", ">": r"\textgreater{}", "|": r"\textbar{}"}


@pytest.mark.parametrize("char, escaped", sorted(SPECIALS.items()))
def test_every_special_character_is_escaped(char, escaped):
    assert latex_escape(char) == escaped
    assert latex_escape(f"a{char}b") == f"a{escaped}b"


def test_escaping_is_one_pass_so_no_escape_is_escaped_again():
    # The backslash's replacement has braces and the braces' have backslashes: a second pass would
    # turn "\\" into "\textbackslash\{\}".
    text = "".join(SPECIALS)
    assert latex_escape(text) == "".join(SPECIALS.values())
    assert latex_escape("\\{}") == r"\textbackslash{}\{\}"


def test_breakable_escape_allows_breaks_after_underscores_and_slashes_only():
    assert latex_escape("a_b/c", breakable=True) == r"a\_\allowbreak{}b/\allowbreak{}c"
    assert latex_escape("a_b/c") == r"a\_b/c"


def test_every_character_of_the_claims_wording_is_escaped_or_plain():
    """Whatever the claims' wording contains is either plain text for TeX or escaped."""
    plain = re.compile(r"[A-Za-z0-9 .,;:()'\-+=*/!?\[\]\"@`]")
    for strings in TEXT.values():
        for text in strings:
            for ch in set(text):
                assert plain.fullmatch(ch) or ch in render.LATEX_SPECIALS or ch in render.UNICODE_SPECIALS, (ch, text)


@pytest.mark.skipif(not (shutil.which("pdflatex") and shutil.which("pdftotext")), reason="needs pdflatex, pdftotext")
def test_escaped_specials_typeset_as_themselves(tmp_path):
    """Escaped text compiles and the PDF's text is the original characters."""
    raw = "a & b % c $ d # e _ f { g } h ~ i ^ j \\ k < l > m | n"
    tex = ("\\documentclass{article}\\usepackage[T1]{fontenc}\\usepackage[utf8]{inputenc}"
           "\\usepackage{mathptmx}\\pagestyle{empty}\\begin{document}\n" + latex_escape(raw) + "\n\\end{document}\n")
    (tmp_path / "x.tex").write_text(tex)
    subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "x.tex"], cwd=tmp_path,
                   check=True, capture_output=True, timeout=120)
    subprocess.run(["pdftotext", "x.pdf", "x.txt"], cwd=tmp_path, check=True, timeout=60)
    text = "".join((tmp_path / "x.txt").read_text().split())  # the PDF's word spacing is not text
    assert text == raw.replace(" ", "")


def test_markdown_table_layout_alignment_and_escaping():
    lines = markdown_table(["id", "claim"], [[1, "a | b \\ c\nd"]], align="rl")
    assert lines == ["| id | claim |", "|---:|---|", "| 1 | a \\| b \\\\ c d |"]
    assert markdown_table(["x"], [])[1] == "|---|"


def test_markdown_table_rejects_a_row_of_the_wrong_width_and_a_bad_alignment():
    with pytest.raises(ValueError, match="cells"):
        markdown_table(["a", "b"], [["only one"]])
    with pytest.raises(ValueError, match="align"):
        markdown_table(["a", "b"], [], align="rc")


def test_latex_longtable_known_answer():
    out = latex_longtable("ll", ["A", "B"], [["1", "2"], r"\midrule", ["3", "4"]], caption="Cap", label="tab:x",
                          colsep_pt=4)
    assert out == ("\\begingroup\\setlength{\\tabcolsep}{4pt}\n\\begin{longtable}{ll}\n"
                   "\\caption{Cap}\\label{tab:x}\\\\\n"
                   "\\toprule\nA & B \\\\\n\\midrule\n\\endfirsthead\n"
                   "\\toprule\nA & B \\\\\n\\midrule\n\\endhead\n\\bottomrule\n\\endlastfoot\n"
                   "1 & 2 \\\\\n\\midrule\n3 & 4 \\\\\n\\end{longtable}\n\\endgroup\n")
    assert "\\caption" not in latex_longtable("l", ["A"], [])


def test_latex_tabular_known_answer():
    assert latex_tabular("ll", ["A", "B"], [["1", "2"]]) == (
        "\\begin{tabular}{ll}\n\\toprule\nA & B \\\\\n\\midrule\n1 & 2 \\\\\n\\bottomrule\n\\end{tabular}\n")


def _string_constants(path):
    return [n.value for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Constant)
            and isinstance(n.value, str)]


def test_no_module_writes_a_table_or_an_escaper_by_hand():
    """Table syntax and the escape of a special character appear in the renderer only."""
    by_hand = re.compile(r"^\|?-{3}:?\||\\toprule|\\begin\{(long)?table|\\begin\{tabular")
    escapes = {r"\&", r"\%", r"\textbackslash{}", r"\_"}
    for path in [*REPORT.glob("*.py"), *SCRIPTS.rglob("*.py")]:
        if path.name == "render.py":
            continue
        for text in _string_constants(path):
            assert not by_hand.search(text), f"{path.name} writes a table by hand: {text[:60]!r}"
            assert text not in escapes, f"{path.name} escapes LaTeX by hand: {text!r}"
