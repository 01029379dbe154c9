"""Atomic, pickle-free, byte-reproducible artifact files with provenance.

`numpy.savez` stamps every member with the current time, so two identical runs would differ in
bytes; :func:`save_npz` writes the same zip layout with a fixed timestamp instead.
"""

import hashlib
import io
import json
import os
import tempfile
import zipfile
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path

import numpy as np

from . import __version__

_EPOCH = (1980, 1, 1, 0, 0, 0)


def source_hash():
    """SHA-256 over the package's own source files: changes whenever the simulation code does."""
    digest = hashlib.sha256()
    for path in sorted(Path(__file__).parent.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def provenance(config_subset):
    """What produced an artifact: the config it depends on, the package version and source hash."""
    return {"config": config_subset, "package_version": __version__, "source_sha256": source_hash()}


@contextmanager
def atomic_path(path):
    """Yield a temporary path next to `path`; rename it onto `path` only if the block succeeds."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes owner-only files; give a plain write's mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def save_npz(path, arrays, meta):
    """Write `arrays` (name -> ndarray) and JSON `meta` to `path` atomically and reproducibly."""
    members = dict(arrays)
    members["meta_json"] = np.array(json.dumps(meta, sort_keys=True, default=_jsonable))
    with atomic_path(path) as tmp, zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(members):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asarray(members[name]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=_EPOCH)
            info.compress_type = zipfile.ZIP_DEFLATED
            zf.writestr(info, buf.getvalue())


def load_npz(path):
    """Read an artifact written by :func:`save_npz`: (arrays dict, meta dict)."""
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files if k != "meta_json"}
        meta = json.loads(str(data["meta_json"])) if "meta_json" in data.files else {}
    return arrays, meta


def write_text(path, text):
    """Write a text file atomically."""
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)


def _jsonable(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


@lru_cache(maxsize=None)
def module_sources(*modules):
    """Source files of the package modules `modules` and of everything they import from the
    package (followed through relative imports), so a rule can list exactly the code it runs.

    Cached: the workflow asks once per job while it builds the DAG.
    """
    import ast

    here = Path(__file__).parent
    seen, todo = set(), list(modules)
    while todo:
        name = todo.pop()
        if name in seen or not (here / f"{name}.py").is_file():
            continue  # already seen, or a package attribute (e.g. __version__), not a module
        seen.add(name)
        tree = ast.parse((here / f"{name}.py").read_text())
        for node in tree.body:  # module-level imports only: function-local ones are the caller's choice
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                if node.module:
                    todo.append(node.module.split(".")[0])
                else:
                    todo.extend(alias.name for alias in node.names)
    seen.add("__init__")
    return tuple(sorted(str(here / f"{m}.py") for m in seen))
