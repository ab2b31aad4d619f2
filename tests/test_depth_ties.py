"""Exact depth ties: OpenGL's GL_LEQUAL in the z-buffer and in the fragment lists.

Two fragments at exactly equal depth arise from coincident geometry (a decal on a
wall, a mesh listed twice, a face duplicated). VTK draws with ``GL_LEQUAL``: a
fragment passes when its depth is <= the stored one, so of two fragments at equal
depth the one drawn *later* (the later surface; within a surface the later face)
wins. The fragment lists keep the same order (a later equal-depth fragment in
front), so that layer 0 is bit for bit what :func:`rasterize` keeps.

The geometry is identical, so the depths are identical bit for bit (same vertices,
same arithmetic), and the rule alone decides.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.raster import rasterize, rasterize_layers
from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
from shadekit.scenes import default_scene
from shadekit.pipeline import render
from shadekit.transparency.scenes import crossing_planes, layered_planes

COLOURS = ((0.9, 0.2, 0.1), (0.1, 0.8, 0.2), (0.2, 0.3, 0.9))


def _coincident_planes(n: int, *, kt: float = 0.0, size=(64, 48)) -> Scene:
    """n copies of one tilted plane, each its own surface and colour; ambient light only."""
    surfaces = [Surface(pv.Plane(direction=(0.2, 0.1, 1), i_size=2, j_size=1.5, i_resolution=3, j_resolution=2),
                        Material(color=COLOURS[k], ka=1.0, kd=0.0, kt=kt), name=f"copy_{k}") for k in range(n)]
    return Scene(surfaces, [], Camera((0.3, -0.4, 4.0)), size=size)


def test_zbuffer_equal_depth_the_later_surface_wins():
    scene = _coincident_planes(3)
    fragments = rasterize(scene)
    covered = fragments.coverage
    assert covered.sum() > 1000
    assert (fragments.surface_id[covered] == 2).all()  # the last one drawn
    frame = render(scene, "flat")
    np.testing.assert_array_equal(frame.rgb[covered], np.broadcast_to(COLOURS[2], frame.rgb[covered].shape))


def test_zbuffer_equal_depth_the_later_face_of_one_surface_wins():
    """A mesh whose triangles are listed twice: every pixel shows the second copy's face."""
    plane = pv.Plane(direction=(0, 0.3, 1), i_resolution=2, j_resolution=2).triangulate()
    faces = plane.regular_faces
    doubled = pv.PolyData(plane.points, faces=np.hstack([np.full((2 * len(faces), 1), 3), np.vstack([faces, faces])]))
    scene = Scene([Surface(doubled, Material())], [DirectionalLight((0, 0, 1))], Camera((0, 0, 3)), size=(48, 48))
    n = len(faces)
    assert len(scene.surfaces[0].prepared.triangles) == 2 * n  # preparation keeps the duplicates
    fragments = rasterize(scene)
    covered = fragments.coverage
    assert covered.sum() > 500
    assert (fragments.face_id[covered] >= n).all()


def test_fragment_lists_put_the_later_of_equal_depths_in_front():
    scene = _coincident_planes(3)
    layers = rasterize_layers(scene)
    assert layers.n_layers == 3
    covered = layers.count == 3
    assert covered.sum() > 1000 and np.array_equal(covered, layers.count > 0)
    for layer, surface in enumerate((2, 1, 0)):  # reverse draw order, as GL_LEQUAL overdraw leaves them
        assert (layers.surface_id[layer][covered] == surface).all()


def _assert_layer_zero_is_rasterize(scene):
    layer, single = rasterize_layers(scene).layer(0), rasterize(scene)
    for name in ("surface_id", "face_id", "barycentric", "depth", "coverage", "front_facing", "primitive_id"):
        np.testing.assert_array_equal(getattr(layer, name), getattr(single, name), err_msg=name)


@pytest.mark.parametrize("make", [
    lambda: _coincident_planes(2), lambda: _coincident_planes(3), lambda: default_scene((80, 60)),
    lambda: layered_planes(3, size=(64, 48)), lambda: crossing_planes(size=(64, 48))],
    ids=["two_coincident", "three_coincident", "default", "layered", "crossing"])
def test_layer_zero_is_bit_for_bit_rasterize(make):
    _assert_layer_zero_is_rasterize(make())


def test_transparent_coincident_copies_composite_later_over_earlier():
    """Through render: with kt > 0 the later copy is the front layer, blended over the earlier one."""
    kt = 0.4
    scene = _coincident_planes(2, kt=kt)
    frame = render(scene, "flat")
    covered = frame.layer_count == 2
    assert covered.sum() > 1000
    back = (1 - kt) * np.asarray(COLOURS[0]) + kt * np.asarray(scene.background)
    expected = (1 - kt) * np.asarray(COLOURS[1]) + kt * back
    np.testing.assert_allclose(frame.rgb[covered], np.broadcast_to(expected, frame.rgb[covered].shape),
                               rtol=0, atol=1e-14)  # a handful of float64 products of numbers in [0, 1]
