"""Transparency: the course's linear and Kay transparency, ordered compositing, refraction.

- :mod:`~shadekit.transparency.kay`: kt per fragment, constant or Kay's
  ``kt_min + (kt_max - kt_min)(1 - (1 - |Nz|)^m)``;
- :mod:`~shadekit.transparency.composite`: every fragment of each pixel composited
  back to front with ``I = (1 - kt) I1 + kt I2``, in depth order or the painter's
  order of triangle centres;
- :mod:`~shadekit.transparency.refraction`: a float64 ray-traced reference with
  Snell's law and total internal reflection;
- :mod:`~shadekit.transparency.vtk_translucent`: the same scenes drawn by VTK's
  translucency modes (depth peeling, order-independent blending, depth sorting,
  Kay's kt in a fragment shader).
"""

from shadekit.transparency.composite import (ORDERS, composite_layers, fragment_transmission, painter_keys,
                                             render_transparent)
from shadekit.transparency.kay import kay_transmission, material_transmission, view_normal_z

__all__ = ["ORDERS", "composite_layers", "fragment_transmission", "kay_transmission", "material_transmission",
           "painter_keys", "render_transparent", "trace_rays", "trace_refraction", "view_normal_z"]


def __getattr__(name):
    # The ray tracer needs shadekit.shadows (its BVH); imported on first use so that
    # compositing (what render() calls) does not depend on it.
    if name in ("trace_rays", "trace_refraction"):
        from shadekit.transparency import refraction

        return getattr(refraction, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
