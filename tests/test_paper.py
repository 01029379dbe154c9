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

from uavmaneuver import names
from uavmaneuver.report import claim_labels
from uavmaneuver.report.figure_names import INFERENCE_FIGURES, MANEUVER_FIGURES
from uavmaneuver.analysis.verdicts import predicate

#: Every figure of the pipeline is in the report (the test config has a multiverse), but those it
#: names as files beside it.
N_FIGURES = len(names.FIGURES) + len(INFERENCE_FIGURES) + len(MANEUVER_FIGURES) - len(names.REPORT_FILE_FIGURES)
#: The report stays short (the claims table once ran over 9 pages on its own): each verdict is stated
#: once, in its verdict list, with why, and the figures take about half of its 11 pages (the test
#: config's report and the default run's alike).
MAX_PAGES = 11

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
    """Every claim, part and finding in its own words; every sanity check by its label."""
    text, claims, _ = built_report
    flat = normalise(text).lower()
    assert len(claims) > 0
    stated = claims[claims.kind != "sanity"]
    missing = [r.claim_id for r in stated.itertuples() if normalise(str(r.claim)).lower().rstrip(".") not in flat]
    assert not missing, f"claims missing from the PDF text: {missing}"
    sanity = normalise(text[text.index("sanity checks (claims"):].split(")")[0])
    assert all(normalise(claim_labels.claim_label(c)) in sanity for c in claims[claims.kind == "sanity"].claim_id)


def test_report_has_every_figure_caption(built_report):
    text, _, _ = built_report
    numbers = {int(m) for m in re.findall(r"Figure (\d+):", text)}
    assert numbers >= set(range(1, N_FIGURES + 1)), sorted(numbers)
    for name in names.REPORT_FILE_FIGURES:  # named by its file instead
        assert normalise(f"figures/{name}.pdf") in normalise(text), name


def test_report_has_claims_and_setup_tables(built_report):
    text, _, _ = built_report
    assert re.search(r"Table \d+: Each claim.s measure", text)
    assert re.search(r"Table \d+: Setup", text)
    assert "??" not in text, "unresolved reference in the report"


PREDICATES = {normalise(predicate(w)): predicate(w) for w in ("holds", "refuted", "not shown")}


def verdict_after(flat: str, anchor: str) -> str:
    """The predicate ("holds", "is refuted", "is not shown") right after `anchor` in normalised text."""
    at = flat.index(anchor) + len(anchor)
    match = re.match("|".join(sorted(PREDICATES, key=len, reverse=True)), flat[at:])
    assert match, f"no verdict right after {anchor[:60]!r}: {flat[at:at + 40]!r}"
    return PREDICATES[match.group(0)]


def test_every_verdict_item_agrees_with_the_claims_tables(built_report):
    """Each claim's item in the verdict list says its verdict over the ensemble and on the
    illustrative city, each the claims tables' (the paper's claims and our findings)."""
    text, claims, pdf = built_report
    illustrative = pd.read_csv(pdf.parents[1] / "claims" / "illustrative.csv", dtype={"claim_id": str})
    illus = dict(zip(illustrative.claim_id, illustrative.verdict))  # one id names one claim in every table
    flat = normalise(text)
    wrong = []
    whole = claims[~claims.claim_id.str.fullmatch(r"\d+[a-z]") & (claims.kind != "sanity")]
    for r in whole.itertuples():
        item = normalise(f"Claim {claim_labels.claim_label(r.claim_id)}. {r.claim} It")
        assert item in flat, f"no verdict item for claim {r.claim_id}"
        if verdict_after(flat, item) != predicate(r.verdict):
            wrong.append((r.claim_id, "ensemble", verdict_after(flat, item)))
        if r.claim_id in illus:
            at = flat.index(item)
            local = verdict_after(flat[at:], normalise("On the illustrative city alone it"))
            if local != predicate(illus[r.claim_id]):
                wrong.append((r.claim_id, "illustrative", local))
    assert not wrong, f"verdict words that disagree with the claims tables: {wrong}"


def test_every_part_is_stated_with_its_own_verdict(built_report):
    text, claims, _ = built_report
    flat = normalise(text).lower()
    for r in claims[claims.claim_id.str.fullmatch(r"\d+[a-z]")].itertuples():
        part = normalise(f"Part {claim_labels.claim_label(r.claim_id)}, {r.claim[:1].lower()}{r.claim[1:]}").lower().rstrip(".")
        assert part in flat, f"no sentence for part {r.claim_id}"
        assert verdict_after(flat, part + ",") == predicate(r.verdict), r.claim_id


def test_the_multiverse_section_quotes_each_claims_robustness(built_report):
    """Each of the original's claims appears in the robustness table with the multiverse's own
    pre-registered verdict and wording."""
    text, claims, pdf = built_report
    robustness = pd.read_csv(pdf.parents[1] / "multiverse" / "robustness.csv", dtype={"claim_id": str})
    assert re.search(r"Table\d+:" + re.escape(normalise("The original's claims under the multiverse")), normalise(text))
    flat = normalise(text[text.index("Would the verdicts survive"):])
    paper = claims[claims.source == "paper"].claim_id
    for r in robustness[robustness.claim_id.isin(paper)].itertuples():
        row = normalise(f"{claim_labels.claim_label(r.claim_id)} {r.verdict_preregistered} "
                        f"{int(r.joint_holding)} of {int(r.joint_total)}")
        assert row in flat, f"claim {r.claim_id}: no robustness row {row!r}"
        assert normalise(str(r.wording).replace("`", "")) in flat, r.claim_id


def test_every_verdict_macro_agrees_with_the_claims_table(built_report):
    """The generated macros the prose may quote: \\ClaimVerdict<id> is the row's verdict, and
    \\ClaimIfHolds<id> takes its first branch exactly where the registered rule holds."""
    _, claims, pdf = built_report
    numbers = (pdf.parent / "generated" / "numbers.tex").read_text()
    for r in claims.itertuples():
        suffix = claim_labels.claim_suffix(r.claim_id)
        defined = re.search(r"\\newcommand\{\\ClaimVerdict" + suffix + r"\}\{([^}]*)\}", numbers)
        assert defined, f"no \\ClaimVerdict{suffix} for claim {r.claim_id}"
        assert defined.group(1) == r.verdict, r.claim_id
        branch = re.search(r"\\newcommand\{\\ClaimIfHolds" + suffix + r"\}\[2\]\{([^}]*)\}", numbers).group(1)
        assert branch == ("#1" if str(r.holds) == "True" else "#2"), r.claim_id


def test_report_fits_in_about_eleven_pages(built_report):
    *_, pdf = built_report
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True).stdout
    pages = int(re.search(r"^Pages:\s+(\d+)", info, re.M).group(1))
    assert pages <= MAX_PAGES, f"the report has {pages} pages"


def test_the_designs_paragraph_gives_each_registered_pair_the_wording_of_its_table(built_report):
    """The paragraph across designs, read back from the PDF: each registered P(X > Y) with its
    interval and the wording its interval calls for, from the run's own table."""
    from uavmaneuver.report import design_text
    from uavmaneuver.report.formatting import value_ci_text

    text, _, pdf = built_report
    table = pd.read_csv(pdf.parents[1] / "aggregates" / "probability_of_improvement.csv").set_index(
        ["design_x", "design_y"])
    flat = normalise(text)
    pairs = [(d, "heuristic") for d in design_text.DESIGNS] + list(design_text.LEARNER_PAIRS)
    for x, y in pairs:
        r = table.loc[(x, y)]
        said = f"P({x} > {y}) = {value_ci_text(r.p, r.ci_low, r.ci_high)}: " \
               f"{design_text.improvement_words(x, y, r.ci_low, r.ci_high)}"
        assert normalise(said) in flat, said
