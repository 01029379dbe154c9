"""The README's promises: its Python example runs, CI runs the README's own commands, and every\nSnakemake command the README and docs/ show plans as a dry run."""

import re
import shlex
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import workflow_helpers as wh

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_python_example_runs_and_says_what_it_claims():
    block = re.search(r"```python\n(.*?)```", README, re.S).group(1)
    namespace = {}
    exec(block, namespace)  # noqa: S102 (our own README)
    los = namespace["line_of_sight"](np.array([[-10.0, 10.0]]), np.array([[30.0, 10.0]]),
                                     namespace["buildings"], uav_height_m=100.0)
    assert los.tolist() == [False]  # as the comment in the README says
    snr = namespace["snr"]
    assert np.allclose(namespace["sic_rates"](snr, order=[0, 1, 2]).sum(-1), namespace["sum_rate"](snr))


def test_ci_runs_the_readme_commands():
    commands = re.findall(r"```bash\n(.*?)\n```", README, re.S)[:2]
    ci = (ROOT / ".ci" / "run").read_text()
    install = commands[0].split(" && snakemake")[0].split(" && ", 2)[-1]  # pip install -e ".[pipeline]"
    assert install in ci
    assert commands[1].split(" && ", 1)[1] in ci  # the test command, verbatim


#: The README and the documentation pages whose commands are dry-run: a command a page shows works.
COMMAND_PAGES = "\n".join([README, *(p.read_text() for p in sorted((ROOT / "docs").glob("*.md")))])


def readme_snakemake_commands():
    """Every `snakemake ...` command the README and docs/ show, in code blocks or inline."""
    inline = re.findall(r"`(snakemake [^`]+)`", COMMAND_PAGES)
    blocks = [line.strip() for block in re.findall(r"```bash\n(.*?)```", COMMAND_PAGES, re.S)
              for line in block.splitlines() if line.strip().startswith("snakemake")]
    commands = []
    for command in inline + blocks:
        for part in command.split(" && "):  # `pip install ... && snakemake -j2`
            part = part.split(" #")[0].strip()
            if part.startswith("snakemake") and part not in commands:
                commands.append(part)
    return commands


SKIPPED_COMMANDS = {
    "--report": "needs a finished run; the HTML report is built in test_workflow",
    "--lint": "exits non-zero on the expected conda/container lint; test_lint checks what it finds",
}


def skip_reason(command):
    return next((why for flag, why in SKIPPED_COMMANDS.items() if flag in command), None)


#: Options of the README's commands that take values, and how many: "*" and "+" take every word
#: up to the next option, as Snakemake's argparse does (so targets come before them).
OPTION_VALUES = {"--config": "*", "--configfile": "+", "--workflow-profile": 1, "--profile": 1, "--report": 1}


def options_and_targets(command):
    """A README command's options (with their values, as written) and its targets."""
    words, options, targets = shlex.split(command)[1:], [], []
    while words:
        word = words.pop(0)
        if not word.startswith("-"):
            targets.append(word)
            continue
        name = word.split("=", 1)[0]
        takes = OPTION_VALUES.get(name, 0) if "=" not in word else 0
        if name not in OPTION_VALUES and (name.startswith("--") or not re.fullmatch(r"-[jn]\d*", name)):
            raise ValueError(f"README command {command!r}: option {name} is not in OPTION_VALUES; add it")
        options.append(word)
        values = 0
        while words and not words[0].startswith("-") and (takes in ("*", "+") or values < takes):
            options.append(words.pop(0))
            values += 1
    return tuple(options), targets


@pytest.fixture(scope="module")
def readme_dry_runs(workflow_snapshot, tmp_path_factory):
    """Every README command, with -n added, each in a fresh copy of the workflow; two at a time.

    Commands that differ only by their targets share one dry run with all their targets: each
    target is still asked for as written, and its jobs must be in that run's plan (the test
    below), for a third of the Snakemake starts. A command without targets (the default
    target) runs on its own."""
    groups = {}
    for command in readme_snakemake_commands():
        if skip_reason(command) is None:
            options, targets = options_and_targets(command)
            groups.setdefault((options, bool(targets)), []).append((command, targets))

    def dry_run(i, key):
        options, _ = key
        targets = list(dict.fromkeys(t for _, ts in groups[key] for t in ts))
        workdir = wh.copy_workflow(tmp_path_factory.mktemp(f"readme{i}") / "wf", workflow_snapshot)
        return wh.dry_run(workdir, "-n", *targets, *options, timeout=300)

    with ThreadPoolExecutor(max_workers=2) as pool:
        procs = dict(zip(groups, pool.map(dry_run, range(len(groups)), groups)))
    return {command: (procs[key], targets) for key, members in groups.items() for command, targets in members}


@pytest.mark.workflow
@pytest.mark.parametrize("command", readme_snakemake_commands())
def test_every_readme_snakemake_command_works_as_a_dry_run(command, readme_dry_runs):
    """Each command with -n added: the config it names, the targets it asks for, planned."""
    if skip_reason(command):
        pytest.skip(skip_reason(command))
    proc, targets = readme_dry_runs[command]
    assert proc.returncode == 0, f"{proc.args}:\n{wh.tail(proc.stdout + proc.stderr)}"
    jobs = wh.planned_jobs(proc.stdout)
    rules, outputs = {j["rule"] for j in jobs}, {o.strip() for j in jobs for o in j.get("output", "").split(",")}
    missing = [t for t in targets if t not in rules and t not in outputs]
    assert not missing, f"{command}: no job planned for {missing} in {proc.args}"


def test_readme_lists_commands_to_test():
    commands = readme_snakemake_commands()
    assert "snakemake -j2" in commands and any("--configfile" in c for c in commands), commands


def test_readme_options_and_targets_are_told_apart():
    assert options_and_targets("snakemake -j2 fig6 regime_map") == (("-j2",), ["fig6", "regime_map"])
    assert options_and_targets("snakemake -j2 fig2 --configfile config/test.yaml") == (
        ("-j2", "--configfile", "config/test.yaml"), ["fig2"])
    assert options_and_targets('snakemake -j2 --config "learning={alpha: 0.5}"') == (
        ("-j2", "--config", "learning={alpha: 0.5}"), [])
    assert options_and_targets("snakemake --workflow-profile profiles/slurm") == (
        ("--workflow-profile", "profiles/slurm"), [])
    with pytest.raises(ValueError, match="--forcerun"):
        options_and_targets("snakemake --forcerun simulate")


def glance_rows():
    """The README's "Results at a glance" rows: claim id -> verdict cell."""
    block = README.split("<!-- results-at-a-glance:start -->", 1)[1].split("<!-- results-at-a-glance:end -->", 1)[0]
    rows = {}
    for line in block.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) > 2 and re.fullmatch(r"[A-Z]?[0-9]+[a-z]*", cells[0]):
            rows[cells[0]] = cells[2]
    return rows


def test_glance_verdict_words_agree_with_the_committed_claims_table():
    """Each glance row's verdict starts with the claims table's verdict word, and says "holds"
    exactly where the registered rule does."""
    import pandas as pd

    tables = [ROOT / "expected" / "paper.csv", ROOT / "expected" / "paper-maneuvers.csv"]
    expected = pd.concat([pd.read_csv(t, dtype={"claim_id": str}) for t in tables if t.is_file()])
    verdict = dict(zip(expected.claim_id, expected.verdict))
    holds = dict(zip(expected.claim_id, expected.holds.astype(str) == "True"))
    rows = glance_rows()
    assert rows, "no glance rows found between the README's markers"
    wrong = {cid: text for cid, text in rows.items()
             if re.split("[:;(]", text)[0].strip() != verdict[cid] or (verdict[cid] == "holds") != holds[cid]}
    assert not wrong, f"glance verdicts that disagree with expected/paper.csv or paper-maneuvers.csv: {wrong}"


def schema_key_paths(schema, node=None, prefix=()):
    """Every leaf config key the schema names, as tuples of path components ("*" for a named
    entry, such as a city family)."""
    node = schema if node is None else node
    if "$ref" in node:
        node = schema["$defs"][node["$ref"].rsplit("/", 1)[-1]]
    for key, sub in (node.get("properties") or {}).items():
        children = list(schema_key_paths(schema, sub, prefix + (key,)))
        yield from children or [prefix + (key,)]  # a mapping is documented through its keys
    extra = node.get("additionalProperties")
    for option in (extra.get("anyOf", [extra]) if isinstance(extra, dict) else []):
        if "properties" in option or "$ref" in option:
            yield from schema_key_paths(schema, option, prefix + ("*",))


def test_every_schema_key_is_documented_in_config_readme():
    """A key is documented when config/README.md's section on its top-level key (or "Top level")
    names it in backticks, as `leaf`, `parent.leaf` or `leaf: value`."""
    import yaml

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    text = (ROOT / "config" / "README.md").read_text()
    sections = re.split(r"\n(?=## )", text)
    missing = []
    for path in schema_key_paths(schema):
        if len(path) == 1:
            ok = any(f"`{path[0]}`" in (s if s.startswith("## Top level") else s.split("\n", 1)[0])
                     for s in sections)
        else:
            where = [s for s in sections if re.match(rf"## .*`{re.escape(path[0])}`", s)]
            leaf = re.escape(path[-1])
            ok = any(re.search(rf"`([^`\s]*\.)?{leaf}(`|:| =)", s) for s in where)
        if not ok:
            missing.append(".".join(path))
    assert not missing, f"config keys config/README.md does not document: {missing}"


def test_the_layout_names_every_package_module_and_benchmark():
    """The README's layer table is the package's folder list: each row names exactly the modules of
    its folder (the top row those beside ``__init__``), and benchmarks/README.md each benchmark
    script: a module added, moved or removed without the table following fails here."""
    package = ROOT / "src" / "uavmaneuver"
    table = README.split("The package in layers", 1)[1].split("\n\n", 2)[1]
    rows = dict(re.match(r"\| (.+?) \| (.+) \|$", line).groups() for line in table.splitlines()[2:])
    folders = {"(top)": package, **{f"`{p.name}/`": p for p in package.iterdir() if (p / "__init__.py").is_file()}}
    assert rows.keys() == folders.keys(), sorted(rows.keys() ^ folders.keys())
    for row, folder in folders.items():
        modules = {p.stem for p in folder.glob("*.py") if p.stem != "__init__"}
        named = set(re.findall(r"`(\w+)`", rows[row]))
        if folder.name == "gym":
            continue  # described in a phrase; its modules are documented in docs/agents.md
        assert named == modules, f"{row}: the table names {sorted(named - modules)} and leaves out {sorted(modules - named)}"
    listed = (ROOT / "benchmarks" / "README.md").read_text().split("## The scripts", 1)[1]
    scripts = sorted(p.name for p in (ROOT / "benchmarks").glob("*.py"))
    missing = [s for s in scripts if f"`{s}`" not in listed]
    assert not missing, f"benchmarks benchmarks/README.md leaves out: {missing}"
