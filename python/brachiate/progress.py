"""Progress on stderr for the command line: a bar for counted work, elapsed time for the rest.

Shown only when stderr is a terminal (or ``BRACHIATE_PROGRESS=1``), so pipelines and log files
get the one-line summaries and errors alone.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from types import TracebackType
from typing import Optional, TextIO, Type


def enabled(stream: Optional[TextIO] = None) -> bool:
    """True when progress should be drawn: a terminal, or ``BRACHIATE_PROGRESS`` set to 1."""
    forced = os.environ.get("BRACHIATE_PROGRESS")
    if forced is not None:
        return forced not in ("", "0", "no", "false")
    stream = stream or sys.stderr
    return hasattr(stream, "isatty") and stream.isatty()


class Bar:
    """``bar(done, total)`` draws ``label [#####.....] done/total``; ends the line at total."""

    def __init__(self, label: str, stream: Optional[TextIO] = None, width: int = 30) -> None:
        self.label = label
        self.stream = stream or sys.stderr
        self.width = width
        self.on = enabled(self.stream)

    def __call__(self, done: int, total: int) -> None:
        if not self.on or total <= 0:
            return
        filled = int(self.width * min(done, total) / total)
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {done}/{total}")
        if done >= total:
            self.stream.write("\n")
        self.stream.flush()


class Busy:
    """A context that shows ``label ... 1.2 s`` while uncounted work runs (the C++ releases the GIL).

    Nothing is drawn for work shorter than ``delay`` seconds, so quick commands stay quiet.
    """

    def __init__(self, label: str, stream: Optional[TextIO] = None, delay: float = 0.5) -> None:
        self.label = label
        self.stream = stream or sys.stderr
        self.delay = delay
        self.on = enabled(self.stream)
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self._drawn = False

    def _run(self) -> None:
        t0 = time.perf_counter()
        if self._stop.wait(self.delay):
            return
        spinner = "|/-\\"
        i = 0
        while not self._stop.is_set():
            self.stream.write(f"\r{self.label} {spinner[i % 4]} {time.perf_counter() - t0:.1f} s")
            self.stream.flush()
            self._drawn = True
            i += 1
            self._stop.wait(0.1)

    def __enter__(self) -> "Busy":
        if self.on:
            self._thread = threading.Thread(target=self._run, daemon=True)
            self._thread.start()
        return self

    def __exit__(self, exc_type: Optional[Type[BaseException]], exc: Optional[BaseException],
                 tb: Optional[TracebackType]) -> None:
        if self._thread is not None:
            self._stop.set()
            self._thread.join()
            if self._drawn:  # clear the line so the summary or the error starts clean
                self.stream.write("\r\033[K")
                self.stream.flush()

