"""VTK's shadow maps against shadekit's shadow volumes and the ray-cast ground truth (issue 5, item 4)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import pyvista as pv

from shadekit.raster import rasterize
from shadekit.scene import Camera, PointLight, Scene
from shadekit.shadows.comparison import (ShadowComparison, compare_shadows, format_table, fragment_positions,
                                         shadow_scenes, shadow_table)
from shadekit.shadows.masks import visible_surface
from shadekit.shadows.scenes import caster_over_plane
from shadekit.shadows.vtk_shadows import (MAX_CONE_ANGLE, _add_surfaces, _render, _spot_light, spot_cone, vtk_shadow_render,
                                          vtk_shadows)
from shadekit.vtkref import VTKFidelityWarning, screenshot, vtk_light, scene_plotter, vtk_render

from conftest import DETAILED_MESHES, mesh_path

SIZE = (160, 120)
_CACHE: dict[str, ShadowComparison] = {}


def comparison(name: str) -> ShadowComparison:
    """compare_shadows of one of the standard scenes, computed once per session (repeats=1 for speed).

    ``"bunny, <light>"`` is the bunny's scene; ``"bunny, <light>, <mesh>"`` the same scene with
    another real scanned mesh (DETAILED_MESHES) in the bunny's place.
    """
    if name not in _CACHE:
        kind, light, *mesh = name.split(", ")
        bunny = pv.read(mesh_path(mesh[0] if mesh else "stanford-bunny")) if kind == "bunny" else None
        scene = shadow_scenes(SIZE, bunny=bunny, hard_cases=False)[f"{kind}, {light}"]
        _CACHE[name] = compare_shadows(scene, name=name, repeats=1)
    return _CACHE[name]


# --------------------------------------------------------------------------- VTK's picture


@pytest.mark.parametrize("light", ["directional", "point"])
def test_unshadowed_render_is_vtk_render(light):
    scene = caster_over_plane(light=light, size=SIZE)
    assert (vtk_shadow_render(scene, shadows=False) == vtk_render(scene, "phong")).all()


def test_spot_light_standing_in_for_a_point_light_lights_the_same():
    scene = caster_over_plane(light="point", size=SIZE)
    _, cone, needed, note = _spot_light(scene.lights[0], scene)
    assert note is None and needed < cone < 90
    spot = _render(scene, [0], shadows=False, spot=True)
    assert (spot == vtk_render(scene, "phong")).all()


def _spot_render(scene, cone, *, shadows):
    plotter = scene_plotter(scene)
    _add_surfaces(plotter, scene)  # the module's actors, a spot light aimed straight down
    light = vtk_light(scene.lights[0])
    light.SetFocalPoint(*(np.asarray(scene.lights[0].position) - (0.0, 0.0, 1.0)))
    light.SetConeAngle(cone)
    light.SetExponent(0.0)
    plotter.renderer.AddLight(light)
    if shadows:
        plotter.enable_shadows()
    return screenshot(plotter, scene)


@pytest.mark.parametrize("cone, casts", [(80.0, True), (89.9, True), (90.0, False), (180.0, False)])
def test_vtk_casts_shadows_only_from_spot_cones_below_90_degrees(cone, casts):
    scene = caster_over_plane(light="point", size=SIZE)
    plain, dark = _spot_render(scene, cone, shadows=False), _spot_render(scene, cone, shadows=True)
    darkened = (plain.astype(int) - dark).max(axis=-1) > 8
    assert bool(darkened.sum() > 100) is casts


def test_vtk_mask_is_read_from_the_pictures():
    result = vtk_shadows(caster_over_plane(size=SIZE))
    assert result.mask.shape == (1, SIZE[1], SIZE[0])
    assert (result.mask <= result.decidable).all() and (result.decidable <= result.coverage).all()
    ratio = result.ratio[result.decidable]
    assert np.isfinite(ratio).all() and np.isnan(result.ratio[~result.decidable]).all()
    assert (result.mask[result.decidable] == (ratio > result.threshold)).all()
    assert result.image.dtype == np.uint8 and (result.image.astype(int) <= result.unshadowed).all()
    # ambient alone is darker than the lit picture and VTK leaves it as it is
    assert (result.ambient.astype(int) <= result.unshadowed).all()
    assert result.cones == (None,)


def test_no_spot_cone_holds_a_light_among_the_surfaces():
    scene = shadow_scenes(SIZE)["light in the view"]
    with pytest.warns(VTKFidelityWarning, match="spot cone"):
        result = vtk_shadows(scene)
    cone, needed = result.cones[0]
    assert cone == MAX_CONE_ANGLE and needed > 90


def test_spot_cone_holds_every_point():
    rng = np.random.default_rng(5)
    points = rng.normal(size=(200, 3)) * (1.0, 2.0, 0.3) + (0.0, 0.0, -4.0)
    axis, angle = spot_cone((0, 0, 0), points)
    directions = points / np.linalg.norm(points, axis=1, keepdims=True)
    assert np.degrees(np.arccos(np.clip(directions @ axis, -1, 1))).max() <= angle + 1e-9
    assert angle < 60


def test_spot_cone_names_bad_arguments():
    with pytest.raises(ValueError, match="points"):
        spot_cone((0, 0, 0), np.zeros((0, 3)))
    with pytest.raises(ValueError, match="position"):
        spot_cone((0, 0), [(1, 0, 0)])
    with pytest.raises(ValueError, match="threshold"):
        vtk_shadows(caster_over_plane(size=(32, 24)), threshold=1.5)
    with pytest.raises(ValueError, match="lights"):
        vtk_shadow_render(caster_over_plane(size=(32, 24)), lights=[3])
    with pytest.raises(TypeError, match="scene"):
        vtk_shadows("scene")


# --------------------------------------------------------------------------- the comparison


def test_fragment_positions_are_the_ray_cast_visible_points():
    scene = caster_over_plane(light="point", size=SIZE)
    positions = fragment_positions(scene, rasterize(scene))
    seen = visible_surface(scene)
    both = seen.coverage & np.isfinite(positions[..., 0])
    assert both.sum() > 0.95 * seen.coverage.sum()
    # The same points up to the rasterizer's screen-space precision: under 2 % of a pixel's
    # footprint on the floor (about 0.06 world units per pixel at this size).
    assert np.abs(positions[both] - seen.positions[both]).max() < 1e-3


@pytest.mark.parametrize("name", ["sphere, directional", "sphere, point"]
                         + [f"bunny, {light}, {mesh}" for mesh in DETAILED_MESHES for light in ("directional", "point")])
def test_shadow_volumes_match_ground_truth_and_beat_vtk(name):
    result = comparison(name)
    assert result.misclassified["raycast"] == 0.0
    assert result.misclassified_covered["zpass"] <= 0.001  # the 99.9 % of covered pixels
    assert result.misclassified["zpass"] <= 0.001
    assert result.shadowed_share > 0.01
    # VTK's shadow map misclassifies more, and it leaks: pixels the truth shadows that VTK lights.
    assert result.misclassified["vtk"] > max(result.misclassified["zpass"], 0.005)
    counted = result.decidable
    leaks = ~result.masks["vtk"] & result.masks["raycast"] & counted
    assert leaks.any()
    for method in ("zpass", "raycast", "vtk"):
        assert set(result.seconds[method]) == {"shadows", "image"} and result.seconds[method]["image"] > 0


def test_shaded_pictures_drop_diffuse_and_specular_where_shadowed():
    result = comparison("sphere, directional")
    shadowed = result.masks["raycast"][0] & result.coverage
    plain, truth = result.images["unshadowed"].astype(int), result.images["raycast"].astype(int)
    assert (truth[shadowed] <= plain[shadowed]).all() and (truth[shadowed] < plain[shadowed]).any()
    lit = ~result.masks["raycast"][0] & result.coverage
    assert (truth[lit] == plain[lit]).all()


def test_figure_renders():
    result = comparison("sphere, point")
    plotter = result.figure()
    image = plotter.screenshot(return_img=True)
    plotter.close()
    assert image.shape[:2] == (2 * SIZE[1] * 2, 3 * SIZE[0] * 2)
    assert np.std(image) > 10
    assert len(np.unique(image.reshape(-1, image.shape[-1]), axis=0)) > 100
    error = result.error_image("vtk")
    assert (error == (235, 40, 40)).all(axis=-1).any() or (error == (40, 140, 255)).all(axis=-1).any()


def test_table_is_json_ready():
    rows = shadow_table([comparison("sphere, directional")])
    assert [row["method"] for row in rows] == ["shadow volumes (z-pass)", "ray cast (ground truth)", "VTK shadow map"]
    json.dumps({"rows": rows, "scene": comparison("sphere, directional").as_dict()})
    text = format_table(rows)
    assert text.count("\n") == 4 and "VTK shadow map" in text


def test_comparison_collects_vtk_warnings_as_notes():
    base = caster_over_plane(size=(48, 36))
    scene = Scene(base.surfaces, [PointLight((1.6, 0.6, 1.2), clamp=False)],
                  Camera(position=(3.5, -5.0, 3.0), focal_point=(0.5, 0.0, 0.8), view_up=(0, 0, 1), view_angle=45),
                  size=(48, 36))
    result = compare_shadows(scene, name="light in the view", repeats=1)
    assert any("spot cone" in note and "below 90" in note for note in result.notes)
    assert result.misclassified_covered["zpass"] <= 0.001


def test_compare_shadows_names_bad_arguments():
    scene = caster_over_plane(size=(32, 24))
    with pytest.raises(ValueError, match="repeats"):
        compare_shadows(scene, repeats=0)
    with pytest.raises(ValueError, match="light"):
        compare_shadows(Scene(scene.surfaces, [], scene.camera, size=(32, 24)))
    with pytest.raises(TypeError, match="fragments"):
        fragment_positions(scene, None)
    with pytest.raises(ValueError, match="method"):
        comparison("sphere, directional").error_image("phong")
    with pytest.raises(ValueError, match="scale"):
        comparison("sphere, directional").figure(scale=0)
