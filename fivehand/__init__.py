"""fivehand: design and analyse a parameterised anthropomorphic 5-finger, 25-DoF hand."""

from .errors import FivehandError, InvalidParameter, ModelError, RenderError, UnknownName

__version__ = "0.1.0"

__all__ = [
    "FivehandError",
    "InvalidParameter",
    "ModelError",
    "RenderError",
    "UnknownName",
]
