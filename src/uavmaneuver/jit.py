"""numba, configured once: modules with compiled loops take ``njit`` from here.

Compiled code is cached under a hash of this package's sources. numba revalidates a cached
function against its own file only, while our loops inline compiled helpers from other modules
(streams, environment): after editing a helper, a stale cache would run the old code. A directory
per source hash makes every edit recompile. Importing this module sets that directory, before any
function is decorated; modules that compile nothing never import numba.
"""

import hashlib
import os
from pathlib import Path

import numba
from numba import njit

__all__ = ["njit"]


def _source_keyed_cache_dir():
    package = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted(package.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    base = os.environ.get("NUMBA_CACHE_DIR")
    if not base:
        base = package / "__pycache__" if os.access(package, os.W_OK) else Path.home() / ".cache" / "numba"
    return str(Path(base) / f"uavmaneuver-{digest.hexdigest()[:16]}")


numba.config.CACHE_DIR = _source_keyed_cache_dir()
