"""Logging for workflow scripts: timestamps, counts, timings and progress of long loops."""

from __future__ import annotations

import logging
import sys
import time
from pathlib import Path

_FORMAT = "%(asctime)s %(levelname)s %(name)s: %(message)s"


def setup_logging(log_path: str | Path | None = None, level: int = logging.INFO) -> logging.Logger:
    """Send the ``landsafe`` logger to ``log_path`` (a rule's ``log:`` file) and to stderr."""
    logger = logging.getLogger("landsafe")
    logger.setLevel(level)
    for handler in list(logger.handlers):
        logger.removeHandler(handler)
        handler.close()
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if log_path is not None:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path, mode="w"))
    for handler in handlers:
        handler.setFormatter(logging.Formatter(_FORMAT))
        logger.addHandler(handler)
    logging.captureWarnings(True)
    logging.getLogger("py.warnings").handlers = handlers
    return logger


class Progress:
    """Logs done/total, rate and ETA of a loop at most every ``every_s`` seconds (and at the end)."""

    def __init__(self, total: int, logger: logging.Logger, label: str = "items", every_s: float = 30.0):
        self.total, self.logger, self.label, self.every_s = total, logger, label, every_s
        self.done = 0
        self._start = self._last = time.perf_counter()

    def update(self, n: int = 1) -> None:
        self.done += n
        now = time.perf_counter()
        if now - self._last >= self.every_s or self.done >= self.total:
            self._last = now
            elapsed = now - self._start
            rate = self.done / elapsed if elapsed > 0 else float("inf")
            eta = (self.total - self.done) / rate if rate > 0 else float("inf")
            self.logger.info("%s: %d/%d done, %.2f/s, ETA %.0f s", self.label, self.done, self.total, rate, eta)
