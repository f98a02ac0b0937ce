"""eXpressive B-Spline Curves (XBSC) in Python: scenes, geometry, renders, diffusion and
deformation on the project's Rust core, with numpy arrays in and out.

A short tour is in docs/PYTHON.md. ``fit`` turns pen samples into a stroke; ``animate`` will
join once the core has keyframed animation.
"""

from ._errors import DeformError, DiffuseError, FitError, RenderError, SceneError, XbscError
from ._xbsc import (
    Scene,
    Stroke,
    __version__,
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
    "XbscError",
    "SceneError",
    "RenderError",
    "DiffuseError",
    "DeformError",
    "FitError",
    "__version__",
]
