"""VTK's camera model as pure matrix functions (vtkCamera / vtkPerspectiveTransform).

Frames: *world* coordinates; *view* coordinates (camera at the origin, looking down
-z, y up, as VTK's ``GetViewTransformMatrix``); *clip* and *NDC* coordinates
(OpenGL's, z in [-1, 1]); *screen* pixels with x to the right and row 0 at the top.
"""

from __future__ import annotations

import numpy as np


def view_basis(position, focal_point, view_up) -> np.ndarray:
    """Rows of the camera's orthonormal basis: sideways, orthogonal view-up, view-plane normal.

    Parameters
    ----------
    position, focal_point, view_up : array_like, shape (3,)
        World coordinates of the eye and the focal point, and the (not necessarily
        orthogonal) up direction.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        Row 0 is the screen's +x, row 1 its +y, row 2 points from the focal point
        to the eye (view +z).

    Raises
    ------
    ValueError
        If the eye equals the focal point, or ``view_up`` is parallel to the view direction.

    Examples
    --------
    >>> bool(np.allclose(view_basis((0, 0, 5), (0, 0, 0), (0, 1, 0)), np.eye(3)))
    True
    """
    position = np.asarray(position, dtype=float)
    normal = position - np.asarray(focal_point, dtype=float)
    distance = np.linalg.norm(normal)
    if distance == 0:
        raise ValueError(f"position must differ from focal_point, both are {position.tolist()}")
    normal = normal / distance
    up = np.asarray(view_up, dtype=float)
    sideways = np.cross(up, normal)
    length = np.linalg.norm(sideways)
    if length <= 1e-12 * max(np.linalg.norm(up), 1e-300):
        raise ValueError(
            f"view_up {up.tolist()} is parallel to the view direction {(-normal).tolist()}; "
            "choose a view_up that is not"
        )
    sideways = sideways / length
    return np.stack([sideways, np.cross(normal, sideways), normal])


def view_matrix(position, focal_point, view_up) -> np.ndarray:
    """World -> view 4x4 matrix, identical to ``vtkCamera.GetViewTransformMatrix``.

    Examples
    --------
    >>> view_matrix((0, 0, 5), (0, 0, 0), (0, 1, 0)) @ [0, 0, 0, 1]
    array([ 0.,  0., -5.,  1.])
    """
    basis = view_basis(position, focal_point, view_up)
    matrix = np.eye(4)
    matrix[:3, :3] = basis
    matrix[:3, 3] = -basis @ np.asarray(position, dtype=float)
    return matrix


def projection_matrix(view_angle: float, aspect: float, near: float, far: float,
                      parallel_scale: float | None = None) -> np.ndarray:
    """View -> clip 4x4 matrix, identical to ``vtkCamera.GetProjectionTransformMatrix(aspect, -1, 1)``.

    Parameters
    ----------
    view_angle : float
        Vertical view angle in degrees (perspective only).
    aspect : float
        Width / height of the viewport.
    near, far : float
        Clipping range, distances from the eye along the view direction (world units).
    parallel_scale : float or None
        Half the viewport height in world units; ``None`` selects perspective.

    Examples
    --------
    >>> projection_matrix(90.0, 1.0, 1.0, 3.0)[3].tolist()
    [0.0, 0.0, -1.0, 0.0]
    """
    matrix = np.zeros((4, 4))
    if parallel_scale is None:
        top = np.tan(np.radians(view_angle) / 2) * near
        right = top * aspect
        matrix[0, 0] = near / right
        matrix[1, 1] = near / top
        matrix[2, 2] = -(far + near) / (far - near)
        matrix[2, 3] = -2 * far * near / (far - near)
        matrix[3, 2] = -1.0
    else:
        top = parallel_scale
        right = top * aspect
        matrix[0, 0] = 1 / right
        matrix[1, 1] = 1 / top
        matrix[2, 2] = -2 / (far - near)
        matrix[2, 3] = -(far + near) / (far - near)
        matrix[3, 3] = 1.0
    return matrix


def clipping_range(view: np.ndarray, points) -> tuple[float, float]:
    """Near and far distances that enclose ``points`` (world, shape (n, 3)), as VTK's reset would.

    A 1 % margin on both sides; near is at least far / 1000 (VTK's tolerance with a
    24-bit depth buffer), so a surface through the eye does not collapse the range.

    Examples
    --------
    >>> clipping_range(view_matrix((0, 0, 5), (0, 0, 0), (0, 1, 0)), [[0, 0, 1], [0, 0, -1]])
    (3.96, 6.06)
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    depth = -(points @ view[2, :3] + view[2, 3])
    far = float(depth.max()) * 1.01
    if far <= 0:
        raise ValueError("every point of the scene is behind the camera")
    near = max(float(depth.min()) * 0.99, far / 1000.0)
    rounded = round(near, 12), round(far, 12)
    # Rounded to 12 decimals (stable ranges for ordinary scenes), unless that collapses a tiny
    # scene's range (1e-30 coordinates: near and far would both round to 0, then 0 / 0).
    return rounded if 0 < rounded[0] < rounded[1] else (near, far)


def world_to_screen(points, view: np.ndarray, projection: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Project world points to (x pixel, y pixel from the top, NDC depth, clip w).

    Pixel centres are at half-integers (OpenGL's rule): pixel column ``i`` spans
    x in [i, i + 1).

    Returns
    -------
    numpy.ndarray, shape (..., 4)

    Examples
    --------
    >>> v = view_matrix((0, 0, 5), (0, 0, 0), (0, 1, 0))
    >>> p = projection_matrix(30.0, 1.0, 1.0, 10.0)
    >>> world_to_screen([0, 0, 0], v, p, (100, 100))[:2].tolist()
    [50.0, 50.0]
    """
    points = np.asarray(points, dtype=float)
    homogeneous = np.concatenate([points, np.ones(points.shape[:-1] + (1,))], axis=-1)
    clip = homogeneous @ (projection @ view).T
    w = clip[..., 3]
    ndc = clip[..., :3] / w[..., None]
    width, height = size
    x = (ndc[..., 0] + 1) * width / 2
    y_from_top = height - (ndc[..., 1] + 1) * height / 2
    return np.stack([x, y_from_top, ndc[..., 2], w], axis=-1)


def pixel_ray_ends(view: np.ndarray, projection: np.ndarray, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Where the ray through each pixel centre meets the near and the far plane (world frame).

    The one pixel-ray builder (refraction, shadow masks and the accuracy references use
    it). Pixel ``(row, col)`` has its centre at window ``x = col + 1/2``, ``y = row + 1/2``
    from the top (OpenGL's half-integer centres), i.e. NDC ``(2x / W - 1, 1 - 2y / H)``;
    the NDC points at z = -1 and z = 1 are taken back to world coordinates with the
    inverse of ``projection @ view`` (float64).

    Parameters
    ----------
    view, projection : numpy.ndarray, shape (4, 4)
        World -> view and view -> clip matrices (:func:`view_matrix`, :func:`projection_matrix`).
    size : (W, H)
        Image size in pixels.

    Returns
    -------
    near, far : numpy.ndarray, shape (H, W, 3)
        Row 0 is the top of the picture. A perspective ray runs from the eye through
        both; a parallel one is ``far - near``, the view direction times the depth range.

    Examples
    --------
    >>> v = view_matrix((0, 0, 5), (0, 0, 0), (0, 1, 0))
    >>> near, far = pixel_ray_ends(v, projection_matrix(30.0, 1.0, 1.0, 10.0), (3, 3))
    >>> near[1, 1].round(12).tolist(), far[1, 1].round(12).tolist()  # the centre pixel: the view axis
    ([0.0, 0.0, 4.0], [0.0, 0.0, -5.0])
    """
    width, height = size
    inverse = np.linalg.inv(np.asarray(projection, dtype=float) @ np.asarray(view, dtype=float))
    rows, cols = np.indices((height, width), dtype=float)
    x = 2.0 * (cols + 0.5) / width - 1.0
    y = 1.0 - 2.0 * (rows + 0.5) / height  # row 0 is the top of the picture
    ends = []
    for z in (-1.0, 1.0):
        world = np.stack([x, y, np.full_like(x, z), np.ones_like(x)], axis=-1) @ inverse.T
        ends.append(world[..., :3] / world[..., 3:])
    return ends[0], ends[1]
