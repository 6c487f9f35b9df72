"""Progress of a long solver loop on stderr: only on a terminal, only after a few seconds.

The solver loops call ``tick(k)`` every ``tick.every`` steps (``if k % tick.every == 0``: one integer
operation per step). Off a terminal (Snakemake logs, pipes, notebooks) or with ``RAILTRACK_PROGRESS=0``,
``every`` is so large that only step 0 calls it, and nothing is written.
"""

from __future__ import annotations

import os
import sys
import time

NEVER = sys.maxsize
DELAY = 2.0  # s before the first line: short runs stay silent
INTERVAL = 0.5  # s between updates


class Progress:
    """``label: 42 % (step 4200 of 10000), 3 s, about 4 s left`` on one line of ``stream``."""

    def __init__(self, total: int, label: str, stream=None, delay: float | None = None, interval: float | None = None):
        self.stream = sys.stderr if stream is None else stream
        self.total, self.label = int(total), label
        self.delay = DELAY if delay is None else delay
        self.interval = INTERVAL if interval is None else interval
        self.t0 = self.last = time.monotonic()
        self.shown = False
        self.every = max(1, self.total // 500) if self.total > 0 and self._wanted() else NEVER

    def _wanted(self) -> bool:
        if os.environ.get("RAILTRACK_PROGRESS", "1").strip().lower() in ("0", "no", "false", "off"):
            return False
        try:
            return self.stream.isatty()
        except (AttributeError, ValueError):  # no isatty, or a closed stream
            return False

    def __call__(self, done) -> None:
        if self.every == NEVER:
            return
        now = time.monotonic()
        elapsed = now - self.t0
        if elapsed < self.delay or now - self.last < self.interval:
            return
        self.last = now
        frac = min(max(float(done) / self.total, 0.0), 1.0)
        left = f", about {elapsed * (1.0 - frac) / frac:.0f} s left" if frac > 0 else ""
        self.stream.write(
            f"\r{self.label}: {100 * frac:3.0f} % (step {int(done)} of {self.total}), {elapsed:.0f} s{left}  "
        )
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        """End the progress line (only if one was written)."""
        if self.shown:
            self.stream.write(f"\r{self.label}: done in {time.monotonic() - self.t0:.1f} s" + " " * 30 + "\n")
            self.stream.flush()
            self.shown = False
