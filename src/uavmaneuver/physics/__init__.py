"""The world the UAV flies in: city geometry and sightlines, the segmented channel, uplink NOMA
rates, the users' walks, and the scenario and environment that hold everything independent of
the learner. Imports only :mod:`uavmaneuver.core` (and the names and units at the top).
"""
