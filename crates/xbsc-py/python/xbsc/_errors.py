"""The exceptions of the xbsc package.

Every error the ``xbsc`` command-line program reports has a class here, and the same text.
"""

from typing import List, Tuple


class XbscError(Exception):
    """The base class of the errors xbsc raises about scenes, renders, diffusion and
    deformation. Wrong argument types and shapes raise ``TypeError`` and ``ValueError``."""


class SceneError(XbscError, ValueError):
    """A scene that is not valid: raised by ``Scene.load``, ``Scene.from_json`` and by every
    call given a scene whose edits broke it.

    ``errors`` lists every problem as ``(path, message)``, the path in JavaScript notation
    (``strokes[2].points[1].r[0]``, empty for the document as a whole). The text is the
    command-line program's: for ``Scene.load``, what ``xbsc validate FILE`` prints, one
    ``FILE: path: message`` a line.
    """

    errors: List[Tuple[str, str]]

    def __init__(self, message: str, errors: List[Tuple[str, str]]) -> None:
        super().__init__(message)
        self.errors = list(errors)


class RenderError(XbscError):
    """A render that cannot be made (a size too large or zero, a bad mode, a stroke whose
    geometry fails): the text of ``xbsc render``'s error after its ``xbsc render: FILE:``
    prefix."""


class DiffuseError(XbscError):
    """A diffusion problem that cannot be solved (no fixed pixel, a value that is not finite, a
    grid too large, a bad tolerance), with the solver's message."""


class DeformError(XbscError):
    """A deformation that cannot be made (an unknown stroke, every radius locked, a
    constraint out of range), with the text of ``xbsc deform``'s error after its
    ``xbsc deform:`` prefix."""


class FitError(XbscError):
    """Samples that could be read but not fitted into a valid stroke (samples at the very edge
    of the coordinate range, an internal failure of the least-squares solve), with the
    fitter's message. Bad samples raise ``SceneError``, bad options ``ValueError``."""


class AnimationError(XbscError):
    """A scene that cannot be computed at a time (a track whose overshooting easing takes a
    radius below 0 there, a deformation that fails at that factor), with the text of
    ``xbsc animate``'s error after its ``xbsc animate: frame K`` prefix: ``at T s: path:
    message``."""
