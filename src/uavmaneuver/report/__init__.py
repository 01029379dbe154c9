"""What a reader sees: tables in CSV, Markdown and LaTeX, the report's generated sentences, the
README's glance and the run's check against its committed numbers, and the figures. Imports
:mod:`uavmaneuver.analysis` and below; only this layer imports matplotlib.
"""
