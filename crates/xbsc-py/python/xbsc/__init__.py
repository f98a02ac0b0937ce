"""eXpressive B-Spline Curves (XBSC) in Python: scenes, geometry, renders, diffusion and
deformation on the project's Rust core, with numpy arrays in and out.

A short tour is in docs/PYTHON.md. ``fit`` turns pen samples into a stroke; ``animate``
plays a scene's keyframed animation (format version 2), ``Scene.at(t)`` gives the scene at a
time.
"""

from ._errors import (
    AnimationError,
    DeformError,
    DiffuseError,
    FitError,
    RenderError,
    SceneError,
    XbscError,
)
from ._xbsc import (
    AnimationFrames,
    Scene,
    Stroke,
    __version__,
    animate,
    deform,
    diffuse,
    fit,
    geometry,
    render,
    render_diffusion_curves,
    validate,
)

__all__ = [
    "Scene",
    "Stroke",
    "validate",
    "geometry",
    "render",
    "render_diffusion_curves",
    "diffuse",
    "deform",
    "fit",
    "animate",
    "AnimationFrames",
    "XbscError",
    "SceneError",
    "RenderError",
    "DiffuseError",
    "DeformError",
    "FitError",
    "AnimationError",
    "__version__",
]
