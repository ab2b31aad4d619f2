"""The accuracy budget: how far each shading model is expected to be from the exact picture.

Estimated from the scene alone, before anything is rasterized, on a sample of the
surface's faces that face the camera (every face when there are few). Per face, with
the course's model evaluated by the shading kernels:

- ``c_i``: the colour at the three vertices with their vertex normals (what Gouraud
  interpolates);
- ``c_f``: the flat colour, at the centroid with the face normal (what flat paints);
- ``c_p``: the Phong colour at the centroid, with the interpolated (renormalised)
  normal: the best available stand-in for the exact colour there.

A face larger than a few pixels is judged directly: the Phong colour at the centroids
of equal sub-triangles about three pixels apart on screen (the midpoint rule) against
flat's constant and Gouraud's interpolation there, averaged (a highlight inside one large face, which the corners and the centroid
miss, is seen). For a smaller face, the exact colour is modelled as the quadratic
through the three vertex colours whose value at the centroid is ``c_p``: ``e(λ) = Σ λ_i c_i + k B(λ)``
with the bubble ``B = λ1 λ2 + λ2 λ3 + λ3 λ1`` and ``k = 3 (c_p - mean c_i)``. Averaging
the squared error of each model over the triangle (moments of the barycentrics:
``E[λ_i^2] = 1/6``, ``E[λ_i λ_j] = 1/12``, ``E[λ_i B] = 1/12``, ``E[B^2] = 1/15``):

- Gouraud (``Σ λ_i c_i``): ``E[e^2] = k^2 / 15``;
- flat (``c_f``), with ``d_i = c_i - c_f``:
  ``E[e^2] = (Σ d_i^2 + (Σ d_i)^2) / 12 + k Σ d_i / 6 + k^2 / 15``.

Faces are weighted by their area on screen in pixels, channels averaged, and the
estimate is ``255 sqrt(weighted mean)``: RMS over the surface's pixels and channels in
8-bit grey levels, what ``shadekit bench accuracy`` measures. When the faces are
sampled, the mean square is raised by twice its standard error (the sample's spread),
so that a mesh whose error lies in a few faces (a small highlight) is not judged by
a lucky sample. Times ``1 - kt`` for a
transparent surface, whose own colour enters the composite with that weight
(``1 - min(kt_min, kt_max)`` for Kay's, its largest). Phong is not estimated
(nothing in the scene is more accurate to compare it with); it is the fallback when
neither cheaper model is expected to meet the tolerance.

Costs, to pick the cheapest model that meets: local-model evaluations, the course's
count (flat lights the visible faces, Gouraud the visible vertices, Phong the covered
pixels: sums of the sampled faces' screen areas, scaled to the whole surface), plus
:data:`INTERPOLATION_COST` per pixel that Gouraud or Phong interpolates (flat resolves no
barycentrics and copies one colour per face).
Hidden faces behind other surfaces are not detected (the estimate sees every face
that faces the camera).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shadekit.scene import Scene
from shadekit.shading import kernels

__all__ = ["ModelEstimate", "estimate_models", "INTERPOLATION_COST", "MAX_SAMPLED_FACES", "MODEL_ORDER"]

#: Faces sampled per surface (a golden-ratio sequence over the face indices) when it has more.
MAX_SAMPLED_FACES = 2048
_GOLDEN = 0.6180339887498949
#: What a fragment that interpolates costs beyond flat's copy (its barycentrics resolved,
#: Gouraud's colour or Phong's normal and position interpolated), in local-model
#: evaluations. Measured with benchmarks/bench_budget.py at 640 x 480: flat stays cheaper
#: than Gouraud even at 588 k triangles, where flat lights 265 k visible faces and Gouraud
#: 132 k vertices over 99 k interpolated pixels, so one interpolated pixel costs more than
#: (265 - 132) / 99 = 1.34 evaluations.
INTERPOLATION_COST = 1.5
#: The models in order of increasing accuracy.
MODEL_ORDER = ("flat", "gouraud", "phong")


@dataclass(frozen=True)
class ModelEstimate:
    """The budget's estimates for one surface.

    Attributes
    ----------
    errors : dict
        ``{"flat": float, "gouraud": float}``: expected RMS error against the exact
        picture, 8-bit grey levels (over the surface's pixels and the channels).
    costs : dict
        ``{"flat": visible faces, "gouraud": visible vertices + c pixels, "phong": (1 + c) pixels}``
        with ``c`` = :data:`INTERPOLATION_COST`: the work each model needs, in local-model evaluations.
    sampled_faces : int
        Faces the estimate was computed on (facing the camera, in view).
    """

    errors: dict
    costs: dict
    sampled_faces: int


def estimate_models(scene: Scene, index: int, terms=None, *, max_faces: int = MAX_SAMPLED_FACES) -> ModelEstimate:
    """Expected error of flat and Gouraud shading, and each model's cost, for one surface.

    Parameters
    ----------
    scene : Scene
    index : int
        The surface (index into ``scene.surfaces``).
    terms : frozenset of str or None
        The terms that run (``shadekit.terms.scene_terms(scene)[index].terms``); all if None.
    max_faces : int, keyword-only
        Faces sampled at most (a golden-ratio sequence over the face indices), >= 1.

    Returns
    -------
    ModelEstimate
        Errors in 8-bit grey levels RMS (see the module docstring); zero sampled
        faces (nothing faces the camera) gives errors of 0 and costs of 0.

    Examples
    --------
    A coarse ellipsoid: flat is expected several times worse than Gouraud.

    >>> from shadekit.bench.accuracy import accuracy_scene
    >>> estimate = estimate_models(accuracy_scene(24, size=(320, 240)), 0)
    >>> bool(estimate.errors["flat"] > 2 * estimate.errors["gouraud"] > 0)
    True
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(index, (int, np.integer)) or not 0 <= index < len(scene.surfaces):
        raise ValueError(f"index must be a surface index 0..{len(scene.surfaces) - 1}, got {index!r}")
    if not isinstance(max_faces, (int, np.integer)) or max_faces < 1:
        raise ValueError(f"max_faces must be an integer >= 1, got {max_faces!r}")
    prepared = scene.surfaces[index].prepared
    n_faces = len(prepared.triangles)
    if n_faces <= max_faces:
        chosen = np.arange(n_faces, dtype=np.int64)
    else:  # a golden-ratio (Weyl) sequence: spread like random, no aliasing with the mesh's row structure
        chosen = (np.mod(np.arange(max_faces) * _GOLDEN, 1.0) * n_faces).astype(np.int64)
    camera = scene.camera
    matrix = camera.projection_matrix(scene.aspect, scene.clipping_range()) @ camera.view_matrix()
    if camera.parallel:
        view, from_eye = -np.asarray(camera.direction, float), False
    else:
        view, from_eye = np.asarray(camera.position, float), True
    width, height = scene.size
    per_face = np.empty((len(chosen), 3))  # screen area (0: not seen), flat and Gouraud mean squares
    # One thread: a few thousand faces take under a millisecond, less than handing them to the pool.
    kernels.budget_faces(0, len(chosen), chosen, prepared.triangles, prepared.points,
               prepared.vertex_normals, prepared.face_normals, np.ascontiguousarray(matrix, np.float64),
               float(width), float(height), prepared.report.boundary_edges > 0, view, from_eye,
               *kernels.pack_lights(scene.lights), *kernels.pack_material(scene.surfaces[index].material,
                                                                          scene.ambient, terms), per_face)
    weight = per_face[:, 0]
    seen = int(np.count_nonzero(weight))
    covered = float(weight.sum())
    scale = n_faces / max(len(chosen), 1)
    vertices_per_face = len(prepared.points) / max(n_faces, 1)
    pixels = covered * scale
    costs = {"flat": seen * scale, "gouraud": seen * scale * vertices_per_face + INTERPOLATION_COST * pixels,
             "phong": (1.0 + INTERPOLATION_COST) * pixels}
    if covered <= 0:
        return ModelEstimate({"flat": 0.0, "gouraud": 0.0}, costs, seen)
    # A transparent surface's own colour enters the picture weighted by 1 - kt (its
    # largest weight for Kay's model): its error does too.
    material = scene.surfaces[index].material
    share = 1.0 - (min(material.kt_min, material.kt_max) if material.kay else material.kt)
    sampled = len(chosen) < n_faces
    errors = {}
    for column, model in ((1, "flat"), (2, "gouraud")):
        square = per_face[:, column]
        mean = float(np.sum(weight * square) / covered)
        if sampled:  # the sample's standard error (ratio estimator), added twice: a cautious estimate
            spread = np.sqrt(np.sum((weight * (square - mean)) ** 2)) / covered
            mean += 2.0 * spread
        errors[model] = float(share * 255.0 * np.sqrt(max(mean, 0.0)))
    return ModelEstimate(errors, costs, seen)
