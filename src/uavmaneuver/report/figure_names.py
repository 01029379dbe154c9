"""Figures named outside :data:`uavmaneuver.names.FIGURES`: the multiverse's inference and the
paper's extension (the ``maneuvers`` target).

Every job's code digest holds the bytes of :mod:`uavmaneuver.names` (every script imports it), so
a figure named there reruns every simulation of a finished run; these are drawn by the
``multiverse`` target beside :data:`uavmaneuver.names.MULTIVERSE_FIGURES` and printed in the
report's multiverse section like them. Plain data, importable while the workflow plans.
"""

#: target -> figure name (results/<run>/figures/<name>.{pdf,png,csv}, its script
#: workflow/scripts/figures/<name>.py), as in :data:`uavmaneuver.names.FIGURES`.
INFERENCE_FIGURES = {"decision_sensitivity": "decision_sensitivity"}

#: The paper's extension (``snakemake maneuvers``): target -> figure name, as above. The report
#: names its file instead of printing it (its pages have no room, as for
#: :data:`uavmaneuver.names.REPORT_FILE_FIGURES`).
MANEUVER_FIGURES = {"fig8": "fig8_maneuvers"}
