"""Ready-made scenes: the built-in comparison scene, and a scene framing any mesh."""

from __future__ import annotations

import numpy as np
import pyvista as pv

from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface

__all__ = ["FILL", "default_scene", "fit_camera", "mesh_scene"]

#: Share of the image the framed mesh spans in its larger dimension (:func:`fit_camera`).
FILL = 0.8


def default_scene(size: tuple[int, int] = (400, 300)) -> Scene:
    """A coarse sphere over a coarse plane, lit by one point light.

    Chosen so the classic artefacts are plain: the sphere's 12 x 8 facets show flat
    shading's Mach bands; the light's highlight on the plane falls inside a large
    facet, where Gouraud (colours interpolated from the facet's corners) loses it
    and per-fragment lighting keeps it. All values stay below 1 (unsaturated), so
    VTK's pixels are comparable.

    Parameters
    ----------
    size : (W, H)
        Image size in pixels.

    Returns
    -------
    Scene

    Examples
    --------
    >>> scene = default_scene((200, 150))
    >>> [s.name for s in scene.surfaces]
    ['sphere', 'plane']
    """
    sphere = pv.Sphere(radius=1.0, theta_resolution=12, phi_resolution=8)
    plane = pv.Plane(center=(0, 0, -1.0), direction=(0, 0, 1), i_size=7, j_size=7,
                     i_resolution=3, j_resolution=3)
    plastic = Material(color=(0.85, 0.35, 0.25), ka=0.1, kd=0.6, ks=0.3, shininess=30)
    floor = Material(color=(0.55, 0.6, 0.7), ka=0.1, kd=0.5, ks=0.4, shininess=60)
    light = PointLight(position=(-1.5, 1.0, 2.5), attenuation=(1.0, 0.05, 0.0), clamp=False)
    camera = Camera(position=(0.0, -7.0, 3.8), focal_point=(0.0, 0.0, -0.4), view_up=(0, 0, 1), view_angle=35)
    return Scene([Surface(sphere, plastic, name="sphere"), Surface(plane, floor, name="plane")],
                 [light], camera, ambient=(1, 1, 1), size=size)


def fit_camera(points, *, direction=(0.25, 0.2, 1.0), view_up=(0.0, 1.0, 0.0), size: tuple[int, int] = (400, 400),
               view_angle: float = 30.0, fill: float = FILL) -> Camera:
    """A perspective camera looking along ``-direction`` that frames ``points`` exactly.

    The orientation is fixed; the eye is placed so that the projections of the
    points span ``fill`` of the image in the dimension where they are larger
    (relative to the image), and their projected extent is centred in both. For a
    fixed orientation this is a closed form: in view coordinates (s, u, n) a point
    at sideways offset ``x`` and depth ``pn - z`` stays inside the half-width tangent
    ``A`` when ``|x - ps| <= A (pn - z)``, so the nearest eye is
    ``pn = (max(x + A z) - min(x - A z)) / (2 A)`` with ``ps`` the middle of the
    interval; the dimension that does not bind gets the tangent ``A' <= A`` whose
    nearest eye is that same ``pn`` (found by bisection), which centres it too.
    Triangles project inside the hull of their projected vertices, so the
    rendered silhouette spans the same box (to a pixel).

    Parameters
    ----------
    points : array_like, shape (n, 3)
        World coordinates (a mesh's ``points``).
    direction : array_like, shape (3,), keyword-only
        From the mesh toward the eye (need not be unit); default: in front (+z),
        slightly above and to the right.
    view_up : array_like, shape (3,), keyword-only
        Not parallel to ``direction``.
    size : (W, H), keyword-only
        Image size in pixels (its aspect ratio matters).
    view_angle : float, keyword-only
        Vertical view angle in degrees.
    fill : float, keyword-only
        In (0, 1): share of the image spanned in the binding dimension.

    Returns
    -------
    Camera
        Focal point on the view axis at the depth of the points' centre.

    Raises
    ------
    ValueError
        For no points, non-finite points, or ``fill`` outside (0, 1).

    Examples
    --------
    >>> from shadekit.geometry.camera import world_to_screen
    >>> box = pv.Box(bounds=(0, 4, 0, 1, 0, 1)).points
    >>> camera = fit_camera(box, size=(200, 100))
    >>> screen = world_to_screen(box, camera.view_matrix(), camera.projection_matrix(2.0, (1.0, 100.0)), (200, 100))
    >>> bool(np.isclose(max(np.ptp(screen[:, 0]) / 200, np.ptp(screen[:, 1]) / 100), 0.8))
    True
    >>> [round(float(c), 6) for c in ((screen[:, 0].max() + screen[:, 0].min()) / 2, (screen[:, 1].max() + screen[:, 1].min()) / 2)]
    [100.0, 50.0]
    """
    from shadekit.geometry.camera import view_basis

    points = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(points) == 0 or not np.all(np.isfinite(points)):
        raise ValueError(f"points must be a non-empty (n, 3) array of finite numbers, got shape {points.shape}"
                         + ("" if len(points) == 0 else " with non-finite values"))
    if not 0 < fill < 1:
        raise ValueError(f"fill must be in (0, 1), got {fill!r}")
    width, height = (int(v) for v in size)
    if width <= 0 or height <= 0:
        raise ValueError(f"size must be two positive integers (W, H), got {size!r}")
    basis = view_basis(np.asarray(direction, dtype=float), (0.0, 0.0, 0.0), view_up)
    center = (points.min(axis=0) + points.max(axis=0)) / 2
    local = (points - center) @ basis.T  # sideways, up, toward the eye
    radius = float(np.linalg.norm(local, axis=1).max())
    if radius == 0:  # a single point: any camera sees it centred
        radius = 1.0
    x, y, z = local.T
    tan_v = np.tan(np.radians(view_angle) / 2)
    tangents = (fill * tan_v * width / height, fill * tan_v)

    def nearest_eye(coordinate, tangent):
        high, low = np.max(coordinate + tangent * z), np.min(coordinate - tangent * z)
        return (high - low) / (2 * tangent), (high + low) / 2

    depth = max(nearest_eye(x, tangents[0])[0], nearest_eye(y, tangents[1])[0])
    offsets = []
    for coordinate, tangent in zip((x, y), tangents):
        if nearest_eye(coordinate, tangent)[0] < depth:  # not binding: the tangent that binds at this depth
            lo, hi = 1e-9 * tangent, tangent
            for _ in range(80):
                mid = (lo + hi) / 2
                lo, hi = (mid, hi) if nearest_eye(coordinate, mid)[0] > depth else (lo, mid)
            tangent = hi
        offsets.append(nearest_eye(coordinate, tangent)[1])
    depth = max(depth, float(z.max()) + 1e-3 * radius)  # strictly in front of every point
    eye = center + basis.T @ np.array([offsets[0], offsets[1], depth])
    focal = center + basis.T @ np.array([offsets[0], offsets[1], 0.0])
    return Camera(position=tuple(eye), focal_point=tuple(focal), view_up=tuple(float(v) for v in view_up),
                  view_angle=view_angle)


def mesh_scene(mesh: pv.DataSet, *, size: tuple[int, int] = (400, 400), weld: bool = False,
               feature_angle: float | None = None, specular: bool = True, point_light: bool = True) -> Scene:
    """Frame any mesh: camera on its +z side (slightly above and to the right), one light.

    The camera is fitted to the mesh (:func:`fit_camera`): its projection is centred
    and spans :data:`FILL` (80 %) of the image in its larger dimension, whatever
    the mesh's size, position or aspect ratio.

    Parameters
    ----------
    mesh : pyvista.DataSet
        Never modified.
    size : (W, H)
        Image size in pixels.
    weld, feature_angle : see :class:`Surface`
    specular : bool
        Give the material a highlight (ks = 0.3) or none.
    point_light : bool
        A point light near the camera (attenuation (0.5, 0.5 / d, 0), with d its distance
        to the mesh's centre, so fat = 1 there) or a directional light from the same side.

    Returns
    -------
    Scene
        One surface named "mesh".

    Examples
    --------
    >>> scene = mesh_scene(pv.Sphere(), size=(64, 64))
    >>> scene.camera.view_angle
    30.0
    """
    if mesh.n_points == 0:
        raise ValueError("mesh must have points, got an empty mesh")
    camera = fit_camera(mesh.points, direction=(0.25, 0.2, 1.0), view_up=(0, 1, 0), size=size)
    center = np.array(mesh.center, dtype=float)
    distance = float(np.linalg.norm(np.subtract(camera.position, center)))
    material = Material(color=(0.9, 0.75, 0.55), ka=0.1, kd=0.65, ks=0.3 if specular else 0.0, shininess=25)
    to_light = np.array([0.6, 0.8, 1.0])
    # Attenuated so that fat = 1 at the mesh's centre and falls off across it.
    light_distance = 1.5 * distance
    light = (PointLight(position=tuple(center + light_distance * to_light / np.linalg.norm(to_light)),
                        attenuation=(0.5, 0.5 / light_distance, 0.0), clamp=False)
             if point_light else DirectionalLight(tuple(to_light)))
    surface = Surface(mesh, material, weld=weld, feature_angle=feature_angle, name="mesh")
    return Scene([surface], [light], camera, size=size)
