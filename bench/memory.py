"""Resident memory of this process, in MiB (Linux).

The peak is /proc/self/status VmHWM, the high-water mark of this process image. getrusage's
ru_maxrss would do on a process started from a shell, but Linux carries the parent's resident size
at fork into a child's ru_maxrss across exec, so under run_benchmarks.py it reads the driver's
memory whenever the child needs less.
"""

from __future__ import annotations

import resource


def _status_mib(field: str) -> float | None:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    return None


def peak_rss_mib() -> float:
    """The most this process has held resident since it started."""
    hwm = _status_mib("VmHWM")
    return hwm if hwm is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def ru_maxrss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def rss_mib() -> float:
    """Resident memory now."""
    value = _status_mib("VmRSS")
    return value if value is not None else float("nan")
