"""What the benchmarks ran on: recorded beside every result."""

from __future__ import annotations

import datetime
import os
import platform
import re
import subprocess
from pathlib import Path


def _first(path: str, pattern: str) -> str | None:
    try:
        m = re.search(pattern, Path(path).read_text(), re.MULTILINE)
    except OSError:
        return None
    return m.group(1).strip() if m else None


def _command(*cmd: str) -> str | None:
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return out.splitlines()[0].strip() if out else None


def machine_info(build: Path | None = None) -> dict:
    import numpy
    import scipy

    mem_kib = _first("/proc/meminfo", r"^MemTotal:\s+(\d+)")
    info = {
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "cpu_model": _first("/proc/cpuinfo", r"^model name\s*:\s*(.*)$"),
        "cpu_mhz": _first("/proc/cpuinfo", r"^cpu MHz\s*:\s*(.*)$"),
        "nproc": len(os.sched_getaffinity(0)),
        "memory_gib": round(int(mem_kib) / 2**20, 1) if mem_kib else None,
        "load_average_1_5_15": list(os.getloadavg()),
        "kernel": platform.release(),
        "os": _first("/etc/os-release", r'^PRETTY_NAME="?([^"\n]*)"?'),
        "compiler": _command("c++", "--version"),
        "cgal": _first("/usr/include/CGAL/version.h", r"^#define CGAL_VERSION (\S+)"),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "git_commit": _command("git", "rev-parse", "--short", "HEAD"),
        "git_dirty": bool(_command("git", "status", "--porcelain")),
    }
    if build is not None:
        info["build_type"] = _first(str(build / "CMakeCache.txt"), r"^CMAKE_BUILD_TYPE:\w+=(.*)$")
    return info
