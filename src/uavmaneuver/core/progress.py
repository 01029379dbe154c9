"""What a pipeline job tells its log: records, warnings and progress of long loops."""

import logging
import sys
import time

log = logging.getLogger("uavmaneuver")


def log_to(path):
    """Send this process's stderr, log records and warnings to the job's log file."""
    sys.stderr = open(path, "w", buffering=1)  # noqa: SIM115 (lives as long as the process)
    logging.basicConfig(stream=sys.stderr, level=logging.INFO, force=True,
                        format="%(asctime)s %(levelname)s %(message)s")
    logging.captureWarnings(True)


class Progress:
    """Logs slots done, throughput and ETA at most every `every_s` seconds."""

    def __init__(self, label, n_seeds=1, every_s=5.0):
        self.label, self.n_seeds, self.every_s = label, n_seeds, every_s
        self.start = self.last = time.perf_counter()

    def __call__(self, done, total):
        now = time.perf_counter()
        if now - self.last < self.every_s and done < total:
            return
        self.last = now
        elapsed = now - self.start
        rate = done * self.n_seeds / max(elapsed, 1e-9)
        eta = elapsed * (total - done) / max(done, 1)
        unit = "seed-slots" if self.n_seeds > 1 else "slots"
        log.info("%s: %d/%d slots (%.0f %s/s, ETA %.1f s)", self.label, done, total, rate, unit, eta)
