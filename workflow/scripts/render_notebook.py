"""Execute a jupytext notebook against the pipeline's outputs and render it to HTML.

Cell ids are numbered and timings are not recorded, so the same inputs give the same bytes.
"""
import os
import time
from pathlib import Path

import jupytext
import nbconvert
from nbclient import NotebookClient

from uavmaneuver.core.artifacts import write_text
from uavmaneuver.core.progress import log, log_to

log_to(snakemake.log[0])
source = snakemake.input.notebook
nb = jupytext.read(source)
for n, cell in enumerate(nb.cells):
    cell["id"] = f"cell-{n}"
os.environ["UAVMANEUVER_RESULTS"] = str(Path(snakemake.output.html).resolve().parents[1])  # results/<run>/
t0 = time.perf_counter()
NotebookClient(nb, timeout=snakemake.params.timeout_s, kernel_name="python3", record_timing=False,
               resources={"metadata": {"path": str(Path(source).parent)}}).execute()
body, _ = nbconvert.HTMLExporter().from_notebook_node(nb)
write_text(snakemake.output.html, body)
log.info("rendered %s in %.1f s", source, time.perf_counter() - t0)
