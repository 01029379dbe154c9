"""End to end: the pipeline builds the reproduction report on config/test.yaml.

Builds ``snakemake paper`` on top of the session's pipeline and multiverse runs and
reads the PDF back as text: every claim and every figure caption must be in it, every
verdict word must be the claims table's or the multiverse's, and the report must stay short.
"""

import re
import shutil
import subprocess

import pandas as pd
import pytest

import workflow_helpers as wh
from uavmaneuver import names, report_text as rt

#: Every figure of the pipeline is in the report (the test config has a multiverse).
N_FIGURES = len(names.FIGURES)
#: The report stays short (the claims table once ran over 9 pages on its own, and it had 14 pages
#: before each number was given once): about 12 pages, 13 with the multiverse's section.
MAX_PAGES = 13

pytestmark = pytest.mark.paper


def normalise(text: str) -> str:
    """Drop whitespace and hyphens and unify quotes: PDF text breaks lines anywhere."""
    text = text.replace("\u2019", "'").replace("\u2018", "'")
    text = text.replace("\u201c", '"').replace("\u201d", '"')
    text = text.replace("\ufb01", "fi").replace("\ufb02", "fl")
    return re.sub(r"[\s\-\u2010\u2011\u2013]+", "", text)


@pytest.fixture(scope="module")
def built_report(multiverse_run, tmp_path_factory):
    """`snakemake paper` on a copy of the session's finished pipeline and multiverse run: only the
    report's own jobs run. Returns the PDF's text, the claims table and the PDF's path."""
    for tool in ("latexmk", "pdflatex", "pdftotext", "pdfinfo"):
        if shutil.which(tool) is None:
            pytest.skip(f"{tool} not found; install TeX with paper/install-tex.sh")
    work = wh.copy_finished_run(multiverse_run.workdir, tmp_path_factory.mktemp("paper") / "wf")
    proc = wh.run_snakemake(work, "paper")
    if proc.returncode != 0:
        logs = "".join(f"\n--- {p} ---\n{p.read_text(errors='replace')[-4000:]}"
                       for p in sorted((work / "logs" / "test" / "report").rglob("*.log")))
        pytest.fail(f"snakemake paper failed ({proc.returncode})\n{wh.tail(proc.stdout)}{logs}")
    assert set(wh.job_counts(proc.stdout)) <= {"paper_inputs", "paper"}, wh.job_counts(proc.stdout)
    pdf = work / wh.RESULTS / "report" / "report.pdf"
    assert pdf.is_file(), "snakemake succeeded but wrote no report.pdf"
    # -raw keeps each table cell together (the layout mode interleaves neighbouring columns)
    text = subprocess.run(["pdftotext", "-raw", str(pdf), "-"], capture_output=True, text=True,
                          check=True).stdout
    claims = pd.read_csv(work / wh.RESULTS / "claims" / "claims.csv", dtype={"claim_id": str})
    return text, claims, pdf


def test_report_contains_every_claim(built_report):
    text, claims, _ = built_report
    flat = normalise(text)
    assert len(claims) > 0
    missing = [r.claim_id for r in claims.itertuples() if normalise(str(r.claim)) not in flat]
    assert not missing, f"claims missing from the PDF text: {missing}"


def test_report_has_every_figure_caption(built_report):
    text, _, _ = built_report
    numbers = {int(m) for m in re.findall(r"Figure (\d+):", text)}
    assert numbers >= set(range(1, N_FIGURES + 1)), sorted(numbers)


def test_report_has_claims_and_setup_tables(built_report):
    text, _, _ = built_report
    assert re.search(r"Table \d+: Claims", text)
    assert re.search(r"Table \d+: Setup", text)
    assert "??" not in text, "unresolved reference in the report"


def verdict_after(flat: str, anchor: str) -> str:
    """The first verdict word ("holds" or "does not hold") after `anchor` in normalised text."""
    at = flat.index(anchor) + len(anchor)
    match = re.search(r"(doesnothold|holds)", flat[at:at + 2000])
    assert match, f"no verdict after {anchor[:60]!r}"
    return "does not hold" if match.group(1) == "doesnothold" else "holds"


def test_every_verdict_sentence_agrees_with_the_claims_table(built_report):
    """Each claim's item of the discussion names its verdict over the ensemble and on the
    illustrative city; both must be the claims tables' (the part rows 5a, ... too)."""
    text, claims, pdf = built_report
    illustrative = pd.read_csv(pdf.parents[1] / "claims" / "illustrative.csv", dtype={"claim_id": str})
    illus = dict(zip(illustrative.claim, illustrative.holds))  # the tables number their own checks apart
    flat = normalise(text)
    wrong = []
    for r in claims[claims.source == "paper"].itertuples():
        item = normalise(f"Claim {rt.claim_label(r.claim_id)}. {r.claim}")
        assert item in flat, f"no verdict item for claim {r.claim_id}"
        ensemble = verdict_after(flat, item + normalise(f"Over the {r.n_cities} cities of the headline ensemble the claim"))
        if ensemble != rt.verdict_word(r.holds):
            wrong.append((r.claim_id, "ensemble", ensemble))
        if r.claim in illus:
            at = flat.index(item)
            local = verdict_after(flat[at:], normalise("On the illustrative city it"))
            if local != rt.verdict_word(illus[r.claim]):
                wrong.append((r.claim_id, "illustrative", local))
    assert not wrong, f"verdict words that disagree with the claims tables: {wrong}"


def test_every_fairness_verdict_sentence_agrees_with_the_claims_table(built_report):
    """Our fairness claims (the F series) are quoted with their verdicts: "Claim FI: <text> It holds"."""
    text, claims, _ = built_report
    flat = normalise(text)
    fair = claims[claims.claim_id.str.startswith("F")]
    assert len(fair) == 3
    for r in fair.itertuples():
        item = normalise(f"Claim {rt.claim_label(r.claim_id)}: {r.claim} It")
        assert item in flat, f"no verdict sentence for claim {r.claim_id}"
        assert verdict_after(flat, item) == rt.verdict_word(r.holds), r.claim_id


def test_the_multiverse_section_quotes_each_claims_robustness(built_report):
    """Each of the original's claims appears in the robustness table with the multiverse's own
    pre-registered verdict and wording."""
    text, claims, pdf = built_report
    robustness = pd.read_csv(pdf.parents[1] / "multiverse" / "robustness.csv", dtype={"claim_id": str})
    assert re.search(r"Table\d+:" + re.escape(normalise("The original's claims under the multiverse")), normalise(text))
    flat = normalise(text[text.index("Would the verdicts survive"):])
    paper = claims[claims.source == "paper"].claim_id
    for r in robustness[robustness.claim_id.isin(paper)].itertuples():
        row = normalise(f"{rt.claim_label(r.claim_id)} {rt.verdict_word(r.holds_preregistered)} "
                        f"{int(r.joint_holding)} of {int(r.joint_total)}")
        assert row in flat, f"claim {r.claim_id}: no robustness row {row!r}"
        assert normalise(str(r.wording).replace("`", "")) in flat, r.claim_id


def test_every_verdict_macro_agrees_with_the_claims_table(built_report):
    """The generated macros the prose quotes: \\ClaimHolds<id> is "holds" iff `holds` is True."""
    _, claims, pdf = built_report
    numbers = (pdf.parent / "generated" / "numbers.tex").read_text()
    for r in claims.itertuples():
        suffix = rt.claim_suffix(r.claim_id)
        defined = re.search(r"\\newcommand\{\\ClaimHolds" + suffix + r"\}\{([^}]*)\}", numbers)
        assert defined, f"no \\ClaimHolds{suffix} for claim {r.claim_id}"
        assert defined.group(1) == ("holds" if str(r.holds) == "True" else "does not hold"), r.claim_id


def test_report_fits_in_about_twelve_pages(built_report):
    *_, pdf = built_report
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True).stdout
    pages = int(re.search(r"^Pages:\s+(\d+)", info, re.M).group(1))
    assert pages <= MAX_PAGES, f"the report has {pages} pages"
