"""numba, configured once: modules with compiled loops take ``njit`` from here.

Compiled code is cached under a hash of this package's sources (every module of the tree,
:func:`uavmaneuver.core.sources.tree_digest`). numba revalidates a cached function against its own
file only, while our loops inline compiled helpers from other modules (streams, environment): after editing a helper, a stale cache would run the old code. A directory
per source hash makes every edit recompile. Since that hash says which code a directory holds,
the folder the sources sit in is left out of the cache path (:class:`SourceKeyedLocator`): a
moved or copied checkout finds the code compiled for it. Importing this module sets both, before
any function is decorated, and loads numba's numpy support without a probe our loops do not need
(:func:`_skip_blas_probe`); modules that compile nothing never import numba.
"""

import os
from pathlib import Path

import numba
from numba import njit
from numba.core.caching import UserProvidedCacheLocator

from .sources import PACKAGE_ROOT, tree_digest

__all__ = ["njit"]


def _source_keyed_cache_dir():
    package = PACKAGE_ROOT
    digest = tree_digest(package)  # every module of the tree, as the artifacts' provenance has it
    base = os.environ.get("NUMBA_CACHE_DIR")
    if not base:
        base = package / "__pycache__" if os.access(package, os.W_OK) else Path.home() / ".cache" / "numba"
    return str(Path(base) / f"uavmaneuver-{digest[:16]}")


class SourceKeyedLocator(UserProvidedCacheLocator):
    """numba's locator for ``numba.config.CACHE_DIR``, with the source's folder name in the cache
    path where numba puts a hash of its whole path."""

    @classmethod
    def get_suitable_cache_subpath(cls, py_file):
        return os.path.basename(os.path.dirname(os.path.abspath(py_file)))


numba.config.CACHE_DIR = _source_keyed_cache_dir()
if not os.environ.get("NUMBA_CACHE_LOCATOR_CLASSES"):  # numba's own locators if ours cannot write
    numba.config.CACHE_LOCATOR_CLASSES = f"{__name__}.SourceKeyedLocator,InTreeCacheLocator,UserWideCacheLocator"


def _skip_blas_probe():
    """Load numba's numpy support without its probe for SciPy's BLAS.

    When the first compiled function loads, numba imports its numpy support, which imports
    scipy.linalg (0.4 CPU-s, a fifth of a pipeline job's start) to learn whether np.dot of two
    vectors may call BLAS; without it that product is a plain loop. None of our compiled loops
    calls np.dot, np.vdot or np.linalg (``tests/test_jit.py`` checks), so nothing they compute
    changes. np.linalg in compiled code still finds SciPy, which it looks for when it compiles.
    """
    import numba.np.linalg as linalg

    probe = linalg.ensure_blas

    def unavailable():
        raise ImportError("the BLAS probe is skipped (uavmaneuver.core.jit)")

    linalg.ensure_blas = unavailable
    try:
        import numba.np.arraymath  # noqa: F401  binds ensure_blas at import and runs it once
    finally:
        linalg.ensure_blas = probe


_skip_blas_probe()
