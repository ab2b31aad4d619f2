"""Transparency against VTK's own translucency (issue 6, item 4); measured figures in the comments.

Every scene is unsaturated, has translucent pixels over the background (VTK's depth
peeling stops after one peel where none are) and uses kt = 153/255, whose opacity
VTK's 8-bit buffers hold exactly. "Interior" pixels have the same stack of surfaces
in all four neighbours (pixels on a layer's edge, where float32 rounding on the GPU
decides coverage, are left out).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shadekit.pipeline import render
from shadekit.transparency import render_transparent
from shadekit.transparency.scenes import crossing_planes, glass_vase, layered_planes
from shadekit.transparency.vtk_translucent import default_peels, vtk_translucent
from shadekit.vtkref import scene_plotter


def interior(frame) -> np.ndarray:
    """Covered pixels whose 4-neighbours have the same surfaces in the same order."""
    stack = np.concatenate([frame.layers.surface_id, frame.layer_count[None]], axis=0)
    inner = frame.layer_count > 0
    for axis, shift in ((1, 1), (1, -1), (2, 1), (2, -1)):
        inner &= (np.roll(stack, shift, axis=axis) == stack).all(axis=0)
    inner[0, :] = inner[-1, :] = inner[:, 0] = inner[:, -1] = False
    return inner


def agreement(frame, theirs) -> dict:
    mask = interior(frame)
    difference = np.abs(frame.to_uint8().astype(int) - theirs.astype(int)).max(axis=-1)[mask]
    return {"pixels": int(mask.sum()), "max": int(difference.max()), "mean": float(difference.mean()),
            "within_1": float(np.mean(difference <= 1)), "within_2": float(np.mean(difference <= 2))}


def check_comparable(scene, frame):
    """Anti-aliasing off, translucent pixels over the background, nothing saturated."""
    plotter = scene_plotter(scene)
    assert plotter.render_window.GetMultiSamples() == 0
    plotter.close()
    over_background = (frame.layer_count > 0) & (frame.transmittance > 0)
    assert over_background.sum() > 100
    assert frame.rgb.max() < 1


def test_two_layers_agree_with_depth_peeling():
    scene = layered_planes(2)
    frame = render(scene)
    check_comparable(scene, frame)
    assert frame.layer_count.max() == 2
    result = agreement(frame, vtk_translucent(scene, "peeling", peels=math.ceil(2 / 2)))
    assert result["pixels"] > 1000
    assert result["max"] <= 1 and result["mean"] <= 1, result  # measured: max 1, mean 0.88 (1487 pixels)


def test_six_layers_agree_with_depth_peeling():
    scene = layered_planes(6)
    frame = render(scene)
    check_comparable(scene, frame)
    assert frame.layer_count.max() == 6 and (frame.layer_count == 6).sum() > 300
    result = agreement(frame, vtk_translucent(scene, "peeling", peels=math.ceil(6 / 2)))
    # measured: max 2, mean 0.86, 96.9 % within 1 (1210 pixels)
    assert result["max"] <= 2 and result["mean"] <= 1, result


def test_oit_default_is_not_depth_ordered():
    """pyvista's default (VTK's order-independent pass) is far off once the layers differ in colour."""
    scene = layered_planes(6)
    frame = render(scene)
    result = agreement(frame, vtk_translucent(scene, "oit"))
    assert result["max"] > 10, result  # measured: max 30, mean 17.8


def test_interpenetrating_planes_agree_with_depth_peeling():
    scene = crossing_planes()
    result = agreement(render(scene), vtk_translucent(scene, "peeling"))
    assert result["max"] <= 1, result  # measured: max 1, mean 0.79


def test_painter_variant_agrees_with_vtk_depth_sort():
    """The painter's order (triangle centres) is vtkDepthSortPolyData's, right where it is wrong."""
    scene = crossing_planes()
    painter = render_transparent(scene, order="painter")
    sorted_by_vtk = vtk_translucent(scene, "sorted")
    result = agreement(painter, sorted_by_vtk)
    assert result["max"] <= 1, result  # measured: max 1, mean 0.80
    # ... and both are wrong where the planes cross: far from the depth-peeled picture there.
    wrong = agreement(render(scene), sorted_by_vtk)
    assert wrong["max"] > 10, wrong  # measured: 18


def test_kay_agrees_with_the_vtk_shader_replacement():
    scene = glass_vase(size=(120, 120))
    frame = render(scene)
    assert frame.rgb.max() < 1
    assert (frame.layer_count > 0).sum() > 1000
    kt = frame.kt[frame.surface_id == 0]
    assert kt.max() - kt.min() > 0.3  # Kay's kt really varies over the vase
    peeled = vtk_translucent(scene, "peeling")
    result = agreement(frame, peeled)
    # measured: max 2, mean 0.21, 99.8 % within 1 (5620 pixels)
    assert result["max"] <= 2 and result["mean"] <= 1, result
    # Without the replacement VTK has one opacity for the whole vase: the best constant
    # (the vase's mean kt) is visibly off, so it is the per-fragment kt that agrees.
    from shadekit.scene import Material, Scene, Surface

    def with_kt(surface, kt):
        m = surface.material
        return Surface(surface.mesh, Material(color=m.color, ka=m.ka, kd=m.kd, ks=m.ks, shininess=m.shininess, kt=kt),
                       normals=surface.normals, name=surface.name)

    mean_kt = float(kt.mean())
    constant = Scene([with_kt(scene.surfaces[0], mean_kt)] + list(scene.surfaces[1:]), scene.lights, scene.camera,
                     ambient=scene.ambient, size=scene.size, background=scene.background)
    without_shader = agreement(frame, vtk_translucent(constant, "peeling"))
    assert without_shader["max"] > 2 * max(result["max"], 1), (without_shader, result)


def test_peels_default_is_enough():
    assert default_peels(layered_planes(6)) == 4


def test_vtk_translucent_rejects_bad_arguments():
    scene = layered_planes(2, size=(32, 24))
    with pytest.raises(ValueError, match="peels"):
        vtk_translucent(scene, "peeling", peels=0)
    with pytest.raises(ValueError, match="mode"):
        vtk_translucent(scene, "bsp")
    with pytest.raises(ValueError, match="peels"):
        vtk_translucent(scene, "oit", peels=2)
