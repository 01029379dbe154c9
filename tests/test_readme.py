"""The README's promises: its Python example runs, and CI runs the README's own commands."""

import re
import shlex
import subprocess
import sys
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


def readme_snakemake_commands():
    """Every `snakemake ...` command the README shows, in code blocks or inline."""
    inline = re.findall(r"`(snakemake [^`]+)`", README)
    blocks = [line.strip() for block in re.findall(r"```bash\n(.*?)```", README, re.S)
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


@pytest.fixture(scope="module")
def readme_dry_runs(workflow_snapshot, tmp_path_factory):
    """Every README command as written, with -n added, each in its own copy of the workflow; two
    at a time, since each mostly waits on one core while Snakemake builds its DAG."""
    def dry_run(i, command):
        workdir = wh.copy_workflow(tmp_path_factory.mktemp(f"readme{i}") / "wf", workflow_snapshot)
        return subprocess.run([sys.executable, "-m", "snakemake", "-n", *shlex.split(command)[1:]], cwd=workdir,
                              env=wh.env_for(workdir), capture_output=True, text=True, timeout=300)

    commands = [c for c in readme_snakemake_commands() if skip_reason(c) is None]
    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(zip(commands, pool.map(dry_run, range(len(commands)), commands)))


@pytest.mark.workflow
@pytest.mark.parametrize("command", readme_snakemake_commands())
def test_every_readme_snakemake_command_works_as_a_dry_run(command, readme_dry_runs):
    """Each command as written, with -n added: the config it names, the targets it asks for."""
    if skip_reason(command):
        pytest.skip(skip_reason(command))
    proc = readme_dry_runs[command]
    assert proc.returncode == 0, f"{command}:\n{wh.tail(proc.stdout + proc.stderr)}"


def test_readme_lists_commands_to_test():
    commands = readme_snakemake_commands()
    assert "snakemake -j2" in commands and any("--configfile" in c for c in commands), commands
