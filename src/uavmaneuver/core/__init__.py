"""The ground floor: what every layer above needs and nothing about UAVs.

Atomic, provenance-stamped artifacts (:mod:`.artifacts`), progress lines (:mod:`.progress`), which
package code a pipeline step runs (:mod:`.sources`), config key paths (:mod:`.keypaths`), numba
configured once (:mod:`.jit`), random streams derived from names (:mod:`.streams`) and the compiled
draws built on them (:mod:`.draws`). Imports nothing of the package but :mod:`uavmaneuver.names`
and :mod:`uavmaneuver.units`.
"""
