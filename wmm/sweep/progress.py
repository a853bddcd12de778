"""A tiny progress bar on stderr for long sweeps: :class:`Progress`.

No dependency: one line, redrawn with a carriage return at most ten times a
second, with the count, the rate and the time left. It draws only when asked to,
or (``enabled=None``) when stderr is a terminal and the sweep is long enough.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

#: Below this many tasks, an automatic bar stays silent.
MIN_TASKS = 8
_WIDTH = 30


class Progress:
    """Counts finished tasks and draws a bar.

    Args:
        total: number of tasks.
        enabled: True to draw, False to stay silent, None to draw only on a
            terminal and for at least :data:`MIN_TASKS` tasks.
        label: the text before the bar.
        stream: where to draw (stderr if None).
        interval: smallest time between redraws [s].
    """

    def __init__(
        self,
        total: int,
        *,
        enabled: bool | None = None,
        label: str = "sweep",
        stream: TextIO | None = None,
        interval: float = 0.1,
    ) -> None:
        self.total = max(0, int(total))
        self.stream = stream if stream is not None else sys.stderr
        if enabled is None:
            enabled = self.total >= MIN_TASKS and bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = bool(enabled)
        self.label = label
        self.interval = interval
        self.done = 0
        self._start = time.monotonic()
        self._drawn = -float("inf")

    def update(self, count: int = 1) -> None:
        """Count ``count`` more finished tasks, and redraw if it is time."""
        self.done += count
        now = time.monotonic()
        if self.enabled and (now - self._drawn >= self.interval or self.done >= self.total):
            self._drawn = now
            self._draw(now)

    def close(self) -> None:
        """End the bar's line."""
        if self.enabled:
            self._draw(time.monotonic())
            self.stream.write("\n")
            self.stream.flush()

    def _draw(self, now: float) -> None:
        elapsed = max(now - self._start, 1e-9)
        fraction = self.done / self.total if self.total else 1.0
        filled = int(round(_WIDTH * min(fraction, 1.0)))
        rate = self.done / elapsed
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        eta = f"{left:5.0f} s left" if left != float("inf") else "  ... left"
        bar = "#" * filled + "." * (_WIDTH - filled)
        self.stream.write(f"\r{self.label} [{bar}] {self.done}/{self.total} {rate:6.1f}/s {eta}")
        self.stream.flush()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
