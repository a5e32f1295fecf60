"""Writes python/brachiate/_core.pyi and _view.pyi from the built extensions.

    PYTHONPATH=build/release/python .venv/bin/python python/generate_stubs.py [--check] [--out DIR]

pybind11-stubgen reads the signatures; the fixes below make them what mypy should see: str paths
accepted where the C++ takes a filesystem path, ``X | None`` for defaults of None, numpy's
``NDArray`` for arrays, and the exception classes (made with the C API) declared in place.
``--check`` compares with the committed stubs instead of writing (exit 1 and a diff if stale).
"""

from __future__ import annotations

import argparse
import difflib
import os
import re
import subprocess
import sys
import tempfile
from typing import Dict

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.join(HERE, "brachiate")
MODULES = ("_core", "_view")

EXCEPTIONS = '''class Error(Exception):
    """Base of brachiate's errors."""
class SceneError(Error, ValueError):
    """A scene file or value that breaks the format's rules; the message names the place."""
class IoError(Error, OSError):
    """A file that cannot be read or written."""
class InvalidArgument(Error, ValueError):
    """An argument out of its range."""
'''


def fix(name: str, text: str) -> str:
    text = re.sub(r"^from brachiate import (Error|SceneError|IoError|InvalidArgument)\n", "", text, flags=re.M)
    text = re.sub(r"numpy\.ndarray\[(numpy\.\w+)\]", r"numpy.typing.NDArray[\1]", text)
    text = re.sub(r"(\w+): os\.PathLike\b", r"\1: str | os.PathLike[str]", text)
    # A default of None on a non-optional type: a pointer or std::function that may be null.
    text = re.sub(r"(\w+): ((?:[\w.]+|typing\.Callable\[\[[^]]*\], [\w.]+\]))( = None)",
                  lambda m: m.group(0) if m.group(2) in ("typing.Any",) else f"{m.group(1)}: {m.group(2)} | None{m.group(3)}",
                  text)
    # pybind11's py::self == py::self: comparable with anything (False for another type), unhashable.
    text = re.sub(r"def __eq__\(self, arg0: [\w.]+\) -> bool:", "def __eq__(self, other: object) -> bool:", text)
    text = re.sub(r"__hash__: typing\.ClassVar\[None\](?: \| None)? = None",
                  "__hash__: typing.ClassVar[None]  # type: ignore[assignment]", text)
    if "numpy.typing" in text:
        text = text.replace("import numpy\n", "import numpy\nimport numpy.typing\n", 1)
    if name == "_core":
        marker = "__all__: list[str]"
        i = text.index(marker)
        j = text.index("\n", i) + 1
        text = text[:j] + EXCEPTIONS + text[j:]
    return text


def generate() -> Dict[str, str]:
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, "-m", "pybind11_stubgen", *(f"brachiate.{m}" for m in MODULES),
                        "--exit-code", "-o", tmp], check=True)
        out = {}
        for m in MODULES:
            with open(os.path.join(tmp, "brachiate", f"{m}.pyi")) as fh:
                out[m] = fix(m, fh.read())
        return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="compare with the committed stubs, write nothing")
    ap.add_argument("--out", default=PACKAGE, help="folder to write the .pyi files to")
    args = ap.parse_args()
    stubs = generate()
    stale = 0
    for m, text in stubs.items():
        path = os.path.join(PACKAGE if args.check else args.out, f"{m}.pyi")
        if args.check:
            old = open(path).read() if os.path.exists(path) else ""
            if old != text:
                stale += 1
                sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), text.splitlines(True), path, "generated"))
        else:
            with open(path, "w") as fh:
                fh.write(text)
            print(f"wrote {path}")
    if stale:
        print(f"{stale} stub(s) out of date: run python/generate_stubs.py with the new build", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    raise SystemExit(main())
