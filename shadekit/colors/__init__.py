"""Colour models: conversions, interpolation, complements and the spectrum."""
from .conversions import *  # noqa: F401,F403
from .conversions import __all__ as _conversions_all
from .interpolation import *  # noqa: F401,F403
from .interpolation import __all__ as _interpolation_all

__all__ = [*_conversions_all, *_interpolation_all]
