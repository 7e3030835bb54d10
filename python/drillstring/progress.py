"""A small text progress bar for long runs (stderr), without a tqdm dependency.

The core calls the progress callback about a hundred times per run with the completed fraction. On a
terminal the bar redraws in place (and only appears once a run has taken longer than ``delay``
seconds, so short runs stay silent); on a pipe or file it prints one line per 10 % when forced, since
carriage returns would litter logs.
"""

from __future__ import annotations

import sys
import time
from typing import IO, Callable, Optional, Tuple, Union

Progress = Union[bool, None, Callable[[float], Optional[bool]]]


class ProgressBar:
    """Callable ``bar(fraction) -> True``; pass it as ``progress=`` to ``simulate``."""

    def __init__(self, t_end: Optional[float] = None, *, stream: Optional[IO[str]] = None, force: bool = False,
                 enabled: Optional[bool] = None, label: str = "simulating", width: int = 30, delay: float = 0.5):
        """``enabled=None`` draws on a terminal only (``force=True`` everywhere); ``enabled=False`` never
        draws but still returns True, so passing the bar keeps a long run interruptible by Ctrl-C."""
        self.stream = stream if stream is not None else sys.stderr
        self.t_end = t_end
        self.label = label
        self.width = width
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = (force or self.tty) if enabled is None else bool(enabled)
        self.delay = 0.0 if force else delay
        self.start = time.perf_counter()
        self._last_draw = -1.0
        self._last_decile = -1
        self._drawn = False

    def __call__(self, fraction: float) -> bool:
        if not self.enabled:
            return True
        fraction = min(max(float(fraction), 0.0), 1.0)
        now = time.perf_counter()
        elapsed = now - self.start
        if self.tty:
            # Throttle redraws to 10 per second; always draw the end so the final line is complete.
            if (elapsed >= self.delay and now - self._last_draw >= 0.1) or (fraction >= 1.0 and self._drawn):
                self.stream.write("\r" + self._line(fraction, elapsed))
                self.stream.flush()
                self._last_draw = now
                self._drawn = True
        else:
            decile = int(fraction * 10 + 1e-9)
            if decile > self._last_decile:
                self.stream.write(self._line(fraction, elapsed) + "\n")
                self.stream.flush()
                self._last_decile = decile
        return True

    def _line(self, fraction: float, elapsed: float) -> str:
        filled = int(round(fraction * self.width))
        bar = "#" * filled + "." * (self.width - filled)
        sim = f" {fraction * self.t_end:7.1f}/{self.t_end:g} s" if self.t_end else ""
        if 0.0 < fraction < 1.0:
            eta = f"  eta {elapsed * (1.0 - fraction) / fraction:5.1f} s"
        else:
            eta = f"  {elapsed:5.1f} s wall"
        return f"{self.label} [{bar}] {fraction * 100:5.1f}%{sim}{eta}"

    def close(self) -> None:
        """End the bar's line on a terminal (call once after the run)."""
        if self.enabled and self.tty and self._drawn:
            self.stream.write("\n")
            self.stream.flush()


def progress_callback(progress: Progress, t_end: float) -> Tuple[Callable[[float], bool], Optional[ProgressBar]]:
    """``False``/``None``: silent; ``True``: a bar on stderr; a callable gets the completed fraction
    (returning ``False`` from it stops the run early).

    A callback is passed to the core even when silent: the interpreter only handles Ctrl-C while it runs
    Python code, so these ~100 calls per run are what keeps a long run interruptible.
    """
    if progress is None or progress is False:
        return (lambda f: True), None
    if progress is True:
        bar = ProgressBar(t_end, force=True)
        return bar, bar
    if callable(progress):
        return (lambda f: progress(f) is not False), None
    raise ValueError(f"progress: must be True, False or a callable, got {progress!r}")
