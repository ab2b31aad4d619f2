"""shade(): fields on mesh copies, equal to the local model at the right sample points."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit import fields
from shadekit.lighting import illuminate
from shadekit.plan import plan
from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface
from shadekit.scenes import default_scene, mesh_scene
from shadekit.shading import shade

from conftest import MESH_NAMES, mesh_path


def ellipsoid_scene(material=None, lights=None, camera=None):
    mesh = pv.ParametricEllipsoid(1.5, 1.0, 0.7, u_res=24, v_res=16).triangulate()
    material = material or Material(color=(0.8, 0.5, 0.3), ka=0.1, kd=0.7, ks=0.4, shininess=20)
    lights = lights or [PointLight((2, 1, 2), attenuation=(0.6, 0.2, 0.05)), DirectionalLight((-1, 0.5, 1))]
    camera = camera or Camera(position=(0.5, -5, 2))
    return Scene([Surface(mesh, material)], lights, camera, size=(80, 60))


def test_flat_uses_centroids_and_face_normals():
    scene = ellipsoid_scene()
    mesh = shade(scene, "flat")
    prepared = scene.surfaces[0].prepared
    centroids = prepared.points[prepared.triangles].mean(axis=1)
    V = np.asarray(scene.camera.position) - centroids
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    facing = np.einsum("ij,ij->i", prepared.face_normals, V) >= 0
    normals = np.where(facing[:, None], prepared.face_normals, -prepared.face_normals)
    assert (~facing).sum() > 10  # some faces are seen from behind, and lit from their visible side
    expected = illuminate(centroids, normals, V, scene.lights, scene.surfaces[0].material, scene.ambient)
    np.testing.assert_allclose(mesh.cell_data[fields.FLAT_RGB], expected.rgb, atol=1e-12)
    for term in (fields.AMBIENT, fields.DIFFUSE, fields.SPECULAR):
        assert mesh.cell_data[term].shape == (mesh.n_cells, 3)
    np.testing.assert_allclose(mesh.cell_data[fields.AMBIENT] + mesh.cell_data[fields.DIFFUSE]
                               + mesh.cell_data[fields.SPECULAR], mesh.cell_data[fields.FLAT_RGB])


def test_gouraud_uses_vertices_and_vertex_normals():
    scene = ellipsoid_scene(material=Material(ks=0.5, specular="blinn", shininess=40))
    mesh = shade(scene, "gouraud")
    prepared = scene.surfaces[0].prepared
    V = np.asarray(scene.camera.position) - prepared.points
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    expected = illuminate(prepared.points, prepared.vertex_normals, V, scene.lights, scene.surfaces[0].material,
                          scene.ambient)
    np.testing.assert_allclose(mesh.point_data[fields.GOURAUD_RGB], expected.rgb, atol=1e-12)


def test_values_above_one_are_kept():
    scene = ellipsoid_scene(lights=[DirectionalLight((0, -1, 1), intensity=5)])
    assert shade(scene, "gouraud").point_data[fields.GOURAUD_RGB].max() > 1


def test_several_surfaces_give_a_multiblock():
    block = shade(default_scene((40, 30)), "flat")
    assert isinstance(block, pv.MultiBlock) and list(block.keys()) == ["sphere", "plane"]
    assert fields.FLAT_RGB in block["plane"].cell_data


def test_bad_model_is_named():
    with pytest.raises(ValueError, match="model"):
        shade(default_scene((40, 30)), "phong-ish")


def test_mesh_with_degenerate_faces_shades_finite_and_reports():
    sphere = pv.Sphere(theta_resolution=10, phi_resolution=8).triangulate()
    sphere.point_data.clear()
    faces = np.vstack([sphere.regular_faces, [[0, 0, 1], [2, 2, 2]]])
    mesh = pv.PolyData(sphere.points, faces=np.hstack([np.full((len(faces), 1), 3), faces]).ravel())
    scene = Scene([Surface(mesh, Material(ks=0.3))], [PointLight((0, 0, 3))], Camera((0, -4, 1)))
    for model in ("flat", "gouraud"):
        out = shade(scene, model)
        data = out.cell_data if model == "flat" else out.point_data
        assert np.all(np.isfinite(data[fields.MODEL_FIELDS[model]]))
    assert scene.surfaces[0].prepared.report.degenerate_faces_dropped == 2
    assert "degenerate_faces_dropped" in out.field_data["shadekit_preparation"][0]


@pytest.mark.parametrize("name", MESH_NAMES)
def test_real_meshes_shade_to_finite_values(name):
    mesh = pv.read(mesh_path(name))
    scene = mesh_scene(mesh, size=(64, 64), weld=(name == "spot"), feature_angle=30 if name == "fandisk" else None)
    for model in ("flat", "gouraud"):
        out = shade(scene, model)
        data = out.cell_data if model == "flat" else out.point_data
        values = data[fields.MODEL_FIELDS[model]]
        assert np.all(np.isfinite(values)) and values.min() >= 0 and values.max() > 0.1


# ---------------------------------------------------------------- the planner

def test_plan_skips_what_the_scene_does_not_call_for():
    matte = ellipsoid_scene(material=Material(ks=0), lights=[DirectionalLight((0, 0, 1))])
    p = plan(matte)
    assert not p.runs("specular") and "ks" in p.surfaces[0].decisions["specular"].reason
    assert not p.runs("attenuation")
    dark = Scene(matte.surfaces, [], matte.camera)
    p = plan(dark)
    assert not p.runs("diffuse") and "no lights" in p.surfaces[0].decisions["diffuse"].reason
    assert "skipped" in str(p)


def test_plan_constant_halfway_for_blinn_with_everything_at_infinity(monkeypatch):
    scene = ellipsoid_scene(material=Material(ks=0.5, specular="blinn"), lights=[DirectionalLight((1, 1, 1))],
                            camera=Camera((0, -5, 2), parallel_scale=2))
    assert plan(scene).runs("constant_halfway")
    import shadekit.lighting.model as model

    shapes = []
    original = model.halfway
    monkeypatch.setattr(model, "halfway", lambda L, V: shapes.append(np.broadcast_shapes(np.shape(L), np.shape(V)))
                        or original(L, V))
    shade(scene, "gouraud")
    assert shapes == [(3,)]  # one H for the whole surface, computed once
    assert not plan(ellipsoid_scene(material=Material(ks=0.5, specular="blinn"))).runs("constant_halfway")


def test_unneeded_terms_give_the_same_result_without_being_computed(monkeypatch):
    """The planner's skip: the planned terms give the same colours and the highlight is never
    evaluated (the time this saves is measured in benchmarks/bench_plan.py, not asserted here)."""
    mesh = pv.ParametricEllipsoid(1.5, 1.0, 0.7, u_res=40, v_res=30).triangulate()
    material = Material(ks=0.0)
    lights = [PointLight((2, 1, 2))]  # attenuation (1, 0, 0): fat = 1
    scene = Scene([Surface(mesh, material)], lights, Camera((0, -5, 2)))
    surface = scene.surfaces[0]
    points, normals = surface.prepared.points, surface.prepared.vertex_normals
    V = np.asarray(scene.camera.position) - points
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    planned = plan(scene).surfaces[0].terms
    assert planned == {"ambient", "diffuse"}
    import shadekit.lighting.model as model

    calls = {"specular": 0, "attenuation": 0}
    phong, attenuation = model.phong_specular, model.attenuation

    def counted_phong(*args, **kwargs):
        calls["specular"] += 1
        return phong(*args, **kwargs)

    def counted_attenuation(*args, **kwargs):
        calls["attenuation"] += 1
        return attenuation(*args, **kwargs)

    monkeypatch.setattr(model, "phong_specular", counted_phong)
    monkeypatch.setattr(model, "attenuation", counted_attenuation)
    # a user who switched nothing off: ks = 0 is then still multiplied through
    full = illuminate(points, normals, V, lights, material, scene.ambient,
                      terms={"ambient", "diffuse", "specular", "attenuation"})
    assert calls == {"specular": 1, "attenuation": 1}
    fast = illuminate(points, normals, V, lights, material, scene.ambient, terms=planned)
    assert calls == {"specular": 1, "attenuation": 1}  # nothing more: neither term was evaluated
    np.testing.assert_allclose(fast.rgb, full.rgb, atol=1e-15)
    assert not fast.specular.any()


def test_plan_shadows_only_where_asked_and_possible():
    base = default_scene((40, 30))
    assert not plan(base).runs("shadows")  # not asked for
    asked = Scene(base.surfaces, base.lights, base.camera, size=base.size, shadows=True)
    decision = plan(asked).passes["shadows"]
    assert decision.runs and asked.shadows == "zpass"
    lone = Scene([Surface(pv.Sphere(), Material())], base.lights, base.camera, shadows="raycast")
    decision = plan(lone).passes["shadows"]
    assert not decision.runs and "convex" in decision.reason
    dark = Scene(base.surfaces, [], base.camera, shadows=True)
    assert not plan(dark).runs("shadows")
    with pytest.raises(ValueError, match="shadows"):
        Scene(base.surfaces, base.lights, base.camera, shadows="stencil")


def test_plan_transparency_only_for_visible_transmitting_materials():
    base = default_scene((40, 30))
    glass = Material(kt=0.5)
    seen = Scene([Surface(pv.Sphere(), glass)], base.lights, base.camera, size=base.size)
    assert plan(seen).runs("transparency")
    behind = Scene([Surface(pv.Sphere(center=(0, -20, 5)), glass), base.surfaces[1]], base.lights, base.camera,
                   size=base.size)
    decision = plan(behind).surfaces[0].decisions["transparency"]
    assert not decision.runs and "outside the view" in decision.reason
    inverted_kay = Material(kt_min=0.8, kt_max=0.0)
    assert inverted_kay.transparent
    with pytest.raises(ValueError, match="kt"):
        Material(kt=0.3, kt_min=0.1, kt_max=0.9)


def test_plan_says_shadows_run_through_transparency():
    base = default_scene((40, 30))
    scene = Scene([Surface(base.surfaces[0].mesh, Material(kt=0.5)), base.surfaces[1]], base.lights, base.camera,
                  size=base.size, shadows=True)
    current = plan(scene)
    decision = current.passes["shadows"]
    assert decision.runs and "transparent" in decision.reason and "kt per crossing" in decision.reason
    assert current.step_names == ("rasterize_layers", "visibility", "shade", "composite")
