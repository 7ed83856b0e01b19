"""Live progress of the runs of a batch on a terminal: one line per running scenario.

Each line gives the simulated time of the duration, the real-time factor and the time left
(tqdm draws them). Nothing is drawn when the stream is not a terminal (CI logs keep only the
batch's own lines). Runs in worker processes report through a queue that a thread of the batch
process drains.
"""
from __future__ import annotations

import queue
import threading
import time
from typing import Any, Callable

ProgressCallback = Callable[[float, float], None]   # (simulated time s, duration s)


class ProgressLines:
    """tqdm lines keyed by run index; a no-op when disabled."""

    def __init__(self, stream, enabled: bool | None = None) -> None:
        self.stream = stream
        self.enabled = _is_terminal(stream) if enabled is None else enabled
        self._bars: dict[int, Any] = {}
        self._started: dict[int, float] = {}
        self._free: list[int] = []
        self._lock = threading.Lock()

    def update(self, index: int, name: str, sim_s: float, duration_s: float,
               wall_s: float | None = None) -> None:
        """Run index (named name) has simulated sim_s of duration_s; wall_s: its wall time so
        far (None: measured here since its first update)."""
        if not self.enabled:
            return
        with self._lock:
            bar = self._bars.get(index)
            if bar is None:
                from tqdm import tqdm

                position = self._free.pop(0) if self._free else len(self._bars)
                bar = tqdm(total=round(duration_s, 2), desc=name, file=self.stream, leave=False,
                           position=position, dynamic_ncols=True,
                           bar_format="{desc}: {n:.1f}/{total:.1f} s simulated {bar:20}{postfix}")
                bar.position_slot = position
                self._bars[index] = bar
                self._started[index] = time.perf_counter()
            if wall_s is None:
                wall_s = time.perf_counter() - self._started[index]
            rtf = sim_s / wall_s if wall_s > 0 else 0.0
            left_s = (duration_s - sim_s) / rtf if rtf > 0 else float("inf")
            bar.n = round(min(sim_s, duration_s), 2)
            bar.set_postfix_str(f"{rtf:.2f}x real time, {_fmt_left(left_s)} left", refresh=False)
            bar.refresh()

    def finish(self, index: int) -> None:
        """Remove the line of run index (its result line is printed by the batch)."""
        with self._lock:
            bar = self._bars.pop(index, None)
            if bar is not None:
                self._free.append(bar.position_slot)
                bar.close()

    def print(self, message: str) -> None:
        """A line of the batch's own, above the live lines (as a plain print without them)."""
        if self.enabled:
            from tqdm import tqdm

            with self._lock:
                tqdm.write(message, file=self.stream)
        else:
            print(message, file=self.stream, flush=True)

    def close(self) -> None:
        for index in list(self._bars):
            self.finish(index)

    def callback(self, index: int, name: str) -> ProgressCallback | None:
        """The runner's on_progress for run index in this process (None when disabled)."""
        if not self.enabled:
            return None
        return lambda sim_s, duration_s: self.update(index, name, sim_s, duration_s)


class QueueDrain:
    """A thread moving (index, name, sim_s, duration_s, wall_s) reports from a queue to lines."""

    def __init__(self, reports: Any, lines: ProgressLines) -> None:
        self.reports, self.lines = reports, lines
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    def __enter__(self) -> "QueueDrain":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)

    def _loop(self) -> None:
        while not self._stop.is_set():
            try:
                report = self.reports.get(timeout=0.2)
            except queue.Empty:
                continue
            except (EOFError, OSError):   # the manager went away with the pool
                return
            self.lines.update(*report)


def queue_callback(reports: Any, index: int, name: str) -> ProgressCallback:
    """The runner's on_progress in a worker process: its reports go to the batch's queue."""
    t0 = time.perf_counter()

    def report(sim_s: float, duration_s: float) -> None:
        try:
            reports.put_nowait((index, name, sim_s, duration_s, time.perf_counter() - t0))
        except Exception:   # progress must never break a run
            pass
    return report


def _is_terminal(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def _fmt_left(seconds: float) -> str:
    if seconds == float("inf"):
        return "?"
    seconds = int(round(seconds))
    return f"{seconds // 60}:{seconds % 60:02d}" if seconds >= 60 else f"{seconds} s"
