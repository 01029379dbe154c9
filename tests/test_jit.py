"""The compiled loops' set-up (uavmaneuver/jit.py): numba loads without probing SciPy's BLAS, and
no compiled function uses what that probe decides (np.dot and np.vdot of vectors)."""

import ast
import subprocess
import sys
from pathlib import Path

import uavmaneuver

PACKAGE = Path(uavmaneuver.__file__).parent
#: Calls whose compiled implementation depends on numba's BLAS probe, or on SciPy's linear algebra.
BLAS_CALLS = {"dot", "vdot", "inner", "matmul", "linalg"}


def compiled_functions(tree):
    """The functions of a module decorated with ``njit`` (bare or called)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef):
            for decorator in node.decorator_list:
                target = decorator.func if isinstance(decorator, ast.Call) else decorator
                if isinstance(target, ast.Name) and target.id == "njit":
                    yield node


def blas_uses(function):
    """Names of `function` that reach BLAS or linear algebra: ``np.dot``, ``a @ b``, ``np.linalg``..."""
    found = []
    for node in ast.walk(function):
        if isinstance(node, ast.Attribute) and node.attr in BLAS_CALLS:
            found.append(node.attr)
        elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.MatMult):
            found.append("@")
    return found


def test_the_scan_finds_blas_calls():
    """Known answer: the scan sees np.dot, np.linalg and @ in a compiled function, not in others."""
    source = (
        "@njit(cache=True)\ndef a(x, y):\n    return np.dot(x, y) + np.linalg.norm(x) + (x @ y)\n"
        "@njit\ndef b(x):\n    return x.sum()\n"
        "def c(x, y):\n    return np.dot(x, y)\n"
    )
    found = {f.name: sorted(blas_uses(f)) for f in compiled_functions(ast.parse(source))}
    assert found == {"a": ["@", "dot", "linalg"], "b": []}


def test_no_compiled_function_uses_blas():
    """Skipping the BLAS probe changes no compiled result only while none of them calls these."""
    uses, n_functions = {}, 0
    for path in sorted(PACKAGE.rglob("*.py")):
        for function in compiled_functions(ast.parse(path.read_text())):
            n_functions += 1
            if blas_uses(function):
                uses[f"{path.name}:{function.name}"] = blas_uses(function)
    assert n_functions >= 10, f"found only {n_functions} compiled functions: is the scan still right?"
    assert not uses, f"compiled functions that depend on numba's BLAS probe: {uses}"


def test_loading_compiled_code_does_not_import_scipy_linalg():
    """A compiled loop runs without scipy.linalg, the import the probe costs every job."""
    code = (
        "import sys, numpy as np\n"
        "from uavmaneuver.agents.online import _row_max\n"
        "assert _row_max(np.arange(10.0).reshape(1, 2, 5), 0, 1) == 9.0\n"
        "print('scipy.linalg' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False", out.stdout + out.stderr
