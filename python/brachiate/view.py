"""Offscreen rendering of scenes and animations (VTK; needs an X display or xvfb-run).

    from brachiate import view
    img = view.render(scene, animation, time=2.0, camera="follow")   # (height, width, 3) uint8
    view.render_mp4(scene, animation, "out/swing.mp4", fps=30)
"""

from __future__ import annotations

import os
import sys
import tempfile
from typing import Callable, Optional

import numpy as np

from . import _core

try:
    from . import _view
except ImportError as e:  # built without the view library
    _view = None
    _import_error = e

CAMERAS = ("frame", "follow", "side", "top", "perspective")


def _need_view():
    if _view is None:
        raise _core.Error(f"brachiate was built without its VTK view ({_import_error}); rebuild with the view library")
    if not os.environ.get("DISPLAY"):
        raise _core.Error("rendering needs an X display: run under xvfb-run -a (Debian's VTK is built for X only)")


def render(scene, animation=None, time: float = 0.0, width: int = 640, height: int = 360, camera: str = "frame",
           reach_edges: bool = False) -> np.ndarray:
    """One frame as a (height, width, 3) uint8 array."""
    _need_view()
    return _view.render(scene, animation, time, width, height, camera, reach_edges).array


def save_png(image: np.ndarray, path) -> None:
    _need_view()
    _view.save_png(np.ascontiguousarray(image, dtype=np.uint8), str(path))


def load_png(path) -> np.ndarray:
    _need_view()
    return _view.load_png(str(path))


def compare(a: np.ndarray, b: np.ndarray):
    """(error, global, worst_block, difference); error 0 is identical, below 0.01 visually identical."""
    _need_view()
    return _view.compare(np.ascontiguousarray(a, dtype=np.uint8), np.ascontiguousarray(b, dtype=np.uint8))


def _bar(label: str) -> Callable[[int, int], None]:
    def progress(done: int, total: int) -> None:
        if not sys.stderr.isatty() and done not in (total,) and done % max(1, total // 10):
            return
        width = 30
        filled = int(width * done / total)
        sys.stderr.write(f"\r{label} [{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
        if done == total:
            sys.stderr.write("\n")
        sys.stderr.flush()
    return progress


def render_mp4(scene, animation, path, fps: float = 30.0, width: int = 1280, height: int = 720,
               camera: str = "follow", progress: bool = True) -> None:
    """The whole animation as an H.264 MP4 (yuv420p), frames piped to ffmpeg."""
    _need_view()
    _view.render_mp4(scene, animation, str(path), fps, width, height, camera, _bar("rendering") if progress else None)


def render_pngs(scene, animation, folder, fps: float = 30.0, width: int = 1280, height: int = 720,
                camera: str = "follow", progress: bool = True) -> None:
    """The whole animation as frame_00000.png, frame_00001.png, ... in `folder`."""
    _need_view()
    _view.render_pngs(scene, animation, str(folder), fps, width, height, camera, _bar("rendering") if progress else None)


def _png_bytes(scene, animation=None, time=0.0) -> Optional[bytes]:
    if _view is None or not os.environ.get("DISPLAY"):
        return None
    with tempfile.TemporaryDirectory() as tmp:
        f = os.path.join(tmp, "x.png")
        _view.render(scene, animation, time, 480, 270, "frame" if animation is None else "follow", False).save_png(f)
        with open(f, "rb") as fh:
            return fh.read()


def _install_repr() -> None:
    """Scenes and animations show as images in Jupyter."""
    _core.Scene._repr_png_ = lambda self: _png_bytes(self)
    # An animation has no scene of its own; it shows with `view.render(scene, animation)`.


_install_repr()
