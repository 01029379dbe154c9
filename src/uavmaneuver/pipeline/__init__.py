"""The pipeline's view of a config: the layered config checked before any job
(:mod:`.validation`) and read into the objects the layers below take (:mod:`.configuration`).
Imports :mod:`uavmaneuver.agents` and below.
"""
