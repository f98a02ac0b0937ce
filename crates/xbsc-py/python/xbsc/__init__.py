"""eXpressive B-Spline Curves (XBSC) in Python: scenes, geometry, renders, diffusion and
deformation on the project's Rust core, with numpy arrays in and out.

A short tour is in docs/PYTHON.md. ``fit`` (pen samples to a stroke) and ``animate`` will join
once the core has the freehand fitter and the animation; they are not here yet.
"""

from ._errors import DeformError, DiffuseError, RenderError, SceneError, XbscError
from ._xbsc import (
    Scene,
    Stroke,
    __version__,
    deform,
    diffuse,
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
    "XbscError",
    "SceneError",
    "RenderError",
    "DiffuseError",
    "DeformError",
    "__version__",
]
