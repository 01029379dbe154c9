"""A registered text never changes: docs/preregistration.md holds every pre-registration byte for
byte as its commit registered it, and this file holds each block's SHA-256, recorded when the
block was moved there from config/README.md (where it had stood unchanged since its commit)."""

import hashlib
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "preregistration.md"

#: (registering commit, SHA-256 of the block), in the order the page holds them. Never edit a
#: hash: a new registration adds a row.
REGISTERED = (
    ("5d3b20d2e7c335c1b9e89ebef69ecefa1f8a83c4", "5529cb89fa7207d5cdbeb79130cd9e9c14d0ebbf1b2c9e4072d99a5e9da3f2a4"),
    ("f667654131f5caa5fe6614709e35eaba86385ae3", "670871961296ab1ed7dc298968000f28747b1101af70419265a07c0021d737a2"),
    ("f667654131f5caa5fe6614709e35eaba86385ae3", "5a3f7b13f85deffb208a61cd12a53b8dc23650be423622fd1f7a78cb991508b5"),
    ("05d77cf23914f504bdc1b4abaacb6917ecdac66a", "d68bb929f5655d34ada4d3a8e926ae6cc20aa6b542811bfccbd9b19783db8fb9"),
    ("736f855fe8b1f40ebd3500285853e46bd68cd545", "01b2e98d4eafbbaabe20d4c3a81dff512cf526cb029e449234900d774a24066b"),
    ("f3ae8340e7bccc4624a06549fbf77358f3bad7ff", "f30f4b6fe05ee67aa339327f0b649c465eb347b760c4cc3ed2827e352cecd49b"),
    ("61383d6a9ca98f9e57faf6b407aedcf92bba61a3", "af6a84bd40c13a4ee2afdb2c6f9486c96ab4b68f035d774292ab4797298a4b83"),
)

BLOCK = re.compile(r"<!-- registration ([0-9a-f]{40}) -->\n(.*?\n)<!-- end of registration -->\n", re.S)
#: A block as its registering commit wrote it on this page: its commit's hash is not known until
#: the commit exists, so the next commit writes it into the marker.
PENDING = re.compile(r"<!-- registration pending -->\n(.*?\n)<!-- end of registration -->\n", re.S)


def blocks(text):
    """The page's registered blocks, as (commit, text) pairs in page order; each text runs from
    its `## ` heading to its last line, with one final newline."""
    return BLOCK.findall(text)


def section_at(markdown, heading):
    """The section of `markdown` under the `## ` line `heading`, up to the next `## ` line, its
    trailing blank lines cut to one newline: how a block was cut out of config/README.md."""
    for part in re.split(r"(?m)^(?=## )", markdown):
        if part.split("\n", 1)[0] == heading:
            return part.rstrip() + "\n"
    return None


def sha256(text):
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def test_every_registered_block_is_on_the_page_unchanged():
    found = [(commit, sha256(text)) for commit, text in blocks(DOC.read_text(encoding="utf-8"))]
    assert found == list(REGISTERED), (
        "docs/preregistration.md's registered blocks differ from the recorded hashes: a registered text "
        f"must never change (found {found})")


def test_each_block_starts_at_its_heading_and_holds_no_other_registration():
    for commit, text in blocks(DOC.read_text(encoding="utf-8")):
        assert text.startswith("## "), f"the block registered in {commit[:7]} does not start at its heading"
        assert "<!-- registration" not in text and "<!-- end of registration" not in text


def _git(*args):
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True, encoding="utf-8")


def test_each_block_is_the_text_its_commit_registered():
    """Byte-identical to the section of config/README.md at the registering commit (skipped
    without git or without that commit, as in a shallow clone or an unpacked archive)."""
    if shutil.which("git") is None or _git("rev-parse", "--git-dir").returncode != 0:
        pytest.skip("no git history here")
    for commit, text in blocks(DOC.read_text(encoding="utf-8")):
        if _git("cat-file", "-e", f"{commit}^{{commit}}").returncode != 0:
            pytest.skip(f"commit {commit[:7]} is not in this clone's history")
        heading = text.split("\n", 1)[0]
        assert registered_text(commit, heading) == text, (
            f"docs/preregistration.md's block '{heading}' is not the text commit {commit[:7]} registered")


def registered_text(commit, heading):
    """The text under `heading` as `commit` wrote it: a pending block of this page (registrations
    from 2026-12-25 on), else the section of config/README.md (the earlier ones)."""
    page = _git("show", f"{commit}:docs/preregistration.md")
    if page.returncode == 0:
        for text in PENDING.findall(page.stdout):
            if text.split("\n", 1)[0] == heading:
                return text
    then = _git("show", f"{commit}:config/README.md")
    assert then.returncode == 0, then.stderr
    return section_at(then.stdout, heading)


def test_blocks_are_read_as_written():
    """The reader cuts at the markers exactly: a changed byte changes the hash, and a block that
    lost its end marker is not read at all."""
    page = ("intro\n\n<!-- registration " + "a" * 40 + " -->\n## A\n\ntext\n<!-- end of registration -->\n\n"
            "<!-- registration " + "b" * 40 + " -->\n## B\n")
    assert blocks(page) == [("a" * 40, "## A\n\ntext\n")]
    assert sha256("## A\n\ntext\n") != sha256("## A\n\ntext.\n")
    assert section_at("x\n## A\n\ntext\n\n\n## B\ny\n", "## A") == "## A\n\ntext\n"
