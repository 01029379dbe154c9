"""Atomic, pickle-free, byte-reproducible artifact files with provenance.

`numpy.savez` stamps every member with the current time, so two identical runs would differ in
bytes; :func:`save_npz` writes the same zip layout with a fixed timestamp instead. The readers
(:func:`load_npz`, :func:`read_table`) raise one error, :class:`DamagedArtifactError`, for a file
that is not what the writers write (cut short by a full disk or an interrupted copy, overwritten,
empty), naming the file and how to rebuild it.
"""

import csv
import io
import json
import os
import tempfile
import zipfile
import zlib
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .. import __version__
from .sources import tree_digest

_EPOCH = (1980, 1, 1, 0, 0, 0)
#: What numpy and zipfile raise for a file that is not a whole archive of arrays.
_NPZ_ERRORS = (zipfile.BadZipFile, zlib.error, EOFError, ValueError, KeyError, AttributeError, TypeError)


class DamagedArtifactError(ValueError):
    """An artifact that cannot be read as its writer wrote it; the message names the file, says
    it is damaged and how to rebuild it."""

    def __init__(self, path, reason):
        super().__init__(f"{path} is damaged ({reason}): delete it and rerun snakemake (the same command), "
                         "which runs the job that writes it again")
        self.path, self.reason = str(path), reason


def source_hash():
    """SHA-256 over every module of the package tree, subpackages included
    (:func:`uavmaneuver.core.sources.tree_digest`): changes whenever the code does."""
    return tree_digest()


def provenance(config_subset, **job):
    """What produced an artifact, enough to make it again: the config it depends on (each key
    under its config name), what its job was asked for (`job`: wildcards and the arguments derived
    from them, kept apart so no config key is overwritten), the package version and source hash."""
    return {"config": config_subset, "job": job, "package_version": __version__, "source_sha256": source_hash()}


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
    """Read an artifact written by :func:`save_npz`: (arrays dict, meta dict).

    Raises :class:`DamagedArtifactError` for a file that is not a whole archive of arrays (and
    FileNotFoundError, as ``open`` does, for a missing one).
    """
    with open(path, "rb") as f:
        head = f.read(4)
    if head != b"PK\x03\x04":  # not a zip file from its first byte: numpy would guess a pickle
        raise DamagedArtifactError(path, "the file is empty" if not head else "not a zip archive of arrays")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files if k != "meta_json"}
            meta = json.loads(str(data["meta_json"])) if "meta_json" in data.files else {}
    except _NPZ_ERRORS as err:
        raise DamagedArtifactError(path, f"not a whole archive of arrays: {type(err).__name__}: {err}") from None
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


def write_table(df, path):
    """Write a tidy table as CSV atomically, numbers to 6 significant digits."""
    write_text(path, df.to_csv(index=False, float_format="%.6g"))


def read_table(path, **kwargs):
    """Read a table written by :func:`write_table` as a DataFrame (`kwargs`: ``pandas.read_csv``'s).

    Raises :class:`DamagedArtifactError` for a file that is not one: not UTF-8 text, empty, cut
    short (its last line unfinished), or with a row whose number of fields is not its header's.
    """
    import pandas as pd

    raw = Path(path).read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise DamagedArtifactError(path, f"not UTF-8 text: {err}") from None
    reason = _table_problem(text, csv.reader(io.StringIO(text)))
    if reason is None:
        try:
            return pd.read_csv(io.StringIO(text), **kwargs)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, csv.Error) as err:
            reason = f"{type(err).__name__}: {err}"
    raise DamagedArtifactError(path, reason)


def _table_problem(text, rows):
    """Why `text` (a CSV file's, parsed into `rows`) is not a whole table, or None."""
    if not text.strip():
        return "the file is empty"
    if not text.endswith("\n"):
        return "cut short: its last line is unfinished"
    try:
        widths = [(number, len(row)) for number, row in enumerate(rows, start=1) if row]  # blank lines: skipped
    except csv.Error as err:
        return f"not a CSV table: {err}"
    header = widths[0][1]
    bad = next(((n, w) for n, w in widths if w != header), None)
    return None if bad is None else f"row {bad[0]} has {bad[1]} fields, its header {header}"


def load_runs(paths):
    """Concatenate run artifacts of one policy along the seed axis, sorted by seed."""
    parts = [load_npz(p)[0] for p in paths]
    seeds = np.concatenate([p["seeds"] for p in parts])
    order = np.argsort(seeds, kind="stable")
    keys = ("rate", "cell", "los_users") + tuple(k for k in ("user_rate", "user_rate_sic", "symmetric_rate", "level")
                                                   if k in parts[0])  # every user's rates and the level, where recorded
    return {"seeds": seeds[order], **{k: np.concatenate([p[k] for p in parts])[order] for k in keys}}
