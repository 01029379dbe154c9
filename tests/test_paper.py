"""End to end: the pipeline builds the reproduction report on config/test.yaml.

Builds ``snakemake paper`` on top of the session's pipeline run and reads the PDF
back as text: every claim and every figure caption must be in it.
"""

import re
import shutil
import subprocess

import pandas as pd
import pytest

import workflow_helpers as wh

N_FIGURES = 10

pytestmark = pytest.mark.paper


def normalise(text: str) -> str:
    """Drop whitespace and hyphens and unify quotes: PDF text breaks lines anywhere."""
    text = text.replace("\u2019", "'").replace("\u2018", "'")
    text = text.replace("\u201c", '"').replace("\u201d", '"')
    text = text.replace("\ufb01", "fi").replace("\ufb02", "fl")
    return re.sub(r"[\s\-\u2010\u2011\u2013]+", "", text)


@pytest.fixture(scope="module")
def built_report(pipeline_run, tmp_path_factory):
    """`snakemake paper` on a copy of the session's finished pipeline run: only the report's own
    jobs run. Returns the PDF's text and the claims table."""
    for tool in ("latexmk", "pdflatex", "pdftotext"):
        if shutil.which(tool) is None:
            pytest.skip(f"{tool} not found; install TeX with paper/install-tex.sh")
    work = wh.copy_finished_run(pipeline_run.workdir, tmp_path_factory.mktemp("paper") / "wf")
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
    claims = pd.read_csv(work / wh.RESULTS / "claims" / "claims.csv")
    return text, claims


def test_report_contains_every_claim(built_report):
    text, claims = built_report
    flat = normalise(text)
    assert len(claims) > 0
    missing = [str(r.claim_id) for r in claims.itertuples() if normalise(str(r.claim)) not in flat]
    assert not missing, f"claims missing from the PDF text: {missing}"


def test_report_has_every_figure_caption(built_report):
    text, _ = built_report
    numbers = {int(m) for m in re.findall(r"Figure (\d+):", text)}
    assert numbers >= set(range(1, N_FIGURES + 1)), sorted(numbers)


def test_report_has_claims_and_setup_tables(built_report):
    text, _ = built_report
    assert re.search(r"Table \d+: Claims", text)
    assert re.search(r"Table \d+: Setup", text)
    assert "??" not in text, "unresolved reference in the report"
