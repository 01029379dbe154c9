"""Online UAV maneuver design for uplink NOMA by Q-learning."""

import hashlib
import os
from pathlib import Path

__version__ = "0.1.0"


def _use_source_keyed_numba_cache():
    """Cache compiled loops under a hash of this package's sources.

    numba revalidates a cached function against its own file only, while our loops inline
    compiled helpers from other modules (streams, environment): after editing a helper, a stale
    cache would run the old code. A directory per source hash makes every edit recompile.
    """
    import numba

    package = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted(package.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    name = f"uavmaneuver-{digest.hexdigest()[:16]}"
    base = os.environ.get("NUMBA_CACHE_DIR")
    if not base:
        base = package / "__pycache__" if os.access(package, os.W_OK) else Path.home() / ".cache" / "numba"
    numba.config.CACHE_DIR = str(Path(base) / name)


_use_source_keyed_numba_cache()
