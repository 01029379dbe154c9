"""Many cities at once: the specification of a city family or of one multiverse reading
(:mod:`.specification`), every policy on a batch of generated cities (:mod:`.ensemble`) and the
sensitivity studies' settings (:mod:`.studies`). Imports :mod:`uavmaneuver.pipeline` and below.
"""
