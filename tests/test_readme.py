"""The README's promises: its Python example runs, and CI runs the README's own commands."""

import re
from pathlib import Path

import numpy as np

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
