"""Who decides where to fly: tabular Q-learning (offline pre-training and online), the baseline
policies (heuristic, static, random), the oracle by backward induction, per-user rates of a run,
and the plug-in agents' interface. Imports :mod:`uavmaneuver.physics` and below.
"""
