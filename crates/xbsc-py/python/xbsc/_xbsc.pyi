"""Type stubs of the compiled part of xbsc (re-exported by the package)."""

import os
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, "os.PathLike[str]"]

class Stroke:
    """One stroke: a B-spline skeleton whose control points carry two radii and two colours
    each. The arrays may be edited in place or replaced (copied as float64)."""

    id: str
    degree: int
    parent: Optional[str]
    hidden: bool
    """Kept in the file but not drawn by any render."""
    locked: bool
    """Locked in the editor against canvas edits; no effect on geometry or renders."""
    color_mode: str
    """"linear" or "radial"."""
    outline_mode: str
    """"exact" or "offset"."""

    def __init__(
        self,
        id: str,
        points: npt.ArrayLike,
        radii: npt.ArrayLike,
        colors: npt.ArrayLike,
        degree: int = 3,
        parent: Optional[str] = None,
        outer: Optional[npt.ArrayLike] = None,
    ) -> None: ...
    @property
    def points(self) -> npt.NDArray[np.float64]:
        """(N, 2) control point positions, canvas pixels."""
    @points.setter
    def points(self, value: npt.ArrayLike) -> None: ...
    @property
    def radii(self) -> npt.NDArray[np.float64]:
        """(N, 2) radii, side 1 then side 2."""
    @radii.setter
    def radii(self, value: npt.ArrayLike) -> None: ...
    @property
    def colors(self) -> npt.NDArray[np.float64]:
        """(N, 2, 4) inner RGBA colours, channels 0..1."""
    @colors.setter
    def colors(self, value: npt.ArrayLike) -> None: ...
    @property
    def outer(self) -> npt.NDArray[np.float64]:
        """(N, 2, 4) outer RGBA colours, NaN where a side has none."""
    @outer.setter
    def outer(self, value: npt.ArrayLike) -> None: ...
    @property
    def caps(self) -> Dict[str, Dict[str, Any]]:
        """The caps as the scene format writes them (a copy)."""

class Scene:
    """A canvas and its strokes, in drawing order."""

    width: float
    height: float
    background: str
    """#rrggbb or #rrggbbaa."""
    diffusion: str
    """"strokes" or "canvas"."""

    def __init__(
        self,
        width: float,
        height: float,
        strokes: Optional[Iterable[Stroke]] = None,
        background: str = "#ffffff",
        diffusion: str = "strokes",
    ) -> None: ...
    @staticmethod
    def load(path: _Path) -> "Scene":
        """Reads and checks a scene file; SceneError with every problem, OSError when the file
        cannot be read."""
    @staticmethod
    def from_json(text: str) -> "Scene":
        """Reads and checks a scene from its JSON text; SceneError with every problem."""
    def to_json(self) -> str:
        """The scene file's JSON text."""
    def save(self, path: _Path) -> None:
        """Writes the scene file atomically."""
    @property
    def strokes(self) -> List[Stroke]:
        """The strokes (the list itself: edit it in place)."""
    @strokes.setter
    def strokes(self, value: Iterable[Stroke]) -> None: ...
    @property
    def frame_times(self) -> List[float]:
        """The times of the animation's frames (empty without an animation)."""
    def at(self, time: float) -> "Scene":
        """The scene at `time` seconds, without its animation. Raises AnimationError."""
    def stroke(self, id: str) -> Optional[Stroke]:
        """The stroke with this id, or None."""

def validate(text_or_path: Union[Scene, str, "os.PathLike[str]"]) -> List[Tuple[str, str]]:
    """The scene's errors as (path, message), empty when valid. A str starting with "{" is
    JSON text, any other str a path."""

def geometry(
    scene: Scene, samples: Optional[int] = None, tolerance: Optional[float] = None
) -> List[Dict[str, Any]]:
    """Per stroke: id, degree, knots (K,), t (M,), skeleton/left/right (M, 2), outline (P, 2),
    mesh_triangles (T, 3, 2), area {"mesh", "region"}: the numbers of `xbsc geometry`."""

def render(
    scene: Scene,
    mode: str = "diffuse",
    width: Optional[int] = None,
    scale: Optional[float] = None,
) -> npt.NDArray[np.uint8]:
    """(H, W, 4) RGBA pixels, those of `xbsc render`'s PNG. Releases the GIL."""

def render_diffusion_curves(
    xml_or_path: Union[str, "os.PathLike[str]"],
    width: Optional[int] = None,
    scale: Optional[float] = None,
) -> npt.NDArray[np.uint8]:
    """A diffusion-curve XML file (Orzan et al. 2008), diffused: (H, W, 4) uint8, the pixels
    of `xbsc render FILE.xml`. A str starting with "<" is XML text. Releases the GIL."""

def diffuse(
    constraints: npt.ArrayLike,
    mask: Optional[npt.ArrayLike] = None,
    tolerance: Optional[float] = None,
) -> Tuple[npt.NDArray[np.float32], Dict[str, Any]]:
    """Solves the Laplace equation: a uint8 (H, W, 4) image (alpha 255 fixed), or float
    (H, W, C) values with an (H, W) bool mask. Returns (solution, stats). Releases the GIL."""

def deform(
    scene: Scene,
    strokes: Union[None, str, Sequence[str]] = None,
    squash: Optional[float] = None,
    stretch: Optional[float] = None,
    axis: Union[str, float] = "y",
    pivot: Optional[Tuple[float, float]] = None,
    method: str = "exact",
    lock: Iterable[Tuple[str, int, int]] = (),
    fix: Iterable[Tuple[str, int]] = (),
    iterations: Optional[int] = None,
    rate: Optional[float] = None,
    seed: Optional[int] = None,
    area: str = "region",
    tolerance: Optional[float] = None,
) -> Tuple[Scene, List[Dict[str, Any]]]:
    """Squash or stretch with each stroke's area kept; returns (new_scene, stats), stats with
    the keys of `xbsc deform --stats`. Releases the GIL."""

def fit(
    samples: npt.ArrayLike,
    tolerance: Optional[float] = None,
    degree: Optional[int] = None,
    width: Optional[Tuple[float, float]] = None,
    gamma: Optional[float] = None,
    pressure: Optional[str] = None,
    taper: Optional[float] = None,
    color: Union[None, str, Tuple[str, str]] = None,
    id: Optional[str] = None,
) -> Stroke:
    """Fits an (N, 2..6) array of x, y, pressure, tiltX, tiltY, time (NaN: not given) into one
    stroke, as `xbsc fit` does; pressure is "pen", "speed" or "none" (None: "pen" when every
    sample has a pressure, else "speed"). Releases the GIL."""
    ...

class AnimationFrames:
    """The frames of `animate`: an iterator of (time, (H, W, 4) uint8 image)."""
    def __iter__(self) -> "AnimationFrames": ...
    def __next__(self) -> Tuple[float, npt.NDArray[np.uint8]]: ...
    def __len__(self) -> int: ...

def animate(
    scene: Scene,
    times: Optional[Sequence[float]] = None,
    mode: str = "flat",
    width: Optional[int] = None,
    scale: Optional[float] = None,
) -> AnimationFrames:
    """The frames of the scene's animation at `times` (default: every frame), each the pixels
    of `xbsc animate`'s PNG frame at that time. Releases the GIL for each frame."""
