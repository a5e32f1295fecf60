"""Offscreen rendering of scenes and animations (VTK; needs an X display or xvfb-run).

Usage::

    from brachiate import view
    img = view.render(scene, animation, time=2.0, camera="follow")   # (height, width, 3) uint8
    view.render_mp4(scene, animation, "out/swing.mp4", fps=30)
"""

from __future__ import annotations

import os
import tempfile
from typing import Callable, Optional

import numpy as np

from . import _core
from .progress import Bar

try:
    from . import _view
except ImportError as e:  # built without the view library, or VTK's libraries are missing
    _view = None  # type: ignore[assignment]
    _import_error = "BRACHIATE_BUILD_VIEW was OFF" if "cannot import name" in str(e) else str(e)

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
    # Drawn on a terminal only (or with BRACHIATE_PROGRESS=1), like the command line's other bars.
    return Bar(label)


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
        camera = "frame" if animation is None else "follow"
        _view.render(scene, animation, time, 480, 270, camera, False).save_png(f)
        with open(f, "rb") as fh:
            return fh.read()


def _holds_of(animation) -> "_core.Scene":
    """A scene of the holds an animation visits, read off its locked hands (an Animation keeps no scene)."""
    names = _core.JOINT_NAMES
    hand = {"left": names.index("LeftHand"), "right": names.index("RightHand")}
    pos, ids = [], []
    for rec in animation.swings:
        locked = "right" if rec.swing.leading == "left" else "left"
        f = min(int(np.ceil(rec.start_time * animation.fps - 1e-9)), animation.frame_count - 1)
        pos.append(animation.positions[f, hand[locked]])
        ids.append(rec.swing.from_hold)
    last = animation.swings[-1]
    if last.diagnostics.reached:
        pos.append(animation.positions[-1, hand[last.swing.leading]])
        ids.append(last.swing.to_hold)
    return _core.Scene.from_arrays(np.array(pos), start=ids[0], goal=ids[-1], ids=np.array(ids, dtype=np.int64),
                                   gibbon=animation.rig.params)


def _animation_png(animation) -> Optional[bytes]:
    if not animation.swings or len(animation.swings) < 1:
        return None
    try:
        scene = _holds_of(animation)
    except _core.Error:
        return None
    return _png_bytes(scene, animation, 0.5 * animation.end_time)


def _install_repr() -> None:
    """Scenes and animations show as images in Jupyter (an animation at its middle, followed)."""
    setattr(_core.Scene, "_repr_png_", lambda self: _png_bytes(self))
    setattr(_core.Animation, "_repr_png_", _animation_png)


_install_repr()
