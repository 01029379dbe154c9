"""Online UAV maneuver design for uplink NOMA by Q-learning.

The package is layered: each subpackage imports only from those below it, in this order:
:mod:`.core`, :mod:`.physics`, :mod:`.agents`, :mod:`.pipeline`, :mod:`.ensembles`,
:mod:`.analysis`, :mod:`.report`, :mod:`.gym`; :mod:`.names` and :mod:`.units` sit at the top and
import nothing. The stable public modules keep their short names (:data:`PUBLIC_MODULES`):
``uavmaneuver.geometry`` is :mod:`uavmaneuver.physics.geometry`, the same module object, imported
only when asked for (building the workflow's DAG imports none of them).
"""

import importlib
import importlib.abc
import importlib.util
import sys

__version__ = "0.1.0"

#: The public API's module names (short name -> where the module lives).
PUBLIC_MODULES = {
    "geometry": "physics.geometry",
    "channel": "physics.channel",
    "noma": "physics.noma",
    "stats": "analysis.stats",
}


class _PublicNames(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Imports ``uavmaneuver.<short>`` as the module :data:`PUBLIC_MODULES` names: an alias, not a
    copy, so ``uavmaneuver.geometry is uavmaneuver.physics.geometry``."""

    def find_spec(self, fullname, path=None, target=None):
        package, _, short = fullname.rpartition(".")
        if package == __name__ and short in PUBLIC_MODULES:
            return importlib.util.spec_from_loader(fullname, self)
        return None

    def create_module(self, spec):
        return importlib.import_module(f"{__name__}.{PUBLIC_MODULES[spec.name.rpartition('.')[2]]}")

    def exec_module(self, module):
        """Nothing to run: :meth:`create_module` returned the imported module."""


sys.meta_path.append(_PublicNames())
