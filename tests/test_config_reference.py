"""The config is documented once: the schema's descriptions. config/README.md's key reference is
generated from them and from config/config.yaml's values, every key a config sets is documented,
every key the documentation names is real, and config/config.yaml's comments only point there."""

import copy
import re
from pathlib import Path

import pytest
import yaml

from uavmaneuver.pipeline.config_reference import NAME, leaves, reference, reference_of, section_rows, value_text, with_reference
from uavmaneuver.core.keypaths import key_path_problem

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
CONFIG_TEXT = (ROOT / "config" / "config.yaml").read_text()
CONFIG = yaml.safe_load(CONFIG_TEXT)
README = (ROOT / "config" / "README.md").read_text()


def test_the_committed_reference_is_the_generated_one():
    assert reference_of(README) == reference(SCHEMA, CONFIG), (
        "config/README.md's key reference differs from the schema's descriptions or config/config.yaml's "
        "values: run python -m uavmaneuver.pipeline.config_reference update")


def documented_paths():
    """Every documented key path, as a tuple of components (``<name>`` matches any entry)."""
    return [path for top in SCHEMA["properties"] for path, _ in leaves(SCHEMA, SCHEMA["properties"][top], (top,))]


def matches(row, path):
    return len(row) == len(path) and all(r in (NAME, p) for r, p in zip(row, path))


def config_key_paths(node, prefix=()):
    """The key paths (tuples) of a config's values (an entry of a list of mappings as `key[]`)."""
    if isinstance(node, dict) and node:
        for key, value in node.items():
            yield from config_key_paths(value, (*prefix, str(key)))
    elif isinstance(node, list) and any(isinstance(v, dict) for v in node):
        yield prefix
        for value in (v for v in node if isinstance(v, dict)):
            yield from config_key_paths(value, (*prefix[:-1], prefix[-1] + "[]"))
    else:
        yield prefix


def documented(path, rows):
    """A key path is documented when it or a prefix of it is a row (a row covers the keys under
    it: a multiverse choice's key path, a plug-in's params), or when it is a named entry that sets
    nothing (``learning_sweep.paper: {}``, an inherited entry removed with null)."""
    return (any(matches(row, path[:n]) for row in rows for n in range(1, len(path) + 1))
            or any(row[len(path) - 1] == NAME and matches(row[:len(path)], path) for row in rows if len(row) > len(path)))


@pytest.mark.parametrize("name", ["config.yaml", "test.yaml"])
def test_every_key_a_config_sets_is_documented(name):
    rows = documented_paths()
    config = yaml.safe_load((ROOT / "config" / name).read_text())
    missing = [".".join(p) for p in config_key_paths(config) if not documented(p, rows)]
    assert not missing, f"keys of config/{name} the reference does not document: {missing}"


def test_an_undocumented_key_is_found():
    rows = documented_paths()
    assert documented(("learning_sweep", "alpha0.1", "alpha"), rows)
    assert documented(("multiverse", "choices", "learning.offgrid_penalty"), rows)
    assert not documented(("learning", "nope"), rows) and not documented(("experts", "plos", "nope"), rows)


def test_every_row_is_a_key_the_schema_accepts():
    for top in SCHEMA["properties"]:
        for path, node in leaves(SCHEMA, SCHEMA["properties"][top], (top,)):
            dotted = ".".join("x" if p == NAME else p.removesuffix("[]") for p in path)
            if "[]" not in "".join(path):  # an entry of a list has no dotted key path
                assert key_path_problem(SCHEMA, dotted) is None, dotted
            assert node.get("description", "").strip(), f"{dotted} has no description"


def documentation():
    pages = [ROOT / "README.md", ROOT / "config" / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    return {p.relative_to(ROOT).as_posix(): p.read_text() for p in pages if p.name != "preregistration.md"}


def named_key_paths(text):
    """Config key paths a text names in backticks: a top-level key of the schema, a dot and more."""
    tops = "|".join(map(re.escape, SCHEMA["properties"]))
    found = re.findall(rf"`((?:{tops})(?:\.[A-Za-z_][A-Za-z0-9_]*)+)(?=[`:= ])", text)
    return sorted({f for f in found if not re.search(r"\.(md|csv|tex|pdf|png|py|yaml)$", f)})


def test_every_key_path_the_documentation_names_is_real():
    """A key renamed or removed in the schema fails here while a page still names it (the frozen
    pre-registrations aside: they name the keys as they were)."""
    wrong = {page: bad for page, text in documentation().items()
             if (bad := [k for k in named_key_paths(text) if key_path_problem(SCHEMA, k) is not None])}
    assert not wrong, f"key paths the documentation names that the schema does not have: {wrong}"


def test_named_key_paths_finds_keys_and_not_files():
    text = "`learning.epsilon_min: 0.05`, `cities.map.count`, `claims.md`, `uavmaneuver.stats`, `learning.nope`"
    assert named_key_paths(text) == ["cities.map.count", "learning.epsilon_min", "learning.nope"]
    assert key_path_problem(SCHEMA, "learning.nope") is not None


def test_a_key_without_a_description_is_refused_by_name():
    schema = copy.deepcopy(SCHEMA)
    del schema["properties"]["learning"]["properties"]["epsilon_min"]["description"]
    with pytest.raises(ValueError, match="learning.epsilon_min has no description"):
        section_rows(schema, CONFIG, "learning")


def test_rows_show_each_named_entry_and_a_description_beside_a_reference():
    rows = {k: (v, d) for k, v, d in section_rows(SCHEMA, CONFIG, "experts")}
    assert rows[f"{NAME}.alpha"][0] == f"`plos`: {CONFIG['experts']['plos']['alpha']}; `los`: {CONFIG['experts']['los']['alpha']}"
    studies = {k: d for k, _, d in section_rows(SCHEMA, CONFIG, "studies")}
    assert studies["mismatch.C"] == SCHEMA["properties"]["studies"]["properties"]["mismatch"]["properties"]["C"]["description"]
    assert value_text(None) == "null" and value_text([1, 2]) == "[1, 2]" and value_text(list(range(40))) == "40 entries"


def test_with_reference_replaces_only_between_the_markers():
    text = "head\n<!-- config-reference:start -->\nold\n<!-- config-reference:end -->\ntail\n"
    new = with_reference(text, "## Top level\n")
    assert new == "head\n<!-- config-reference:start -->\n## Top level\n<!-- config-reference:end -->\ntail\n"
    assert reference_of(new) == "## Top level\n"
    with pytest.raises(ValueError, match="markers"):
        with_reference("no markers", "x")


def test_config_yaml_comments_only_point_to_the_reference():
    """Its comments are the header and one pointer per section, each to a section the reference
    has; the values' meaning lives in the schema alone."""
    headings = set(re.findall(r"(?m)^## (.+)$", README))
    lines = CONFIG_TEXT.splitlines()
    header = 0
    while lines[header].startswith("# "):
        header += 1
    pointers = {}
    for number, line in enumerate(lines[header:], header + 1):
        if "#" not in line:
            continue
        code, comment = line.split("#", 1)
        match = re.fullmatch(r" config/README\.md, (.+)", comment)
        assert match, f"config/config.yaml line {number}: a comment that is not a pointer: {line.strip()!r}"
        assert match.group(1) in headings, f"config/config.yaml line {number} points to no section: {match.group(1)}"
        pointers[code.split(":")[0].strip()] = match.group(1)
    sections = [k for k, v in CONFIG.items() if isinstance(v, dict)]
    assert all(pointers.get(k) == f"`{k}`" for k in sections), pointers
