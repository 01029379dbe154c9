"""Online UAV maneuver design for uplink NOMA by Q-learning."""

__version__ = "0.1.0"
