"""Which test runs which code of the mutated files: a pytest plugin (``-p impact``) and, through a
``sitecustomize`` the runner writes, the same probe in every Python subprocess a test starts.

For every code object called from a file whose path ends with one of ``MUTANT_IMPACT_FILES``
(``os.pathsep``-separated, e.g. ``uavmaneuver/digest.py``, so that copies of the package a test
makes count too), one JSON line ``{"test": nodeid, "spans": [[file, first, last, name], ...]}`` is
appended to ``MUTANT_IMPACT_LOG``, ``file`` being that ending and the test the one running (its id
is passed to subprocesses in ``MUTANT_IMPACT_TEST``); code run while a test module is imported is
the module's. A subprocess given an environment without the probe gets it added (its PYTHONPATH
extended by the probe's folder, last); one started with ``-I``, ``-S`` or ``-E`` cannot be
followed: its test is logged with ``"unfollowed": true``, and the runner then always runs that
test's module. Only ``call`` events are traced (no line events): the suite runs about as fast.
"""

import json
import os
import subprocess
import sys
import threading

LOG, FILES, TEST, SITE = "MUTANT_IMPACT_LOG", "MUTANT_IMPACT_FILES", "MUTANT_IMPACT_TEST", "MUTANT_IMPACT_SITE"
_files = tuple(filter(None, os.environ.get(FILES, "").split(os.pathsep)))
_seen = {}  # test id -> set of (file, first line, last line, code name)
_spans = {}  # code object -> its span


def _span(code):
    span = _spans.get(code)
    if span is None:
        lines = [line for _, _, line in code.co_lines() if line is not None] or [code.co_firstlineno]
        ending = next(f for f in _files if code.co_filename.endswith(f))
        span = _spans[code] = (ending, code.co_firstlineno, max(lines), code.co_name)
    return span


def _tracer(frame, event, arg):
    if event == "call" and frame.f_code.co_filename.endswith(_files):
        _seen.setdefault(os.environ.get(TEST, ""), set()).add(_span(frame.f_code))
    return None


def flush(extra=None):
    """Append what was seen since the last flush to the log."""
    if not os.environ.get(LOG):
        return
    lines = [json.dumps({"test": test, "spans": sorted(spans)}) for test, spans in _seen.items() if spans]
    if extra:
        lines.append(json.dumps(extra))
    _seen.clear()
    if lines:
        with open(os.environ[LOG], "a") as log:
            log.write("\n".join(lines) + "\n")


def install():
    """Trace calls into the watched files in this process (a no-op without the log variable)."""
    if os.environ.get(LOG) and _files:
        sys.settrace(_tracer)
        threading.settrace(_tracer)
        import atexit

        atexit.register(flush)


_popen_init = subprocess.Popen.__init__


def _with_probe(env):
    """`env` (a subprocess's environment, None for this one's) with the probe's variables and folder."""
    if env is None:
        return None
    site = os.environ[SITE]
    path = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
    return {**env, **{k: os.environ[k] for k in (LOG, FILES, SITE, TEST) if k in os.environ},
            "PYTHONPATH": os.pathsep.join(path if site in path else [*path, site])}


def _watched_popen(self, *args, env=None, **kwargs):
    argv = args[0] if args else kwargs.get("args", [])
    argv = [argv] if isinstance(argv, (str, bytes, os.PathLike)) else list(argv)
    if {"-I", "-S", "-E"} & {str(a) for a in argv}:
        flush({"test": os.environ.get(TEST, ""), "spans": [], "unfollowed": True})
    _popen_init(self, *args, env=_with_probe(env), **kwargs)


# -- the pytest plugin ------------------------------------------------------------------------------


def pytest_configure(config):
    install()
    subprocess.Popen.__init__ = _watched_popen


def pytest_collectstart(collector):
    os.environ[TEST] = collector.nodeid


def pytest_runtest_logstart(nodeid, location):
    os.environ[TEST] = nodeid


def pytest_runtest_logfinish(nodeid, location):
    flush()
