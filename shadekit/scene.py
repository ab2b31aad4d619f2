"""The scene model: surfaces with materials, lights, a camera and an image size.

Every class is a frozen dataclass validated on construction; vectors are stored as
tuples of floats so a scene is hashable and printable. Frames: world coordinates,
right-handed; colours are linear RGB, channels in [0, 1] by convention (values
above 1 are allowed for light intensities).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal, Union

import numpy as np
import pyvista as pv

from shadekit._validate import as_channels, as_choice, as_scalar, as_vector3
from shadekit.geometry import camera as camera_math
from shadekit.geometry.prepare import PreparedMesh, prepare_mesh

__all__ = ["Material", "DirectionalLight", "PointLight", "Camera", "Surface", "Scene"]


@dataclass(frozen=True)
class Material:
    """Reflection coefficients of the local illumination model.

    Parameters
    ----------
    color : array_like, shape (3,)
        Base RGB colour, linear, each in [0, 1] by convention.
    ka, kd, ks : float or array_like of shape (3,)
        Ambient, diffuse and specular coefficients, >= 0, a scalar or one per channel.
        The per-channel coefficients are ``ka_rgb = ka * color``,
        ``kd_rgb = kd * color`` and ``ks_rgb = ks * specular_color`` (VTK's convention).
    shininess : float
        Specular exponent n, >= 0.
    specular_color : array_like, shape (3,)
        Colour of the highlight (white for plastics).
    specular : {"phong", "blinn"}
        ``(R·V)^n`` with ``R = 2N(N·L) - L``, or ``(N·H)^n`` with ``H = (L+V)/|L+V|``.
    kt : float
        Transmission in [0, 1] of the course's linear transparency
        ``I = (1 - kt) I1 + kt I2``: 0 is opaque, 1 perfectly transparent.
    kt_min, kt_max : float or None
        Both given switches to Kay's model ``kt = kt_min + (kt_max - kt_min)(1 - (1 - |Nz|)^m)``
        (``Nz`` of the unit normal in view space): ``kt_max`` where the surface faces the
        viewer, ``kt_min`` at its silhouette, where the material is seen thickest.
    kay_exponent : float or None
        m of Kay's model, > 0; 2 when Kay's model is on and this is not given.
    refractive_index : float
        n of the material (> 0); 1 means no refraction.

    Examples
    --------
    >>> m = Material(color=(1, 0.5, 0), ka=0.1, kd=0.8, ks=0.5, shininess=20)
    >>> m.kd_rgb
    (0.8, 0.4, 0.0)
    """

    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    ka: float | tuple[float, float, float] = 0.1
    kd: float | tuple[float, float, float] = 0.7
    ks: float | tuple[float, float, float] = 0.0
    shininess: float = 20.0
    specular_color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    specular: Literal["phong", "blinn"] = "phong"
    kt: float = 0.0
    kt_min: float | None = None
    kt_max: float | None = None
    kay_exponent: float | None = None
    refractive_index: float = 1.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "color", as_vector3(self.color, "color", nonnegative=True))
        set_(self, "ka", as_channels(self.ka, "ka"))
        set_(self, "kd", as_channels(self.kd, "kd"))
        set_(self, "ks", as_channels(self.ks, "ks"))
        set_(self, "shininess", as_scalar(self.shininess, "shininess", minimum=0.0))
        set_(self, "specular_color", as_vector3(self.specular_color, "specular_color", nonnegative=True))
        as_choice(self.specular, "specular", ("phong", "blinn"))
        set_(self, "kt", as_scalar(self.kt, "kt", minimum=0.0))
        if self.kt > 1:
            raise ValueError(f"kt must be in [0, 1], got {self.kt!r}")
        if self.kt_min is not None and self.kt != 0:
            raise ValueError(f"kt={self.kt!r} and Kay's kt_min/kt_max were both given; Kay's model sets kt from the "
                             "normal, so give one or the other")
        if (self.kt_min is None) != (self.kt_max is None):
            raise ValueError(f"kt_min and kt_max must be given together for Kay's model, got kt_min={self.kt_min!r}, "
                             f"kt_max={self.kt_max!r}")
        for name in ("kt_min", "kt_max"):
            value = getattr(self, name)
            if value is not None:
                value = as_scalar(value, name, minimum=0.0)
                if value > 1:
                    raise ValueError(f"{name} must be in [0, 1], got {value!r}")
                set_(self, name, value)
        if self.kay_exponent is not None:
            if self.kt_min is None:
                raise ValueError("kay_exponent needs kt_min and kt_max (Kay's model)")
            set_(self, "kay_exponent", as_scalar(self.kay_exponent, "kay_exponent", minimum=0.0, exclusive=True))
        elif self.kt_min is not None:
            set_(self, "kay_exponent", 2.0)
        set_(self, "refractive_index", as_scalar(self.refractive_index, "refractive_index", minimum=0.0, exclusive=True))

    @property
    def kay(self) -> bool:
        """True when Kay's normal-dependent transmission is on (kt_min and kt_max given)."""
        return self.kt_min is not None

    @property
    def transparent(self) -> bool:
        """True when some light passes through: kt > 0, or Kay's model with kt_min or kt_max > 0."""
        return max(self.kt_min, self.kt_max) > 0 if self.kay else self.kt > 0

    @property
    def refracts(self) -> bool:
        """True when the material is transparent and bends light (refractive index other than 1)."""
        return self.transparent and self.refractive_index != 1.0

    @property
    def ka_rgb(self) -> tuple[float, float, float]:
        """Per-channel ambient reflectance ``ka * color``."""
        return tuple(a * c for a, c in zip(self.ka, self.color))

    @property
    def kd_rgb(self) -> tuple[float, float, float]:
        """Per-channel diffuse reflectance ``kd * color``."""
        return tuple(a * c for a, c in zip(self.kd, self.color))

    @property
    def ks_rgb(self) -> tuple[float, float, float]:
        """Per-channel specular reflectance ``ks * specular_color``."""
        return tuple(a * c for a, c in zip(self.ks, self.specular_color))


@dataclass(frozen=True)
class DirectionalLight:
    """A light at infinity.

    Parameters
    ----------
    to_light : array_like, shape (3,)
        The course's L: world direction from the surface toward the light; normalised
        on construction, must not be zero.
    color : array_like, shape (3,)
        Linear RGB colour of the light.
    intensity : float
        Scale factor, >= 0. The light's ``Il = color * intensity``.

    Examples
    --------
    >>> DirectionalLight(to_light=(0, 0, 2)).to_light
    (0.0, 0.0, 1.0)
    """

    to_light: tuple[float, float, float]
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0

    def __post_init__(self):
        direction = np.array(as_vector3(self.to_light, "to_light", nonzero=True))
        direction = direction / np.abs(direction).max()  # so tiny vectors do not underflow when squared
        object.__setattr__(self, "to_light", tuple(float(x) for x in direction / np.linalg.norm(direction)))
        object.__setattr__(self, "color", as_vector3(self.color, "color", nonnegative=True))
        object.__setattr__(self, "intensity", as_scalar(self.intensity, "intensity", minimum=0.0))

    @property
    def radiance(self) -> tuple[float, float, float]:
        """``Il = color * intensity`` per channel."""
        return tuple(c * self.intensity for c in self.color)


@dataclass(frozen=True)
class PointLight:
    """A light at a finite position, attenuated with distance.

    Parameters
    ----------
    position : array_like, shape (3,)
        World position.
    color : array_like, shape (3,)
        Linear RGB colour.
    intensity : float
        Scale factor, >= 0; ``Il = color * intensity``.
    attenuation : array_like, shape (3,)
        ``(c1, c2, c3)`` of ``fat = 1 / (c1 + c2 d + c3 d^2)``, each >= 0, not all 0.
        ``(1, 0, 0)`` is no attenuation, ``(0, 0, 1)`` the inverse square law.
    clamp : bool
        The course's ``min(fat, 1)``. VTK does not clamp; the two differ only where
        the denominator is below 1.

    Examples
    --------
    >>> PointLight(position=(0, 0, 3), attenuation=(0, 0, 1)).attenuation
    (0.0, 0.0, 1.0)
    """

    position: tuple[float, float, float]
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    attenuation: tuple[float, float, float] = (1.0, 0.0, 0.0)
    clamp: bool = True

    def __post_init__(self):
        object.__setattr__(self, "position", as_vector3(self.position, "position"))
        object.__setattr__(self, "color", as_vector3(self.color, "color", nonnegative=True))
        object.__setattr__(self, "intensity", as_scalar(self.intensity, "intensity", minimum=0.0))
        object.__setattr__(
            self, "attenuation", as_vector3(self.attenuation, "attenuation", nonzero=True, nonnegative=True)
        )
        if not isinstance(self.clamp, bool):
            raise TypeError(f"clamp must be a bool, got {self.clamp!r}")

    @property
    def radiance(self) -> tuple[float, float, float]:
        """``Il = color * intensity`` per channel."""
        return tuple(c * self.intensity for c in self.color)

    @property
    def attenuates(self) -> bool:
        """Whether ``fat`` can differ from 1 anywhere (False for ``(1, 0, 0)``)."""
        return self.attenuation != (1.0, 0.0, 0.0)


Light = Union[DirectionalLight, PointLight]


@dataclass(frozen=True)
class Camera:
    """VTK's camera model exactly.

    Parameters
    ----------
    position, focal_point, view_up : array_like, shape (3,)
        World coordinates of the eye and the point looked at, and the up direction
        (orthogonalised as VTK does; must not be parallel to the view direction).
    view_angle : float
        Vertical view angle in degrees, in (0, 180) (perspective projection).
    parallel_scale : float or None
        Half the image height in world units; if given, the projection is parallel
        and the viewer is at infinity (V constant, the course's assumption).
    clipping_range : (near, far) or None
        Distances from the eye; ``None`` fits the scene's bounds as VTK's reset does.

    Examples
    --------
    >>> cam = Camera(position=(0, 0, 5), focal_point=(0, 0, 0), view_up=(0, 1, 0))
    >>> cam.direction
    (0.0, 0.0, -1.0)
    """

    position: tuple[float, float, float]
    focal_point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    view_up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    view_angle: float = 30.0
    parallel_scale: float | None = None
    clipping_range: tuple[float, float] | None = None

    def __post_init__(self):
        object.__setattr__(self, "position", as_vector3(self.position, "position"))
        object.__setattr__(self, "focal_point", as_vector3(self.focal_point, "focal_point"))
        object.__setattr__(self, "view_up", as_vector3(self.view_up, "view_up", nonzero=True))
        angle = as_scalar(self.view_angle, "view_angle", minimum=0.0, exclusive=True)
        if angle >= 180:
            raise ValueError(f"view_angle must be in (0, 180) degrees, got {angle!r}")
        object.__setattr__(self, "view_angle", angle)
        if self.parallel_scale is not None:
            object.__setattr__(
                self, "parallel_scale", as_scalar(self.parallel_scale, "parallel_scale", minimum=0.0, exclusive=True)
            )
        if self.clipping_range is not None:
            try:
                near, far = (float(x) for x in self.clipping_range)
            except (TypeError, ValueError):
                raise ValueError(f"clipping_range must be (near, far), got {self.clipping_range!r}") from None
            if not (0 < near < far and np.isfinite(far)):
                raise ValueError(f"clipping_range must be (near, far) with 0 < near < far, got {self.clipping_range!r}")
            object.__setattr__(self, "clipping_range", (near, far))
        if self.position == self.focal_point:
            raise ValueError(f"position must differ from focal_point, both are {self.position}")
        try:
            camera_math.view_basis(self.position, self.focal_point, self.view_up)
        except ValueError as error:
            raise ValueError(f"view_up: {error}") from None

    @property
    def parallel(self) -> bool:
        """True for a parallel projection (viewer at infinity)."""
        return self.parallel_scale is not None

    @property
    def direction(self) -> tuple[float, float, float]:
        """Unit direction of projection, from the eye toward the focal point."""
        d = np.subtract(self.focal_point, self.position)
        return tuple(float(x) for x in d / np.linalg.norm(d))

    def view_matrix(self) -> np.ndarray:
        """World -> view 4x4 matrix (VTK's ``GetViewTransformMatrix``)."""
        return camera_math.view_matrix(self.position, self.focal_point, self.view_up)

    def projection_matrix(self, aspect: float, clipping_range: tuple[float, float]) -> np.ndarray:
        """View -> clip 4x4 matrix (VTK's ``GetProjectionTransformMatrix(aspect, -1, 1)``).

        Parameters
        ----------
        aspect : float
            Image width over height.
        clipping_range : (near, far)
            Distances of the near and far planes from the eye.

        Returns
        -------
        numpy.ndarray, shape (4, 4)
        """
        near, far = clipping_range
        return camera_math.projection_matrix(self.view_angle, aspect, near, far, self.parallel_scale)


NormalsRule = Literal["mean", "area", "angle"]


@dataclass(frozen=True, eq=False)
class Surface:
    """A mesh with a material.

    Parameters
    ----------
    mesh : pyvista.DataSet
        Any pyvista data set with a surface; polygons are triangulated on preparation.
        Never modified. If it carries active point normals they are used as given.
    material : Material
    normals : {"mean", "area", "angle"}
        How vertex normals are computed when the mesh has none: the plain mean of the
        adjacent unit face normals (the course's rule), area or angle weighted.
    weld : bool
        Merge coincident points (texture seams, as in spot.obj) before computing normals.
    feature_angle : float or None
        Degrees; if given, vertices on edges sharper than this are split so creases stay
        sharp (CAD meshes such as fandisk).
    name : str
        Label used in figures and reports.

    Examples
    --------
    >>> import pyvista as pv
    >>> s = Surface(pv.Sphere(), Material())
    >>> s.normals
    'mean'
    """

    mesh: pv.DataSet
    material: Material = field(default_factory=Material)
    normals: NormalsRule = "mean"
    weld: bool = False
    feature_angle: float | None = None
    name: str = "surface"

    def __post_init__(self):
        if not isinstance(self.mesh, pv.DataSet):
            raise TypeError(f"mesh must be a pyvista DataSet, got {type(self.mesh).__name__}")
        if self.mesh.n_points == 0 or self.mesh.n_cells == 0:
            raise ValueError(f"mesh must not be empty, got {self.mesh.n_points} points and {self.mesh.n_cells} cells")
        points = np.asarray(self.mesh.points)
        bad = ~np.isfinite(points).all(axis=1)
        if bad.any():
            raise ValueError(f"mesh has {int(bad.sum())} points with NaN or inf coordinates (first: point {int(np.argmax(bad))})")
        if not isinstance(self.material, Material):
            raise TypeError(f"material must be a Material, got {type(self.material).__name__}")
        as_choice(self.normals, "normals", ("mean", "area", "angle"))
        if self.feature_angle is not None:
            angle = as_scalar(self.feature_angle, "feature_angle", minimum=0.0)
            if angle > 180:
                raise ValueError(f"feature_angle must be in [0, 180] degrees, got {angle!r}")
            object.__setattr__(self, "feature_angle", angle)
        if not isinstance(self.weld, bool):
            raise TypeError(f"weld must be a bool, got {self.weld!r}")
        self.prepared  # noqa: B018 - validate the mesh now, not at first use

    @cached_property
    def prepared(self) -> PreparedMesh:
        """The mesh triangulated, welded, cleaned and with normals, computed once.

        Its ``report`` says what preparation changed. The input mesh is not modified;
        a later edit of it is not seen by this cached copy.
        """
        try:
            return prepare_mesh(self.mesh, normals=self.normals, weld=self.weld, feature_angle=self.feature_angle)
        except ValueError as error:
            raise ValueError(f"mesh of surface {self.name!r}: {error}") from None


@dataclass(frozen=True, eq=False)
class Scene:
    """Everything needed to shade and render one picture.

    Parameters
    ----------
    surfaces : sequence of Surface
    lights : sequence of DirectionalLight or PointLight
        May be empty (ambient only).
    camera : Camera
    ambient : array_like, shape (3,)
        The course's Ia, linear RGB.
    size : (W, H)
        Image width and height in pixels.
    background : array_like, shape (3,)
        Colour behind everything.
    shadows : bool or {"zpass", "zfail", "raycast"}
        Whether the picture should have shadows, and by which method: the course's
        shadow volumes counted from the eye (``"zpass"``, with the number of volumes
        containing the eye as the initial count; ``True`` means this), counted from
        the point away from the eye (``"zfail"``), or exact shadow rays
        (``"raycast"``); ``"stencil-zpass"`` and ``"stencil-zfail"`` rasterize the shadow
        polygons onto the depth buffer and count fragments like a stencil buffer (the
        course's algorithm as hardware runs it). The planner still skips them where
        nothing can be shadowed.

    Examples
    --------
    >>> import pyvista as pv
    >>> scene = Scene([Surface(pv.Sphere(), Material())], [DirectionalLight((0, 0, 1))],
    ...               Camera(position=(0, 0, 3)), size=(64, 48))
    >>> scene.aspect
    1.3333333333333333
    """

    surfaces: tuple[Surface, ...]
    lights: tuple[Light, ...]
    camera: Camera
    ambient: tuple[float, float, float] = (1.0, 1.0, 1.0)
    size: tuple[int, int] = (400, 300)
    background: tuple[float, float, float] = (0.0, 0.0, 0.0)
    shadows: bool | str = False

    def __post_init__(self):
        if self.shadows is True:
            object.__setattr__(self, "shadows", "zpass")
        if self.shadows is not False:
            as_choice(self.shadows, "shadows", ("zpass", "zfail", "raycast", "stencil-zpass", "stencil-zfail"))
        surfaces = (self.surfaces,) if isinstance(self.surfaces, Surface) else tuple(self.surfaces)
        if not surfaces:
            raise ValueError("surfaces must hold at least one Surface, got none")
        for i, surface in enumerate(surfaces):
            if not isinstance(surface, Surface):
                raise TypeError(f"surfaces[{i}] must be a Surface, got {type(surface).__name__}")
        if isinstance(self.lights, (DirectionalLight, PointLight)):
            lights = (self.lights,)
        else:
            try:
                lights = tuple(self.lights)
            except TypeError:
                raise TypeError(f"lights must be a sequence of lights (possibly empty), got {self.lights!r}") from None
        for i, light in enumerate(lights):
            if not isinstance(light, (DirectionalLight, PointLight)):
                raise TypeError(f"lights[{i}] must be a DirectionalLight or PointLight, got {type(light).__name__}")
        if not isinstance(self.camera, Camera):
            raise TypeError(f"camera must be a Camera, got {type(self.camera).__name__}")
        object.__setattr__(self, "surfaces", surfaces)
        object.__setattr__(self, "lights", lights)
        object.__setattr__(self, "ambient", as_vector3(self.ambient, "ambient", nonnegative=True))
        object.__setattr__(self, "background", as_vector3(self.background, "background", nonnegative=True))
        try:
            width, height = self.size
        except (TypeError, ValueError):
            raise ValueError(f"size must be (W, H), got {self.size!r}") from None
        if not all(isinstance(x, (int, np.integer)) and not isinstance(x, bool) and x > 0 for x in (width, height)):
            raise ValueError(f"size must be two positive integers (W, H), got {self.size!r}")
        object.__setattr__(self, "size", (int(width), int(height)))
        try:
            self.clipping_range()
        except ValueError as error:
            raise ValueError(f"camera at {self.camera.position} looking at {self.camera.focal_point}: {error}") from None

    @property
    def aspect(self) -> float:
        """Width / height."""
        return self.size[0] / self.size[1]

    def bounds_points(self) -> np.ndarray:
        """The 8 corners of each surface's bounding box, shape (8 * n_surfaces, 3)."""
        corners = []
        for surface in self.surfaces:
            x0, x1, y0, y1, z0, z1 = surface.mesh.bounds
            corners += [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]
        return np.array(corners, dtype=float)

    def clipping_range(self) -> tuple[float, float]:
        """The camera's clipping range, or one that fits the scene as VTK's reset does."""
        if self.camera.clipping_range is not None:
            return self.camera.clipping_range
        return camera_math.clipping_range(self.camera.view_matrix(), self.bounds_points())
