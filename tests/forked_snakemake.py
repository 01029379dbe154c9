"""Snakemake dry runs in fresh processes forked from one that has imported Snakemake already.

A dry run of this workflow takes about 4 s of CPU, half of it importing Snakemake and collecting
its plug-ins, and the suite makes dozens. Run as a script, this module is a small server that
does that once, then forks a new process for every request, which does what ``python -m
snakemake ARGS`` does in the workflow copy: ``snakemake.cli.main(ARGS)`` with the copy as working
directory, the given environment, the working directory and ``PYTHONPATH`` first on
``sys.path``, and ``sys.argv`` as ``-m`` sets it. The server imports nothing of the package, so
every run imports the copy's own, as a subprocess does. :func:`workflow_helpers.dry_run` is the
client; a run that checks what planning imports, or that needs another interpreter, still uses a
real subprocess (:func:`workflow_helpers.spawn_snakemake`).

Protocol, one JSON object per line: the request ``{"args", "cwd", "env", "output"}`` on stdin,
the reply ``{"code"}`` on stdout once the run has ended; its stdout and stderr, merged, are in
the file ``output``.
"""

import json
import os
import sys
from pathlib import Path

import snakemake.cli
import snakemake.workflow
from snakemake_interface_executor_plugins.registry import ExecutorPluginRegistry
from snakemake_interface_report_plugins.registry import ReportPluginRegistry
from snakemake_interface_storage_plugins.registry import StoragePluginRegistry


def _run(args, cwd, env, output):
    """In the forked process: the run, its output into the file `output`; returns its exit code."""
    os.chdir(cwd)
    os.environ.clear()
    os.environ.update(env)
    sys.path[:0] = [cwd, *filter(None, env.get("PYTHONPATH", "").split(os.pathsep))]
    sys.argv = [str(Path(snakemake.cli.__file__).with_name("__main__.py")), *args]  # as ``-m`` sets it
    snakemake.workflow.Workflow._rundir = cwd  # taken when Snakemake is imported; only logged
    fd = os.open(output, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    try:
        snakemake.cli.main(args)
        return 0
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    finally:
        sys.stdout.flush()
        sys.stderr.flush()


def serve(requests=sys.stdin, replies=sys.stdout):
    for registry in (ExecutorPluginRegistry, StoragePluginRegistry, ReportPluginRegistry):
        registry().plugins  # noqa: B018 (collects the plug-ins, as every start of Snakemake does)
    for line in requests:
        request = json.loads(line)
        pid = os.fork()
        if pid == 0:
            code = 1
            try:
                code = _run(request["args"], request["cwd"], request["env"], request["output"])
            finally:
                os._exit(code)
        _, status = os.waitpid(pid, 0)
        replies.write(json.dumps({"code": os.waitstatus_to_exitcode(status)}) + "\n")
        replies.flush()


if __name__ == "__main__":
    serve()
