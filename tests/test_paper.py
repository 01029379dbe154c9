"""End to end: the pipeline builds the reproduction report on config/test.yaml.

Copies the workflow to a temporary folder, runs ``snakemake paper`` there and
reads the PDF back as text: every claim and every figure caption must be in it.
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
COPY = ["Snakefile", "workflow", "config", "notebooks", "paper", "profiles", "src",
        "pyproject.toml"]
N_FIGURES = 10
TIMEOUT_S = 15 * 60

pytestmark = pytest.mark.paper


def normalise(text: str) -> str:
    """Drop whitespace and hyphens and unify quotes: PDF text breaks lines anywhere."""
    text = text.replace("\u2019", "'").replace("\u2018", "'")
    text = text.replace("\u201c", '"').replace("\u201d", '"')
    text = text.replace("\ufb01", "fi").replace("\ufb02", "fl")
    return re.sub(r"[\s\-\u2010\u2011\u2013]+", "", text)


@pytest.fixture(scope="module")
def built_report(tmp_path_factory):
    for tool in ("latexmk", "pdflatex", "pdftotext"):
        if shutil.which(tool) is None:
            pytest.skip(f"{tool} not found; install TeX with paper/install-tex.sh")
    work = tmp_path_factory.mktemp("paper")
    for name in COPY:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, work / name, ignore=shutil.ignore_patterns(
                "__pycache__", "*.egg-info", ".snakemake", "results", "logs"))
        elif src.exists():
            shutil.copy2(src, work / name)
    cmd = [sys.executable, "-m", "snakemake", "--configfile", "config/test.yaml",
           "-j2", "paper"]
    env = dict(os.environ, PYTHONPATH=str(work / "src"))
    proc = subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True,
                          timeout=TIMEOUT_S)
    if proc.returncode != 0:
        logs = "".join(f"\n--- {p} ---\n{p.read_text(errors='replace')[-4000:]}"
                       for p in sorted((work / "logs").rglob("*.log")))
        pytest.fail(f"snakemake failed ({proc.returncode})\n{proc.stdout[-6000:]}\n"
                    f"{proc.stderr[-6000:]}{logs}")
    pdf = work / "results" / "paper" / "report.pdf"
    assert pdf.is_file(), "snakemake succeeded but wrote no report.pdf"
    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True,
                          check=True).stdout
    claims = pd.read_csv(work / "results" / "claims" / "claims.csv")
    return text, claims


def test_report_contains_every_claim(built_report):
    text, claims = built_report
    flat = normalise(text)
    assert len(claims) > 0
    missing = [int(r.claim_id) for r in claims.itertuples() if normalise(str(r.claim)) not in flat]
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
