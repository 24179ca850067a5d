"""Wall-clock timers by name (neighbour search, halo exchange, each physics term, I/O)."""
import time
from contextlib import contextmanager


class Timers:
    """``seconds`` of a name includes the timers opened inside it (the flow's step includes the
    neighbour search, the halo exchanges and the interface terms it calls); ``own_seconds``
    excludes them, so the own seconds of all names add up to the time spent in any of them."""

    def __init__(self):
        self.total = {}
        self.own = {}
        self.calls = {}
        self._inner = []          # per open timer: seconds spent in timers opened inside it

    @contextmanager
    def __call__(self, name):
        t0 = time.perf_counter()
        self._inner.append(0.0)
        try:
            yield
        finally:
            seconds = time.perf_counter() - t0
            inner = self._inner.pop()
            if self._inner:
                self._inner[-1] += seconds
            self.add(name, seconds, seconds - inner)

    def add(self, name, seconds, own=None):
        self.total[name] = self.total.get(name, 0.0) + seconds
        self.own[name] = self.own.get(name, 0.0) + (seconds if own is None else own)
        self.calls[name] = self.calls.get(name, 0) + 1

    def as_dict(self):
        return {k: {"seconds": round(v, 6), "own_seconds": round(self.own[k], 6),
                    "calls": self.calls[k]} for k, v in self.total.items()}


def read_steal():
    """(steal, total) jiffies of all CPUs from /proc/stat, or None where there is none."""
    try:
        with open("/proc/stat") as f:
            parts = f.readline().split()
        vals = [int(v) for v in parts[1:]]
        return vals[7] if len(vals) > 7 else 0, sum(vals)
    except OSError:
        return None


def steal_percent(before, after):
    """Share of CPU time the hypervisor stole between two :func:`read_steal` readings."""
    if before is None or after is None or after[1] == before[1]:
        return float("nan")
    return 100.0 * (after[0] - before[0]) / (after[1] - before[1])
