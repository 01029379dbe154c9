"""Every dotted name of the package the documentation writes (``uavmaneuver.physics.geometry``,
``uavmaneuver.agents.online.OnlineQLearner``, ``from uavmaneuver.noma import sum_rate``) resolves:
a module that imports, then attributes of it. A module moved or renamed without its documentation
fails here, naming the page."""

import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", ROOT / "config" / "README.md", ROOT / "benchmarks" / "README.md",
         *sorted((ROOT / "docs").glob("**/*.md"))]
DOTTED = re.compile(r"\buavmaneuver(?:\.[A-Za-z_]\w*)+")
FROM = re.compile(r"from (uavmaneuver(?:\.\w+)*) import (?:\(([^)]*)\)|([\w ,]+))")


def documented_names(text):
    """The dotted names `text` writes: plain dotted names, and ``from X import a, b`` as X.a, X.b."""
    names = set(DOTTED.findall(text))
    for module, parenthesised, plain in FROM.findall(text):
        imported = parenthesised or plain
        names |= {f"{module}.{name.split(' as ')[0].strip()}" for name in imported.split(",") if name.strip()}
    return {name.rstrip(".") for name in names}


def resolves(name):
    """Whether `name` is a module of the package or an attribute reached from one."""
    parts = name.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        try:
            for attribute in parts[cut:]:
                obj = getattr(obj, attribute)
        except AttributeError:
            return False
        return True
    return False


@pytest.mark.parametrize("page", [p for p in PAGES if p.is_file()], ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_documented_dotted_name_resolves(page):
    pytest.importorskip("gymnasium")  # the pages name the Gymnasium environments too
    broken = sorted(name for name in documented_names(page.read_text()) if not resolves(name))
    assert not broken, f"{page.relative_to(ROOT)} names what the package does not have: {broken}"


def test_the_scan_reads_both_forms_and_finds_a_stale_name():
    text = "`uavmaneuver.physics.geometry.line_of_sight`; from uavmaneuver.noma import sum_rate, sic_rates as s"
    assert documented_names(text) == {"uavmaneuver.physics.geometry.line_of_sight", "uavmaneuver.noma",
                                      "uavmaneuver.noma.sum_rate", "uavmaneuver.noma.sic_rates"}
    assert all(resolves(n) for n in documented_names(text))
    assert not resolves("uavmaneuver.learning.OnlineQLearner")  # the stale pointer this test was written for
    assert not resolves("uavmaneuver.agents.online.NoSuchThing")
