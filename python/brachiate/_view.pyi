"""
brachiate view: offscreen VTK rendering of scenes and animations
"""
from __future__ import annotations
import brachiate._core
import numpy
import numpy.typing
import os
import typing
__all__: list[str] = ['Image', 'compare', 'image_array', 'load_png', 'render', 'render_mp4', 'render_pngs', 'save_png']
class Image:
    def save_png(self, path: str | os.PathLike[str]) -> None:
        ...
    @property
    def array(self) -> numpy.typing.NDArray[numpy.uint8]:
        ...
    @property
    def height(self) -> int:
        ...
    @property
    def width(self) -> int:
        ...
def compare(a: numpy.typing.NDArray[numpy.uint8], b: numpy.typing.NDArray[numpy.uint8]) -> tuple:
    """
    (error, global, worst_block, difference image); error < 0.01 is visually identical
    """
def image_array(arg0: Image) -> numpy.typing.NDArray[numpy.uint8]:
    ...
def load_png(path: str | os.PathLike[str]) -> numpy.typing.NDArray[numpy.uint8]:
    ...
def render(scene: brachiate._core.Scene, animation: brachiate._core.Animation | None = None, time: float = 0.0, width: int = 640, height: int = 360, camera: str = 'frame', reach_edges: bool = False) -> Image:
    ...
def render_mp4(scene: brachiate._core.Scene, animation: brachiate._core.Animation, path: str | os.PathLike[str], fps: float = 30.0, width: int = 1280, height: int = 720, camera: str = 'follow', progress: typing.Callable[[int, int], None] | None = None) -> None:
    ...
def render_pngs(scene: brachiate._core.Scene, animation: brachiate._core.Animation, folder: str | os.PathLike[str], fps: float = 30.0, width: int = 1280, height: int = 720, camera: str = 'follow', progress: typing.Callable[[int, int], None] | None = None) -> None:
    ...
def save_png(image: numpy.typing.NDArray[numpy.uint8], path: str | os.PathLike[str]) -> None:
    ...
