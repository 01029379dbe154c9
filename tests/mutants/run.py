"""Plant each fault of tests/mutants/mutants.py, one at a time, and see whether the fast suite catches it.

    python tests/mutants/run.py                      # every mutant against this checkout's tests
    python tests/mutants/run.py --only engine.claim  # mutants whose name contains a text
    python tests/mutants/run.py --tests-from REV     # against the tests of an older commit

The repository is copied once into a temporary folder (this checkout's files, tracked and
untracked but not ignored; with ``--tests-from`` the ``tests/`` folder of that commit instead of
this one's). For each mutant its old text is replaced by the new one in the copy, the fast suite
(``-m "not workflow and not slurm and not paper"``) runs there with the copy's ``src`` first on
PYTHONPATH, and the file is restored. A mutant is *caught* when a test fails, *missed* when the
suite passes, *not applicable* when its old text is not found exactly once. To save time the
test modules that name the mutated module run first, on their own; only if they all pass does
the whole fast suite run (either way a failing test is a failing test of the fast suite).
Before the mutants, the unmutated copy must pass the fast suite (``--skip-clean`` skips that).

With ``--impact`` the whole suite is replaced by the test modules that can reach the mutated
code: one traced run of the unmutated suite (tests/mutants/impact.py) records, for every test
module, which functions of the mutated files its tests call, in pytest's workers and in every
Python subprocess they start; a mutant then runs the modules that name its file, those that call
the function around its old text (any that call into the file, for a line outside functions) and
those whose subprocesses could not be followed. A module that never runs the mutated code cannot
fail on it, so the verdicts are those of the whole suite, in a fraction of the time.

The package's compiled loops are cached under a hash of all its sources (``uavmaneuver.core.jit``),
so every edit would recompile them; a mutated file that compiles nothing changes no compiled
code, and its run starts from a copy of the unmutated cache.
"""

import argparse
import ast
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutants import MUTANTS  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
FAST = "not workflow and not slurm and not paper"
PYTEST = [sys.executable, "-m", "pytest", "-m", FAST, "-x", "-q", "-p", "no:cacheprovider"]


def copy_repository(target, tests_from=None):
    """This checkout's files (tracked and untracked, not ignored) in `target`; with `tests_from`,
    the tests/ folder of that commit instead of this one's."""
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=REPO,
                            capture_output=True, check=True).stdout.decode().split("\0")
    for name in filter(None, listed):
        source = REPO / name
        if source.is_file() and not (tests_from and name.startswith("tests/")):
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target / name)
    if tests_from:
        archive = subprocess.run(["git", "archive", tests_from, "tests"], cwd=REPO, capture_output=True, check=True)
        subprocess.run(["tar", "-x", "-C", str(target)], input=archive.stdout, check=True)
    for cache in (REPO / "src" / "uavmaneuver" / "__pycache__").glob("uavmaneuver-*"):
        shutil.copytree(cache, target / "src" / "uavmaneuver" / "__pycache__" / cache.name, dirs_exist_ok=True)


def environment(root):
    """os.environ with `root`/src first on PYTHONPATH and this checkout's src taken off it."""
    env = dict(os.environ)
    mine = str(REPO / "src")
    rest = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p and os.path.abspath(p) != mine]
    env["PYTHONPATH"] = os.pathsep.join([str(root / "src"), *rest])
    return env


def cache_dir(root):
    """The compiled-code cache folder the package in `root` would use, or None if it cannot say."""
    code = "from uavmaneuver.core.jit import _source_keyed_cache_dir as d; print(d())"
    proc = subprocess.run([sys.executable, "-c", code], cwd=root, env=environment(root), capture_output=True, text=True)
    return Path(proc.stdout.strip()) if proc.returncode == 0 and proc.stdout.strip() else None


def run(command, timeout, **kwargs):
    """(return code or "timeout", stdout) of `command` in a session of its own, which is ended with
    all its processes on a timeout or when this runner is stopped."""
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True, **kwargs)
    try:
        out, _ = proc.communicate(timeout=timeout)
        return proc.returncode, out
    except subprocess.TimeoutExpired:
        return "timeout", ""
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def pytest(root, args, timeout):
    """(return code, seconds, the first failing tests) of pytest `args` in `root`."""
    start = time.monotonic()
    code, out = run([*PYTEST, *args], timeout, cwd=root, env=environment(root))
    return code, time.monotonic() - start, re.findall(r"^(?:FAILED|ERROR) (\S+)", out or "", re.M)


def naming_modules(root, path):
    """Test modules of `root` that name the module at `path` (run first: they are likeliest to catch it)."""
    stem = Path(path).stem
    return sorted(str(p.relative_to(root)) for p in (root / "tests").glob("test_*.py") if stem in p.read_text())


def record_impact(root, paths, timeout):
    """{test module: set of (file, first line, last line, code name) of called code} and the modules whose
    subprocesses escaped the probe, from one traced run of the unmutated fast suite in `root`."""
    probe = Path(tempfile.mkdtemp(prefix="probe-", dir=root))
    (probe / "sitecustomize.py").write_text(
        "import os, sys\n"
        "if os.environ.get('MUTANT_IMPACT_LOG'):\n"
        f"    sys.path.insert(0, {str(Path(__file__).parent)!r})\n"
        "    import impact\n"
        "    impact.install()\n")
    log = probe / "impact.jsonl"
    env = environment(root)
    env.update(PYTHONPATH=os.pathsep.join([str(probe), str(Path(__file__).parent), env["PYTHONPATH"]]),
               MUTANT_IMPACT_LOG=str(log), MUTANT_IMPACT_SITE=str(probe),
               MUTANT_IMPACT_FILES=os.pathsep.join(str(Path(p).relative_to("src")) for p in paths))
    code, out = run([sys.executable, "-m", "pytest", "-m", FAST, "-q", "-p", "no:cacheprovider", "-p", "impact"],
                    timeout, cwd=root, env=env)
    if code != 0:
        raise SystemExit("the traced unmutated fast suite failed:\n" + (out or "")[-3000:])
    called, unfollowed = {}, set()
    for line in log.read_text().splitlines():
        entry = json.loads(line)
        module = entry["test"].split("::")[0]
        if not module.endswith(".py"):  # the session or a folder: conftest imports, nothing a mutant changes
            continue
        if entry.get("unfollowed"):
            unfollowed.add(module)
        called.setdefault(module, set()).update(
            (str(Path("src") / f), first, last, name) for f, first, last, name in entry["spans"])
    return called, unfollowed


def line_range(text, old):
    """First and last line (1-based) of the one occurrence of `old` in `text`."""
    first = text[:text.index(old)].count("\n") + 1
    return first, first + old.count("\n")


def inside_a_function(text, first, last):
    """Whether lines first..last lie in a function's body (not its header, not module or class level)."""
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.body:
            if node.body[0].lineno <= first and last <= node.end_lineno:
                return True
    return False


def impacted(root, mutant, text, impact):
    """Test modules that name the mutated module, reach the mutated code of `text` (the file before
    the mutant), or escaped the probe."""
    called, unfollowed = impact
    first, last = line_range(text, mutant.old)
    local = inside_a_function(text, first, last)
    reach = {m for m, spans in called.items()
             if any(f == mutant.path and (not local or (a <= last and first <= b and name != "<module>"))
                    for f, a, b, name in spans)}
    return sorted(reach | unfollowed | set(naming_modules(root, mutant.path)))


def run_mutant(root, mutant, baseline_cache, timeout, tests=(), impact=None):
    """(status, seconds, failing tests) of one mutant, its file restored afterwards; with `tests`,
    those test paths alone instead of the fast suite (to iterate on new tests)."""
    target = root / mutant.path
    original = target.read_text()
    if original.count(mutant.old) != 1:
        return "not applicable", 0.0, []
    cache = None
    reach = impacted(root, mutant, original, impact) if impact is not None and not tests else None
    try:
        target.write_text(original.replace(mutant.old, mutant.new))
        if baseline_cache is not None and baseline_cache.is_dir() and "njit" not in original:
            cache = cache_dir(root)
            if cache is not None and cache != baseline_cache:
                shutil.copytree(baseline_cache, cache, dirs_exist_ok=True)
        total, failed = 0.0, []
        if tests:
            stages = [["-n", "0", *tests]]
        elif reach is not None:
            stages = [[*(["-n", "0"] if len(reach) == 1 else []), *reach]] if reach else []
        else:
            first = naming_modules(root, mutant.path)
            stages = ([["-n", "0", *first]] if first else []) + [[]]
        for stage in stages:  # e.g. the modules naming it, then the whole suite
            code, seconds, failed = pytest(root, stage, timeout)
            total += seconds
            if code in (1, 2) and any("::" in f for f in failed):  # 2: -x under xdist stops the session
                return "caught", total, failed
            if code not in (0, 5):  # 5: nothing collected; else a collection error, a timeout
                return f"error ({code})", total, failed
        return "missed", total, []
    finally:
        target.write_text(original)
        if cache is not None and cache != baseline_cache:
            shutil.rmtree(cache, ignore_errors=True)


def impact_map(root, saved, timeout):
    """:func:`record_impact` of every mutated file, or its result saved in the file `saved` (then
    reused: it holds for one set of tests and sources)."""
    if saved and saved.is_file():
        data = json.loads(saved.read_text())
        return {m: {tuple(s) for s in spans} for m, spans in data["called"].items()}, set(data["unfollowed"])
    start = time.monotonic()
    called, unfollowed = record_impact(root, sorted({m.path for m in MUTANTS}), timeout)
    if saved:
        saved.write_text(json.dumps({"called": {m: sorted(s) for m, s in called.items()},
                                     "unfollowed": sorted(unfollowed)}))
    print(f"traced the unmutated fast suite in {time.monotonic() - start:.0f} s; modules whose subprocesses "
          f"escaped the probe (always run): {' '.join(sorted(unfollowed)) or 'none'}", flush=True)
    return called, unfollowed


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="*", default=[], help="run the mutants whose name contains one of these")
    parser.add_argument("--tests-from", metavar="REV", help="use the tests/ folder of this commit")
    parser.add_argument("--skip-clean", action="store_true", help="do not first run the unmutated suite")
    parser.add_argument("--timeout", type=float, default=1800, help="seconds per pytest run")
    parser.add_argument("--markdown", type=Path, help="also write the table to this file")
    parser.add_argument("--impact", action="store_true",
                        help="instead of the whole suite, the modules that reach the mutated code (see above)")
    parser.add_argument("--impact-map", type=Path, help="with --impact: reuse the traced run saved in this file "
                        "(JSON), or save it there; it holds for one set of tests and sources")
    parser.add_argument("--tests", nargs="*", default=[],
                        help="run only these test paths (relative to the repository) instead of the fast suite")
    args = parser.parse_args(argv)
    chosen = [m for m in MUTANTS if not args.only or any(o in m.name for o in args.only)]
    rows = []
    with tempfile.TemporaryDirectory(prefix="mutants-") as tmp:
        root = Path(tmp)
        copy_repository(root, args.tests_from)
        if not args.skip_clean:
            code, seconds, failed = pytest(root, ["-n", "0", *args.tests] if args.tests else [], args.timeout)
            print(f"unmutated {'tests' if args.tests else 'fast suite'}: return code {code} in {seconds:.0f} s",
                  *failed, flush=True)
            if code != 0:
                raise SystemExit("the unmutated copy does not pass the fast suite: fix that first")
        baseline_cache = cache_dir(root)
        impact = impact_map(root, args.impact_map, args.timeout) if args.impact and not args.tests else None
        for mutant in chosen:
            status, seconds, failed = run_mutant(root, mutant, baseline_cache, args.timeout, args.tests, impact)
            rows.append((mutant, status, seconds, failed))
            print(f"{status:>14}  {seconds:6.0f} s  {mutant.name}  {failed[0] if failed else ''}", flush=True)
    counts = {s: sum(r[1] == s for r in rows) for s in dict.fromkeys(r[1] for r in rows)}
    total = ", ".join(f"{n} {s}" for s, n in counts.items())
    lines = ["| mutant | file | breaks | status | first failing test |", "|---|---|---|---|---|"]
    lines += [f"| {m.name} | {Path(m.path).name} | {m.breaks} | {s} | {f[0] if f else ''} |" for m, s, _, f in rows]
    scope = f" (tests of {args.tests_from})" if args.tests_from else ""
    scope += f" (only {' '.join(args.tests)})" if args.tests else (" (impact-selected modules)" if impact else "")
    lines += ["", f"{len(rows)} mutants: {total}{scope}"]
    print("\n".join(lines))
    if args.markdown:
        args.markdown.write_text("\n".join(lines) + "\n")
    return 0 if not counts.get("missed") else 1


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # stopped: restore the file, end the suite, clean up
    raise SystemExit(main())
