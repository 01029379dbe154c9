"""The workflow's formatting and lint, as the Snakemake workflow catalog checks them."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
#: The one lint this environment-free workflow expects: no rule names a conda env or container.
EXPECTED_LINT = "Specify a conda environment or container for each rule."

pytestmark = pytest.mark.skipif(shutil.which("snakefmt") is None and not (Path(sys.executable).parent / "snakefmt").exists(),
                                reason="snakefmt is not installed (test extra)")


def test_snakefmt_check_passes():
    snakefmt = shutil.which("snakefmt") or str(Path(sys.executable).parent / "snakefmt")
    proc = subprocess.run([snakefmt, "--check", "Snakefile", "workflow/"], cwd=REPO, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_snakemake_lint_finds_nothing_but_the_environment_free_rules():
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--lint", "--configfile", "config/test.yaml"],
                          cwd=REPO, capture_output=True, text=True, timeout=300)
    findings = [line.strip() for line in (proc.stdout + proc.stderr).splitlines() if line.startswith("    * ")]
    assert findings, "snakemake --lint reported nothing at all (did it run?)\n" + proc.stdout + proc.stderr
    other = sorted({f for f in findings if EXPECTED_LINT not in f})
    assert not other, other
