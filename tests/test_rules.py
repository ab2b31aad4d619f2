"""Documented rules checked through the public API against independent computations.

- ``PointLight.attenuates`` looks at every coefficient, c1 included: ``attenuation=(2, 0, 0)``
  halves the light (``fat = 1 / c1``), exactly as halving its intensity would;
- Phong with ``perspective_correct=False`` interpolates normals with screen-linear
  weights (the course's scanline) and positions perspective-correct, checked against
  weights and positions computed here from the camera (tests/_raycast.py);
- ``render`` composites transparent layers front to back with
  ``I = (1 - kt) I1 + kt I2`` (linear and Kay's kt), checked against the recursion
  evaluated here over the surfaces each pixel ray crosses.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from _raycast import camera_frame, intersect, nearest_hits, pixel_rays, screen_positions, weight_tolerance
from shadekit import plan
from shadekit.lighting import illuminate
from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface
from shadekit.pipeline import render


# --------------------------------------------------------------------------- attenuation: c1


@pytest.mark.parametrize("coefficients, attenuates", [
    ((1, 0, 0), False), ((2, 0, 0), True), ((0.5, 0, 0), True), ((1, 0.5, 0), True), ((1, 0, 0.1), True),
    ((0, 0, 1), True), ((0, 1, 0), True)])
def test_attenuates_looks_at_every_coefficient(coefficients, attenuates):
    light = PointLight((0, 0, 3), attenuation=coefficients)
    assert light.attenuates is attenuates
    scene = Scene([Surface(pv.Plane(), Material())], [light], Camera((0, 0, 4)))
    assert plan(scene).runs("attenuation") is attenuates


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_constant_attenuation_c1_scales_the_light(model):
    """fat = 1 / c1 everywhere: (2, 0, 0) renders like the same light at half intensity, (1, 0, 0)."""
    plane = pv.Plane(i_size=2, j_size=2, i_resolution=4, j_resolution=4)
    material = Material(ka=0.0, kd=0.7, ks=0.3, shininess=10)

    def scene(attenuation, intensity):
        light = PointLight((0.2, 0.1, 2.0), intensity=intensity, attenuation=attenuation)
        return Scene([Surface(plane, material)], [light], Camera((0, -0.5, 3)), ambient=(0, 0, 0), size=(48, 48))

    halved = render(scene((2, 0, 0), 1.0), model)
    reference = render(scene((1, 0, 0), 0.5), model)
    covered = halved.coverage
    assert covered.sum() > 500
    # 1 / 2 and 0.5 are exact, so are the products: the two pictures agree to rounding of
    # the sums (values of order 1, a few ulp).
    np.testing.assert_allclose(halved.diffuse, reference.diffuse, rtol=0, atol=1e-15)
    np.testing.assert_allclose(halved.specular, reference.specular, rtol=0, atol=1e-15)
    full = render(scene((1, 0, 0), 1.0), model)
    np.testing.assert_allclose(halved.diffuse[covered], 0.5 * full.diffuse[covered], rtol=0, atol=1e-15)
    assert full.diffuse[covered].max() > 0.3


# --------------------------------------------------------------------------- screen-linear Phong


def _phong_scene() -> Scene:
    """A coarse ellipsoid seen from close by (strong perspective, large faces), a directional light."""
    mesh = pv.ParametricEllipsoid(1.2, 0.9, 0.8, u_res=7, v_res=5).triangulate().clean()
    material = Material(color=(0.8, 0.6, 0.4), ka=0.1, kd=0.6, ks=0.4, shininess=8)
    return Scene([Surface(mesh, material)], [DirectionalLight((0.4, -0.3, 1.0))],
                 Camera((0.6, -2.2, 1.6), view_angle=60), ambient=(1, 1, 1), size=(128, 96))


def _expected_phong(scene: Scene, frame, *, screen_linear: bool):
    """The model at each covered pixel: position on the ray, normal from our own weights; and a bound.

    Bound (derived): weights carry the snap error ``dw`` (tests/_raycast.py); the
    interpolated normal then moves by ``|dN| <= 3 dw max_k |n_k - mean n| / |n|`` (renormalised),
    the position by ``|dP| <= 3 dw * longest edge``, so V by ``|dP| / |eye - P|``. The
    diffuse term moves by at most ``kd Il |dN|``, the highlight by at most
    ``ks Il n (c + dc)^(n-1) dc`` with ``dc = 2 |dN| + |dV|`` (``|d(R.V)| <= |dR| + |dV|``,
    ``|dR| <= 2 |dN|``, the mean value theorem on ``c^n``, c = R.V here).
    """
    surface = scene.surfaces[0]
    prepared = surface.prepared
    material = surface.material
    covered = frame.coverage
    origins, directions = pixel_rays(scene)
    corners_index = prepared.triangles[frame.face_id[covered]]
    corners = prepared.points[corners_index]
    t, perspective = intersect(origins[covered], directions[covered], corners[:, 0], corners[:, 1], corners[:, 2])
    positions = origins[covered] + t[:, None] * directions[covered]
    x, y, _ = screen_positions(scene, corners.reshape(-1, 3))
    x, y = x.reshape(-1, 3), y.reshape(-1, 3)
    rows, cols = np.nonzero(covered)
    px, py = cols + 0.5, scene.size[1] - (rows + 0.5)
    area = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    linear = np.stack([((x[:, (k + 1) % 3] - px) * (y[:, (k + 2) % 3] - py)
                        - (x[:, (k + 2) % 3] - px) * (y[:, (k + 1) % 3] - py)) / area for k in range(3)], axis=-1)
    weights = linear if screen_linear else perspective
    vertex_normals = prepared.vertex_normals[corners_index]
    normals = np.einsum("pk,pkc->pc", weights, vertex_normals)
    length = np.linalg.norm(normals, axis=-1, keepdims=True)
    normals = normals / length * np.where(area > 0, 1.0, -1.0)[:, None]  # back faces (clockwise) flipped
    eye = np.asarray(scene.camera.position)
    to_eye = eye - positions
    V = to_eye / np.linalg.norm(to_eye, axis=-1, keepdims=True)
    lit = illuminate(positions, normals, V, scene.lights, material, scene.ambient)
    dw, _ = weight_tolerance(scene, corners)
    # Both sets of weights sum to 1, so the errors dw_k sum to 0 and the normal moves by
    # |sum_k dw_k (n_k - mean n)| <= 3 dw max_k |n_k - mean n|.
    spread = np.linalg.norm(vertex_normals - vertex_normals.mean(axis=1, keepdims=True), axis=-1).max(axis=-1)
    dN = 3 * dw * spread / length[:, 0]
    edge = np.max([np.linalg.norm(corners[:, k] - corners[:, (k + 1) % 3], axis=-1) for k in range(3)], axis=0)
    dV = 3 * dw * edge / np.linalg.norm(to_eye, axis=-1)
    Il = max(scene.lights[0].radiance)
    ks, n = max(material.ks_rgb), material.shininess
    cosine = (lit.specular.max(axis=-1) / (ks * Il)) ** (1 / n)  # the highlight's R.V here
    dc = 2 * dN + dV
    bound = max(material.kd_rgb) * Il * dN + ks * Il * n * np.minimum(cosine + dc, 1) ** (n - 1) * dc
    return lit, bound


def test_screen_linear_phong_interpolates_normals_linearly_on_screen():
    scene = _phong_scene()
    linear = render(scene, "phong", perspective_correct=False)
    correct = render(scene, "phong")
    covered = linear.coverage
    assert np.array_equal(covered, correct.coverage) and covered.sum() > 2000
    for frame, screen_linear in ((linear, True), (correct, False)):
        lit, bound = _expected_phong(scene, frame, screen_linear=screen_linear)
        for term in ("ambient", "diffuse", "specular"):
            error = np.abs(getattr(frame, term)[covered] - getattr(lit, term)).max(axis=-1)
            assert (error <= bound).all(), (screen_linear, term, error.max(), bound[error > bound][:5])
    # The two interpolations really differ here, far beyond the bound (the issue measured ~2 grey levels):
    gap = np.abs(linear.rgb[covered] - correct.rgb[covered]).max(axis=-1)
    _, bound = _expected_phong(scene, linear, screen_linear=True)
    assert (gap > 10 * bound).sum() > 100
    assert gap.max() > 1.5 / 255


# --------------------------------------------------------------------------- compositing through render


def _quad(centre, normal, width, height) -> pv.PolyData:
    """A rectangle with float64 corners (planar to 1e-16, so both triangles have one normal)."""
    normal = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
    u = np.cross(normal, (0.0, 1.0, 0.0))
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    corners = [np.asarray(centre) + a * width / 2 * u + b * height / 2 * v for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    return pv.PolyData(np.array(corners, dtype=np.float64), faces=[4, 0, 1, 2, 3])


def _stacked_scene() -> Scene:
    """Three parallel planes one behind the other (linear kt, Kay's kt, linear kt), ambient light only,
    so each surface's colour is exactly ``ka * color * Ia`` and only the compositing mixes them."""
    specs = [((0.9, 0.3, 0.2), dict(kt=0.3)), ((0.2, 0.8, 0.3), dict(kt_min=0.1, kt_max=0.7, kay_exponent=3.0)),
             ((0.25, 0.35, 0.95), dict(kt=0.55))]
    surfaces = []
    for k, (colour, transmission) in enumerate(specs):
        plane = _quad((0.15 * k, 0.1 * k, -0.4 * k), (0.5, 0.3, 1), 1.8, 1.4)
        surfaces.append(Surface(plane, Material(color=colour, ka=1.0, kd=0.0, ks=0.0, **transmission),
                                name=f"plane_{k}"))
    return Scene(surfaces, [], Camera((0.2, -0.3, 5.0), focal_point=(0.15, 0.1, -0.4)), ambient=(1, 1, 1),
                 size=(80, 60), background=(0.1, 0.15, 0.2))


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_render_composites_front_to_back_with_each_layers_kt(model):
    scene = _stacked_scene()
    frame = render(scene, model)
    assert frame.transparent
    origins, directions = pixel_rays(scene)
    _, forward, _, _ = camera_frame(scene.camera)
    hits = []
    for surface in scene.surfaces:  # each plane alone: the ray parameter where it is crossed, inf if missed
        single = Scene([surface], [], scene.camera, size=scene.size)
        t_in, inside, _ = nearest_hits(single, margin=-1e-3)
        t_near, anywhere, _ = nearest_hits(single, margin=1e-3)
        sure = (inside >= 0) | (anywhere < 0)  # clearly inside or clearly outside (not on an edge)
        hits.append((np.where(inside >= 0, t_in, np.inf), sure))
    sure = np.logical_and.reduce([s for _, s in hits])
    t = np.stack([h for h, _ in hits])  # (3, H, W)
    colours = [np.multiply(s.material.color, s.material.ka) for s in scene.surfaces]
    kts = []
    for s in scene.surfaces:
        m = s.material
        if m.kay:  # Kay: kt_min + (kt_max - kt_min)(1 - (1 - |Nz|)^m), Nz of the plane's normal in view space
            p0, p1, p2 = np.asarray(s.mesh.points, dtype=float)[:3]
            normal = np.cross(p1 - p0, p2 - p0)
            nz = abs(float(normal @ -forward)) / np.linalg.norm(normal)
            kts.append(m.kt_min + (m.kt_max - m.kt_min) * (1 - (1 - nz) ** m.kay_exponent))
        else:
            kts.append(m.kt)
    height, width = t.shape[1:]
    expected = np.empty((height, width, 3))
    for r in range(height):
        for c in range(width):
            colour = np.asarray(scene.background, dtype=float)
            for k in np.argsort(t[:, r, c])[::-1]:  # farthest first: I = (1 - kt) I1 + kt I2
                if np.isfinite(t[k, r, c]):
                    colour = (1 - kts[k]) * colours[k] + kts[k] * colour
            expected[r, c] = colour
    three = sure & np.isfinite(t).all(axis=0)
    assert three.sum() > 300 and (sure & np.isfinite(t).sum(axis=0) == 1).sum() > 100
    assert (frame.layer_count[three] == 3).all()
    # A few products and sums of numbers in [0, 1] in float64; Kay's kt through a power: 1e-12.
    np.testing.assert_allclose(frame.rgb[sure], expected[sure], rtol=0, atol=1e-12)
    np.testing.assert_allclose(frame.transmittance[three], np.prod(kts), rtol=0, atol=1e-12)
    # The order matters: painting the other way round gives another picture.
    reverse = np.asarray(scene.background, dtype=float)
    for k in range(3):  # nearest first as if it were farthest
        reverse = (1 - kts[k]) * colours[k] + kts[k] * reverse
    assert np.abs(expected[three] - reverse).max() > 0.05


# --------------------------------------------------------------------------- planner: what counts as transparent


@pytest.mark.parametrize("material, transparent", [
    (Material(), False), (Material(kt=0.05), True), (Material(kt=0.3), True), (Material(kt=1.0), True),
    (Material(kt_min=0.0, kt_max=0.2), True), (Material(kt_min=0.0, kt_max=0.0), False)])
def test_any_transmission_makes_a_material_transparent(material, transparent):
    """kt > 0 (or Kay's kt_min or kt_max > 0) transmits light, however little: the planner composites it."""
    assert material.transparent is transparent
    scene = Scene([Surface(pv.Plane(), material)], [DirectionalLight((0, 0, 1))], Camera((0, 0, 4)))
    assert plan(scene).runs("transparency") is transparent


def test_constant_halfway_only_with_light_and_viewer_at_infinity():
    """Blinn's H = (L + V)/|L + V| is one vector only when L and V are both constant: a directional
    light and a parallel camera. A perspective viewer has V per point, so H varies."""
    blinn = Material(ks=0.5, specular="blinn")
    light = DirectionalLight((0.3, 0.2, 1))

    def decision(camera, lights=(light,), material=blinn):
        return plan(Scene([Surface(pv.Plane(), material)], list(lights), camera)).surfaces[0].decisions[
            "constant_halfway"]

    assert decision(Camera((0, 0, 4), parallel_scale=1)).runs
    perspective = decision(Camera((0, 0, 4)))
    assert not perspective.runs and "perspective" in perspective.reason
    assert not decision(Camera((0, 0, 4), parallel_scale=1), lights=(PointLight((0, 0, 2)),)).runs
    assert not decision(Camera((0, 0, 4), parallel_scale=1), material=Material(ks=0.5)).runs  # Phong: R depends on N


# --------------------------------------------------------------------------- shadows: the mask is "count > 0"


@pytest.mark.parametrize("method", ["zpass", "zfail", "raycast"])
def test_a_point_inside_one_shadow_volume_is_shadowed(method):
    """The counting rule: shadowed where the count is > 0, lit where it is 0.

    A square card over a floor, lit from straight above: the floor under the card is behind
    one surface (count 1), the floor under a closed sphere behind two (the light ray enters and
    leaves it: count 2), the floor far from both behind none (count 0). The mask is
    ``count > 0`` where covered.
    """
    from shadekit.raster import rasterize
    from shadekit.shading.fragment import fragment_positions
    from shadekit.shadows import pixel_shadows

    card = pv.Plane(center=(-0.9, 0, 1.0), i_size=0.8, j_size=0.8)
    sphere = pv.Sphere(radius=0.4, center=(0.9, 0, 1.0), theta_resolution=24, phi_resolution=16)
    floor = pv.Plane(i_size=5, j_size=4, i_resolution=10, j_resolution=8)
    scene = Scene([Surface(card, Material(), name="card"), Surface(sphere, Material(), name="sphere"),
                   Surface(floor, Material(), name="floor")],
                  [DirectionalLight((0, 0, 1))], Camera((0, -4, 3)), size=(120, 90))
    fragments = rasterize(scene)
    positions = fragment_positions(scene, fragments)
    result = pixel_shadows(scene, positions, fragments.coverage, method=method)
    count, mask = result.count[0], result.mask[0]
    on_floor = fragments.surface_id == 2
    x, y = positions[..., 0], positions[..., 1]
    under_card = on_floor & (np.abs(x + 0.9) < 0.3) & (np.abs(y) < 0.3)
    under_sphere = on_floor & (np.hypot(x - 0.9, y) < 0.25)
    away = on_floor & (np.abs(y) > 1.0)
    assert under_card.sum() > 20 and under_sphere.sum() > 20 and away.sum() > 500
    assert (count[under_card] == 1).all() and mask[under_card].all()
    assert (count[under_sphere] == 2).all() and mask[under_sphere].all()
    assert (count[away] == 0).all() and not mask[away].any()
    np.testing.assert_array_equal(mask, (count > 0) & fragments.coverage)
