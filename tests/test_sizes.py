"""Small pieces: every module of the package at most 300 lines and every function (or method) at
most 60, or the module's docstring says why in one line starting ``Size:``.

A function's length runs from its ``def`` line to its last line, docstring included (decorators
not).
"""

import ast
from pathlib import Path
from typing import NamedTuple

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "uavmaneuver"
MAX_MODULE_LINES = 300
MAX_FUNCTION_LINES = 60


class Offender(NamedTuple):
    path: str  # relative to the package, "/"-separated
    function: str | None  # None: the module is too long
    lines: int


def offenders(root):
    """Every module of `root` over :data:`MAX_MODULE_LINES` lines and every function over
    :data:`MAX_FUNCTION_LINES`, in path order."""
    found = []
    for path in sorted(root.rglob("*.py")):
        source = path.read_text(encoding="utf-8")
        name = path.relative_to(root).as_posix()
        n_lines = len(source.splitlines())
        if n_lines > MAX_MODULE_LINES:
            found.append(Offender(name, None, n_lines))
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                length = node.end_lineno - node.lineno + 1
                if length > MAX_FUNCTION_LINES:
                    found.append(Offender(name, node.name, length))
    return found


def size_reason(source):
    """The module docstring's line starting ``Size:`` (its reason for being large), or None."""
    doc = ast.get_docstring(ast.parse(source)) or ""
    reasons = [line.strip() for line in doc.splitlines() if line.strip().startswith("Size:")]
    return reasons[0] if reasons and len(reasons[0]) > len("Size:") else None


def unexplained(root, known=frozenset()):
    """Offenders of `root` neither in `known` ((path, function or None) pairs) nor explained by
    their module's ``Size:`` line."""
    return [o for o in offenders(root) if (o.path, o.function) not in known
            and size_reason((root / o.path).read_text(encoding="utf-8")) is None]


def describe(found):
    return "\n".join(f"{o.path}: {'module' if o.function is None else o.function + '()'} has {o.lines} lines "
                     f"(limit {MAX_MODULE_LINES if o.function is None else MAX_FUNCTION_LINES})" for o in found)


def test_every_module_and_function_is_small_or_says_why():
    found = unexplained(PACKAGE)
    assert not found, ("split these, or give the module's docstring a line 'Size: <why>':\n" + describe(found))


def _function(name, lines):
    """Source of a function of exactly `lines` lines."""
    return f"def {name}():\n" + "    x = 0\n" * (lines - 2) + "    return x\n"


def test_a_planted_long_function_and_module_are_caught_and_a_size_line_excuses_them(tmp_path):
    package = tmp_path / "pkg"
    (package / "sub").mkdir(parents=True)
    (package / "ok.py").write_text('"""Fine."""\n\n\n' + _function("at_limit", MAX_FUNCTION_LINES))
    (package / "sub" / "long.py").write_text('"""Too long."""\n\n\nclass A:\n'
                                             + "".join("    " + line + "\n"
                                                       for line in _function("method", MAX_FUNCTION_LINES + 1)
                                                       .splitlines()))
    (package / "big.py").write_text('"""Many lines."""\n' + "X = 1\n" * MAX_MODULE_LINES)
    assert {(o.path, o.function, o.lines) for o in unexplained(package)} == {
        ("sub/long.py", "method", MAX_FUNCTION_LINES + 1), ("big.py", None, MAX_MODULE_LINES + 1)}
    assert [o.path for o in unexplained(package, {("big.py", None)})] == ["sub/long.py"]
    (package / "sub" / "long.py").write_text('"""Too long.\n\nSize:\n"""\n' + _function("f", 70))  # no reason given
    (package / "big.py").write_text('"""Many lines.\n\nSize: one table of constants, read as a whole.\n"""\n'
                                    + "X = 1\n" * MAX_MODULE_LINES)
    assert [(o.path, o.function) for o in unexplained(package)] == [("sub/long.py", "f")]
