"""Colour models: conversions, interpolation, complements, the spectrum, the hexcones.

Everything here is a pure array function with colours on the last axis
(``shape (..., 3)``).  Hues are in degrees.  See ``docs/colors.md``.

Submodules: :mod:`~shadekit.colors.conversions` (CMY, YIQ, HSV, HLS),
:mod:`~shadekit.colors.interpolation` (``interpolate``, ``complement``),
:mod:`~shadekit.colors.spectrum` (spectral colours, V(lambda), dominant
wavelength, purity), :mod:`~shadekit.colors.hexcone` (hexcone geometry and
meshes) and :mod:`~shadekit.colors.plots` (figures; imported on demand, not
re-exported here).
"""

from .conversions import *  # noqa: F401,F403
from .conversions import __all__ as _conversions_all
from .hexcone import *  # noqa: F401,F403
from .hexcone import __all__ as _hexcone_all
from .interpolation import *  # noqa: F401,F403
from .interpolation import __all__ as _interpolation_all
from .spectrum import *  # noqa: F401,F403
from .spectrum import __all__ as _spectrum_all

__all__ = [*_conversions_all, *_interpolation_all, *_spectrum_all, *_hexcone_all]
