"""From simulated curves to verdicts: statistics with nested intervals, the figures' tidy
tables, the three verdict rules, the paper's claims and ours (one function each), fairness, the
late decline and the multiverse. Imports :mod:`uavmaneuver.ensembles` and below.
"""
