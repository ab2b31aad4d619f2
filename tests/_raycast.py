"""An independent oracle for fragment geometry: float64 rays through pixel centres.

Nothing here calls the rasterizer or the camera's matrices: the camera rays are built
from ``Camera``'s fields (position, focal point, view up, view angle or parallel
scale) with VTK's conventions, and each ray is intersected with the triangles by
Möller and Trumbore's test in float64. What the rasterizer reports (which face is
seen at each pixel, the perspective-correct barycentrics of the pixel centre in that
face, its NDC depth) is checked against this.

Tolerance (derived, not tuned): the rasterizer snaps window coordinates to 1/256
pixel, so each screen coordinate of a vertex moves by at most 1/512 pixel and a pixel
centre's screen-linear weight ``w_k = distance to the opposite edge / altitude`` by at
most about ``2 * sqrt(2) / 512 / altitude`` (both the edge and the altitude move).
The perspective-correct weights ``(w_k / z_k) / sum_j (w_j / z_j)`` change by at most
``max z / min z`` times that (z the distance along the view direction); NDC depth is
affine over the window, so its error is the weight error times the spread of the
corners' depths. :func:`weight_tolerance` is this bound, times 2 for the rounding of
everything else (float64 arithmetic itself contributes ~1e-15).
"""

from __future__ import annotations

import numpy as np

#: Largest shift of a snapped screen coordinate, in pixels (1/256 pixel grid, round to nearest).
SNAP = 1.0 / 512.0


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def camera_frame(camera):
    """(eye, forward, right, up) unit vectors: VTK's view-up orthogonalised against the view direction."""
    eye = np.asarray(camera.position, dtype=float)
    forward = _unit(np.asarray(camera.focal_point, dtype=float) - eye)
    right = _unit(np.cross(forward, np.asarray(camera.view_up, dtype=float)))
    up = np.cross(right, forward)
    return eye, forward, right, up


def pixel_rays(scene):
    """Origins and unit directions (H, W, 3) through the pixel centres (row 0 at the top)."""
    width, height = scene.size
    camera = scene.camera
    eye, forward, right, up = camera_frame(camera)
    rows, cols = np.indices((height, width), dtype=float)
    x = (cols + 0.5) / width * 2 - 1  # -1 .. 1 left to right
    y = 1 - (rows + 0.5) / height * 2  # -1 .. 1 bottom to top
    aspect = width / height
    if camera.parallel_scale is None:
        half = np.tan(np.radians(camera.view_angle) / 2)
        directions = forward + (x * half * aspect)[..., None] * right + (y * half)[..., None] * up
        return np.broadcast_to(eye, directions.shape), _unit(directions)
    origins = eye + (x * camera.parallel_scale * aspect)[..., None] * right \
        + (y * camera.parallel_scale)[..., None] * up
    return origins, np.broadcast_to(forward, origins.shape)


def intersect(origins, directions, a, b, c):
    """Möller-Trumbore, float64, no culling. Returns (t, w) with w the (.., 3) barycentrics of a, b, c.

    t is NaN where the ray is parallel to the triangle's plane.
    """
    e1, e2 = b - a, c - a
    p = np.cross(directions, e2)
    det = np.sum(e1 * p, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        s = origins - a
        u = np.sum(s * p, axis=-1) * inv
        q = np.cross(s, e1)
        v = np.sum(directions * q, axis=-1) * inv
        t = np.sum(e2 * q, axis=-1) * inv
    t = np.where(det == 0, np.nan, t)
    return t, np.stack([1 - u - v, u, v], axis=-1)


def scene_triangles(scene):
    """(points, triangles, surface of each triangle, face index within its surface), all surfaces."""
    points, triangles, surface, face = [], [], [], []
    offset = 0
    for index, s in enumerate(scene.surfaces):
        prepared = s.prepared
        points.append(np.asarray(prepared.points, dtype=float))
        triangles.append(prepared.triangles + offset)
        surface.append(np.full(len(prepared.triangles), index))
        face.append(np.arange(len(prepared.triangles)))
        offset += len(prepared.points)
    return (np.concatenate(points), np.concatenate(triangles), np.concatenate(surface), np.concatenate(face))


def nearest_hits(scene, margin=0.0):
    """Brute force over every triangle: (t, global triangle, barycentrics) of the nearest hit per pixel.

    Hits need all barycentrics >= -margin and t > 0; where none, t = inf and triangle = -1.
    """
    origins, directions = pixel_rays(scene)
    points, triangles, _, _ = scene_triangles(scene)
    height, width = scene.size[1], scene.size[0]
    best_t = np.full((height, width), np.inf)
    best = np.full((height, width), -1)
    best_w = np.zeros((height, width, 3))
    for k, (ia, ib, ic) in enumerate(triangles):
        t, w = intersect(origins, directions, points[ia], points[ib], points[ic])
        hit = (w.min(axis=-1) >= -margin) & (t > 0) & (t < best_t)
        best_t[hit], best[hit], best_w[hit] = t[hit], k, w[hit]
    return best_t, best, best_w


def screen_positions(scene, points):
    """Pixel x (right) and y (up) of world points, and their distance along the view direction."""
    width, height = scene.size
    camera = scene.camera
    eye, forward, right, up = camera_frame(camera)
    offset = np.asarray(points, dtype=float) - eye
    depth = offset @ forward
    if camera.parallel_scale is None:
        half = np.tan(np.radians(camera.view_angle) / 2)
        sx = (offset @ right) / (depth * half * width / height)
        sy = (offset @ up) / (depth * half)
    else:
        sx = (offset @ right) / (camera.parallel_scale * width / height)
        sy = (offset @ up) / camera.parallel_scale
    return (sx + 1) * width / 2, (sy + 1) * height / 2, depth


def _clip_near(corners, forward, eye, near):
    """The triangle (3, 3) clipped to the half-space at distance >= near along the view (Sutherland-Hodgman)."""
    distance = (corners - eye) @ forward - near
    out = []
    for k in range(3):
        a, b = corners[k], corners[(k + 1) % 3]
        da, db = distance[k], distance[(k + 1) % 3]
        if da >= 0:
            out.append(a)
        if (da >= 0) != (db >= 0):
            out.append(a + da / (da - db) * (b - a))
    return np.array(out)


def _snap_bound(scene, polygon):
    """Largest weight error of a pixel centre in any triangle of polygon vertices, and their NDC z spread."""
    x, y, depth = screen_positions(scene, polygon)
    worst = 0.0
    for i in range(len(polygon)):
        for j in range(i + 1, len(polygon)):
            for k in range(j + 1, len(polygon)):
                area2 = abs((x[j] - x[i]) * (y[k] - y[i]) - (x[k] - x[i]) * (y[j] - y[i]))
                longest = max(np.hypot(x[j] - x[i], y[j] - y[i]), np.hypot(x[k] - x[j], y[k] - y[j]),
                              np.hypot(x[i] - x[k], y[i] - y[k]))
                if area2 > 1e-9 * longest ** 2:
                    worst = max(worst, 2 * np.sqrt(2) * SNAP * longest / area2)  # 1 / smallest altitude
    ratio = depth.max() / depth.min() if scene.camera.parallel_scale is None else 1.0
    return worst * ratio, np.ptp(_ndc(scene, depth))


def _ndc(scene, distance):
    near, far = scene.clipping_range()
    if scene.camera.parallel_scale is None:
        return (far + near) / (far - near) - 2 * far * near / ((far - near) * distance)
    return (2 * distance - (far + near)) / (far - near)


def weight_tolerance(scene, corners):
    """Per fragment bounds on the rasterizer's barycentric and NDC depth errors from the 1/256-pixel snap.

    corners : (p, 3, 3) world vertices of the face each fragment lies on.
    Returns (weight bound (p,), depth bound (p,)). A face crossing the near plane is
    drawn as triangles of its clipped polygon (fanned in some order): the bound takes
    the worst triangle of any three polygon vertices, and 3 times it, since a clipped
    triangle's weights map back to the face's through corner weights in [0, 1].
    Everything is doubled for the rounding of the remaining arithmetic.
    """
    eye, forward, _, _ = camera_frame(scene.camera)
    near = scene.clipping_range()[0]
    unique, inverse = np.unique(corners.reshape(len(corners), 9), axis=0, return_inverse=True)
    weight, depth = np.empty(len(unique)), np.empty(len(unique))
    for n, flat in enumerate(unique):
        triangle = flat.reshape(3, 3)
        clipped = ((triangle - eye) @ forward < near).any()
        polygon = _clip_near(triangle, forward, eye, near) if clipped else triangle
        bound, spread = _snap_bound(scene, polygon)
        weight[n] = 2 * bound * (3 if clipped else 1) + 1e-12
        depth[n] = weight[n] * spread + 1e-12
    inverse = inverse.ravel()
    return weight[inverse], depth[inverse]


def fragment_weights(scene, fragments):
    """The oracle's barycentrics at every covered pixel, in the face the rasterizer reports.

    Returns (weights (p, 3), their tolerance (p,), the NDC depth tolerance (p,), ray parameter t (p,)),
    in ``fragments.coverage`` order.
    """
    origins, directions = pixel_rays(scene)
    covered = fragments.coverage
    corners = np.empty((int(covered.sum()), 3, 3))
    surface_id, face_id = fragments.surface_id[covered], fragments.face_id[covered]
    for index, surface in enumerate(scene.surfaces):
        mine = surface_id == index
        prepared = surface.prepared
        corners[mine] = np.asarray(prepared.points, dtype=float)[prepared.triangles[face_id[mine]]]
    t, weights = intersect(origins[covered], directions[covered], corners[:, 0], corners[:, 1], corners[:, 2])
    tolerance, depth_tolerance = weight_tolerance(scene, corners)
    return weights, tolerance, depth_tolerance, t


def ndc_depth(scene, t, directions):
    """OpenGL's NDC z of the point at ray parameter t (its distance along the view direction, mapped)."""
    _, forward, _, _ = camera_frame(scene.camera)
    return _ndc(scene, t * np.sum(directions * forward, axis=-1))


def segment_hits(origins, directions, t_max, points, triangles, *, t_min=1e-9):
    """Every crossing of each ray with the triangles, brute force in float64.

    origins, directions (n, 3); t_max (n,) (inf for unbounded). Returns a list with, per
    ray, the (t, triangle, barycentrics) of its crossings with ``t_min < t < t_max``,
    sorted by t, hits at the same t (a ray through a shared edge or vertex) kept once.
    """
    origins, directions = np.asarray(origins, float), np.asarray(directions, float)
    t_max = np.broadcast_to(np.asarray(t_max, float), (len(origins),))
    a, b, c = (points[triangles[:, k]] for k in range(3))
    t, w = intersect(origins[:, None, :], directions[:, None, :], a[None], b[None], c[None])
    inside = (w.min(axis=-1) >= -1e-12) & (t > t_min) & (t < t_max[:, None])
    result = []
    for ray in range(len(origins)):
        found = np.flatnonzero(inside[ray])
        order = found[np.argsort(t[ray, found])]
        kept, last = [], -np.inf
        for k in order:
            if t[ray, k] - last > 1e-9 * max(1.0, abs(t[ray, k])):
                kept.append((t[ray, k], k, w[ray, k]))
                last = t[ray, k]
        result.append(kept)
    return result


def refract_direction(d, n, eta):
    """Snell's law for unit d arriving against unit n (d·n < 0), eta = n1 / n2; None on total reflection."""
    cos_i = -float(np.dot(d, n))
    sin2_t = eta * eta * (1.0 - cos_i * cos_i)
    if sin2_t > 1.0:
        return None
    return eta * d + (eta * cos_i - np.sqrt(1.0 - sin2_t)) * n
