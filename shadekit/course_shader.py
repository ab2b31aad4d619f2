"""The course's shading models drawn by VTK's own renderer, through shader replacements.

VTK's OpenGL2 mapper lights every fragment with its own model (ARCHITECTURE.md, "What
VTK really computes"): its "Gouraud" is its Phong, its flat takes L and V per
fragment, its highlight is always Phong's ``(R·V)^n`` capped at ``n = 128`` and its
attenuation is unclamped. This module replaces VTK's lighting with the course's local
model, written once in GLSL as :func:`shadekit.shading.kernels._light_weights` writes
it in Python (the same guards, in the same order), and evaluated where each shading
model evaluates it:

- ``"flat"``: once per face, at the face centroid with the face normal turned toward
  the viewer there (shadekit's two-sided rule for flat). The mesh is exploded to one
  vertex per face corner so every corner can carry its face's centroid and normal as
  vertex attributes; the vertex shader lights the centroid and hands the colour on
  with the ``flat`` qualifier (no interpolation at all).
- ``"gouraud"``: the true Gouraud: the model evaluated per vertex in the vertex shader
  with the vertex normal, and a second time with the normal negated; the rasteriser
  interpolates both colours (perspective-correct, as shadekit's Gouraud) and the
  fragment shader keeps the one that matches ``gl_FrontFacing``.
- ``"phong"``: the model per fragment, normal interpolated and renormalised, flipped on
  back faces, with the course's lum gate, the clamped attenuation, several coloured
  lights and Blinn's ``(N·H)^n`` where the material asks for it.
- transparency: the fragment's alpha is ``1 - kt`` (constant ``kt``, or Kay's
  ``kt_min + (kt_max - kt_min)(1 - (1 - |Nz|)^m)`` from the fragment's unit normal in
  view space: the face normal for flat, the interpolated one otherwise), composited by
  VTK's depth peeling.

Everything is computed in world coordinates, so the actor's matrix must be the
identity (as for any mesh pyvista adds). The eye position and the viewing direction
are custom uniforms, taken from the scene's camera or refreshed from a renderer's
camera before each render, so the shading can follow an interactive camera. Lights and materials are written into
the shader source as constants: calling :func:`course_shading` again with another
scene replaces them (VTK recompiles the shader, a few milliseconds).

VTK writes the fragment's colour as given, with no gamma: the same linear encoding as
``Frame.to_uint8()`` (round to nearest, saturate).
"""

from __future__ import annotations

import numpy as np
import pyvista as pv
import vtk

from shadekit._validate import as_choice
from shadekit.lighting.model import SPECULAR_CUTOFF
from shadekit.plan import plan as make_plan
from shadekit.scene import Material, Scene, Surface
from shadekit.shading import kernels

__all__ = ["CENTROID_ATTRIBUTE", "MODELS", "NORMAL_ATTRIBUTE", "agreement", "course_mesh", "course_shader_code",
           "course_shading", "interior_pixels"]

#: Shading models the replacements draw.
MODELS = ("flat", "gouraud", "phong")
#: Point arrays of :func:`course_mesh` the vertex shader reads (world frame).
NORMAL_ATTRIBUTE, CENTROID_ATTRIBUTE = "sk_normal", "sk_centroid"

# --- GLSL -------------------------------------------------------------------------------------
# The local model, one light at one point: the two scalars (fat max(N·L, 0), fat lum (R·V)^n)
# that multiply the light's Il kd and Il ks. Line for line kernels._light_weights: dot products
# clamped to [-1, 1] (unit vectors in float32 can have |n|^2 = 1 + 4e-7), no light where L is
# undefined (the point at the light), the N·L > 0 gate before the highlight (the course's lum,
# else 0^0 = 1 leaks a highlight onto unlit points), cos^n set to 0 below SPECULAR_CUTOFF, the
# zero halfway vector where L + V = 0.
_MODEL_GLSL = """
const float SK_LOG_CUTOFF = {log_cutoff};
float skPower(float cosine, float shininess)
{{
  if (shininess == 0.0) return 1.0;
  if (cosine <= 0.0) return 0.0;
  float exponent = shininess * log(cosine);
  return exponent > SK_LOG_CUTOFF ? exp(exponent) : 0.0;
}}
vec2 skWeights(vec3 P, vec3 N, vec3 V, bool point, vec3 vector, vec3 coefficients, bool clampFat,
               float shininess, bool blinn, bool wantDiffuse, bool wantSpecular, bool wantAttenuation)
{{
  vec3 L;
  float fat = 1.0;
  if (point)
  {{
    L = vector - P;
    float distance = length(L);
    if (!(distance > 0.0)) return vec2(0.0);
    L = L * (1.0 / distance);
    float denominator = coefficients.x + coefficients.y * distance + coefficients.z * distance * distance;
    fat = denominator != 0.0 ? 1.0 / denominator : 1.0e38;
    if (clampFat) fat = min(fat, 1.0);
    if (!wantAttenuation) fat = fat > 0.0 ? 1.0 : 0.0;
  }}
  else
  {{
    L = vector;
  }}
  float nDotL = clamp(dot(N, L), -1.0, 1.0);
  if (!(nDotL > 0.0)) return vec2(0.0);
  float diffuse = wantDiffuse ? fat * nDotL : 0.0;
  float specular = 0.0;
  if (wantSpecular)
  {{
    float cosine;
    if (blinn)
    {{
      vec3 H = L + V;
      float h = length(H);
      H = h > 0.0 ? H * (1.0 / h) : vec3(0.0);
      cosine = clamp(dot(N, H), -1.0, 1.0);
    }}
    else
    {{
      vec3 R = 2.0 * N * nDotL - L;
      cosine = clamp(dot(R, V), -1.0, 1.0);
    }}
    specular = fat * skPower(clamp(cosine, 0.0, 1.0), shininess);
  }}
  return vec2(diffuse, specular);
}}
// V at P: normalize(eye - P) for a perspective camera, the constant V of a viewer at
// infinity for a parallel one (shadekit's _view; VTK itself always uses eye - P).
vec3 skView(vec3 P)
{{
  if (sk_parallel != 0) return sk_view;
  vec3 V = sk_eye - P;
  float v = length(V);
  return v > 0.0 ? V * (1.0 / v) : vec3(0.0);
}}
// The colour at one sample: ambient + sum over lights of Il (kd dw + ks sw), unclamped.
vec3 skShade(vec3 P, vec3 N)
{{
  vec3 V = skView(P);
  vec3 diffuse = vec3(0.0);
  vec3 specular = vec3(0.0);
  vec2 w;
{lights}
  return SK_AMBIENT + diffuse * SK_KD + specular * SK_KS;
}}
"""

# One light's call: constants written in (kind, vector, attenuation, clamp, Il).
_LIGHT_GLSL = """  w = skWeights(P, N, V, {point}, vec3({vector}), vec3({coefficients}), {clamp}, SK_SHININESS, SK_BLINN,
                SK_DIFFUSE, SK_SPECULAR, SK_ATTENUATION);
  diffuse += w.x * vec3({radiance});
  specular += w.y * vec3({radiance});
"""

# Material constants (one surface: one actor).
_MATERIAL_GLSL = """const vec3 SK_AMBIENT = vec3({ambient});
const vec3 SK_KD = vec3({kd});
const vec3 SK_KS = vec3({ks});
const float SK_SHININESS = {shininess};
const bool SK_BLINN = {blinn};
const bool SK_DIFFUSE = {want_diffuse};
const bool SK_SPECULAR = {want_specular};
const bool SK_ATTENUATION = {want_attenuation};
"""

# Transmission of a fragment: the constant kt, or Kay's from |Nz| of the unit normal in view
# space (z toward the viewer: sk_view is the world direction of the view's +z), |Nz| clamped to
# [0, 1] as shadekit.transparency.kay does (back faces have Nz < 0).
_KT_GLSL = """float skKt(vec3 N)
{{
  {body}
}}
"""

# Vertex shader: declarations. sk_normal / sk_centroid are the mesh's point arrays (world
# frame, identity actor matrix), mapped by course_shading; the outputs are this module's own
# varyings, so VTK's lighting inputs are left as they are (and unused).
_VS_DEC = """//VTK::Normal::Dec
in vec3 sk_normal;
{centroid_in}
out vec3 skPositionVSOutput;
out vec3 skNormalVSOutput;
{model_out}
{model_glsl}
"""

_VS_IMPL = {
    # Gouraud: the model at the vertex, with its normal and negated (back faces), both passed on.
    "gouraud": """  skFrontVSOutput = skShade(vertexMC.xyz, sk_normal);
  skBackVSOutput = skShade(vertexMC.xyz, -sk_normal);
""",
    # Flat: the model at the face centroid with the face normal, turned toward V there.
    "flat": """  {
    vec3 faceNormal = sk_normal;
    if (dot(faceNormal, skView(sk_centroid)) < 0.0) faceNormal = -faceNormal;
    skFlatVSOutput = skShade(sk_centroid, faceNormal);
  }
""",
    "phong": "",
}
_VS_OUT = {
    "gouraud": "out vec3 skFrontVSOutput;\nout vec3 skBackVSOutput;",
    "flat": "flat out vec3 skFlatVSOutput;",
    "phong": "",
}
_FS_IN = {
    "gouraud": "in vec3 skFrontVSOutput;\nin vec3 skBackVSOutput;",
    "flat": "flat in vec3 skFlatVSOutput;",
    "phong": "",
}

# Fragment shader: the colour where the model put it, alpha 1 - kt, written as the fragment's
# output in place of VTK's lighting (nothing of VTK's model remains; no gamma is applied).
_FS_IMPL = {
    "gouraud": "  vec3 skColor = gl_FrontFacing ? skFrontVSOutput : skBackVSOutput;\n",
    "flat": "  vec3 skColor = skFlatVSOutput;\n",
    "phong": """  vec3 skColor;
  {
    vec3 N = skNormalVSOutput;
    float n = length(N);
    N = n > 0.0 ? N * ((gl_FrontFacing ? 1.0 : -1.0) / n) : vec3(0.0);  // two-sided; none: ambient only
    skColor = skShade(skPositionVSOutput, N);
  }
""",
}


def _f(x) -> str:
    """A GLSL float literal with every digit of ``x`` (float32 rounds it once, on compile)."""
    value = float(x)
    if not np.isfinite(value):
        raise ValueError(f"cannot write {value!r} into GLSL")
    return repr(value) if ("." in repr(value) or "e" in repr(value)) else repr(value) + ".0"


def _v(values) -> str:
    return ", ".join(_f(x) for x in values)


def _b(flag) -> str:
    return "true" if flag else "false"


def _kt_body(material: Material) -> str:
    if material.kay:
        return ("float nz = clamp(abs(dot(N, sk_view)), 0.0, 1.0);\n"
                f"  return {_f(material.kt_min)} + ({_f(material.kt_max)} - {_f(material.kt_min)})"
                f" * (1.0 - pow(1.0 - nz, {_f(material.kay_exponent)}));")
    return f"return {_f(material.kt)};"


def course_shader_code(scene: Scene, surface: int = 0, model: str = "phong") -> dict[str, str]:
    """The GLSL that makes VTK draw one surface of ``scene`` with the course's ``model``.

    Parameters
    ----------
    scene : Scene
        Gives the lights, the ambient Ia and the surface's material (and, through
        :func:`shadekit.plan`, the terms that run: the same switches shadekit's kernels get).
    surface : int
        Index into ``scene.surfaces``.
    model : {"flat", "gouraud", "phong"}

    Returns
    -------
    dict of str to str
        ``"vertex_dec"``, ``"vertex_impl"``, ``"fragment_dec"``, ``"fragment_impl"``: the
        texts that replace VTK's ``//VTK::Normal::Dec`` (vertex and fragment shader),
        ``//VTK::Normal::Impl`` (vertex shader, after VTK's own) and
        ``//VTK::Light::Impl`` (fragment shader, in place of VTK's lighting).

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> code = course_shader_code(default_scene((40, 30)), 0, "gouraud")
    >>> "skShade(vertexMC.xyz, -sk_normal)" in code["vertex_impl"]
    True
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    as_choice(model, "model", MODELS)
    if not isinstance(surface, (int, np.integer)) or isinstance(surface, bool) or not 0 <= surface < len(scene.surfaces):
        raise ValueError(f"surface must index scene.surfaces (0 .. {len(scene.surfaces) - 1}), got {surface!r}")
    terms = make_plan(scene).surfaces[surface].terms
    ambient, kd, ks, shininess, blinn, flags = kernels.pack_material(scene.surfaces[surface].material, scene.ambient,
                                                                     terms)
    kind, vector, radiance, coefficients, clamp = kernels.pack_lights(scene.lights)
    lit = bool(flags[0] or flags[1])
    lights = "".join(_LIGHT_GLSL.format(point=_b(k == 1), vector=_v(vec), coefficients=_v(c), clamp=_b(cl),
                                        radiance=_v(r))
                     for k, vec, r, c, cl in zip(kind, vector, radiance, coefficients, clamp)) if lit else ""
    model_glsl = (_MATERIAL_GLSL.format(ambient=_v(ambient), kd=_v(kd), ks=_v(ks), shininess=_f(shininess),
                                        blinn=_b(blinn), want_diffuse=_b(flags[0]), want_specular=_b(flags[1]),
                                        want_attenuation=_b(flags[2]))
                  + _MODEL_GLSL.format(log_cutoff=_f(np.log(SPECULAR_CUTOFF)), lights=lights)
                  + _KT_GLSL.format(body=_kt_body(scene.surfaces[surface].material)))
    centroid_in = f"in vec3 {CENTROID_ATTRIBUTE};" if model == "flat" else ""
    vertex_dec = _VS_DEC.format(centroid_in=centroid_in, model_out=_VS_OUT[model], model_glsl=model_glsl)
    vertex_impl = ("//VTK::Normal::Impl\n  skPositionVSOutput = vertexMC.xyz;\n  skNormalVSOutput = sk_normal;\n"
                   + _VS_IMPL[model])
    fragment_dec = ("//VTK::Normal::Dec\nin vec3 skPositionVSOutput;\nin vec3 skNormalVSOutput;\n"
                    + _FS_IN[model] + "\n" + model_glsl)
    # Kay's normal: skNormalVSOutput is the face normal for flat (the same at every corner) and the
    # interpolated vertex normal otherwise, renormalised here.
    fragment_impl = (_FS_IMPL[model]
                     + "  {\n    vec3 ktN = skNormalVSOutput;\n    float ktn = length(ktN);\n"
                       "    ktN = ktn > 0.0 ? ktN * (1.0 / ktn) : vec3(0.0);\n"
                       "    gl_FragData[0] = vec4(skColor, 1.0 - skKt(ktN));\n  }\n")
    return {"vertex_dec": vertex_dec, "vertex_impl": vertex_impl, "fragment_dec": fragment_dec,
            "fragment_impl": fragment_impl}


def course_mesh(surface: Surface, model: str = "phong") -> pv.PolyData:
    """The prepared mesh of ``surface`` with the point arrays the course's shaders read.

    Parameters
    ----------
    surface : Surface
    model : {"flat", "gouraud", "phong"}
        Flat explodes the mesh (3 points per triangle, shape (3 m, 3)) so each corner
        carries its face's normal (``sk_normal``) and centroid (``sk_centroid``), world
        frame; the others keep the shared vertices with the vertex normals (``sk_normal``).

    Returns
    -------
    pyvista.PolyData
        A new triangle mesh; no active normals (VTK's own lighting inputs are not used).

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Material, Surface
    >>> mesh = course_mesh(Surface(pv.Sphere(theta_resolution=8, phi_resolution=6), Material()), "flat")
    >>> mesh.n_points == 3 * mesh.n_cells, sorted(mesh.point_data.keys())
    (True, ['sk_centroid', 'sk_normal'])
    """
    if not isinstance(surface, Surface):
        raise TypeError(f"surface must be a Surface, got {type(surface).__name__}")
    as_choice(model, "model", MODELS)
    prepared = surface.prepared
    triangles = np.asarray(prepared.triangles, np.int64)
    m = len(triangles)
    if model == "flat":
        points = np.asarray(prepared.points, float)[triangles].reshape(-1, 3)
        faces = np.column_stack([np.full(m, 3), np.arange(3 * m).reshape(m, 3)]).ravel()
        mesh = pv.PolyData(points, faces=faces)
        mesh.point_data[NORMAL_ATTRIBUTE] = np.repeat(np.asarray(prepared.face_normals, float), 3, axis=0)
        mesh.point_data[CENTROID_ATTRIBUTE] = np.repeat(np.asarray(prepared.face_centroids, float), 3, axis=0)
    else:
        faces = np.column_stack([np.full(m, 3), triangles]).ravel()
        mesh = pv.PolyData(np.asarray(prepared.points, float), faces=faces)
        mesh.point_data[NORMAL_ATTRIBUTE] = np.asarray(prepared.vertex_normals, float)
    return mesh


#: id(actor) -> (renderer, observer tag) of the camera observers course_shading installed.
_CAMERA_OBSERVERS: dict[int, tuple] = {}


def _camera_uniforms(actor: vtk.vtkActor, camera: vtk.vtkCamera) -> None:
    """Eye position, the world direction of the view's +z, and parallel or not, as the shaders' uniforms."""
    position = np.array(camera.GetPosition(), float)
    toward_viewer = position - np.array(camera.GetFocalPoint(), float)
    toward_viewer /= np.linalg.norm(toward_viewer)
    properties = actor.GetShaderProperty()
    for uniforms in (properties.GetVertexCustomUniforms(), properties.GetFragmentCustomUniforms()):
        uniforms.SetUniform3f("sk_eye", list(position))
        uniforms.SetUniform3f("sk_view", list(toward_viewer))
        uniforms.SetUniformi("sk_parallel", int(camera.GetParallelProjection()))


def course_shading(actor: vtk.vtkActor, scene: Scene, model: str = "phong", *, surface: int = 0,
                   renderer: vtk.vtkRenderer | None = None) -> vtk.vtkActor:
    """Make VTK draw ``actor`` with the course's ``model`` under ``scene``'s lights and material.

    The actor's mapper must draw :func:`course_mesh` of the surface (or any triangle
    mesh with a ``sk_normal`` point array, and ``sk_centroid`` for flat, in world
    coordinates; pyvista's ``add_mesh`` does not pass such arrays on: use
    ``mesh.shadekit.course_shading(actor, scene)``, which sets the mapper's input). The replacements of :func:`course_shader_code` are installed (any
    earlier ones cleared), the arrays mapped to the vertex shader's attributes, and
    the eye position refreshed from the renderer's camera each time the mapper draws,
    so the actor can be turned in an interactive window. A transparent material makes
    the actor translucent (alpha ``1 - kt``); enable depth peeling on the renderer for
    depth-ordered compositing.

    Parameters
    ----------
    actor : vtk.vtkActor
        With an identity matrix (the shaders work in world coordinates). Another
        mapper than a ``vtkOpenGLPolyDataMapper`` (pyvista's ``add_mesh`` gives a
        ``vtkDataSetMapper``) is replaced by one drawing the same input.
    scene : Scene
        Lights, ambient and the material of ``scene.surfaces[surface]``.
    model : {"flat", "gouraud", "phong"}
    surface : int, keyword-only
        Which surface's material.
    renderer : vtk.vtkRenderer or None, keyword-only
        The renderer that draws the actor (``plotter.renderer``): V then follows its
        camera. None: V from ``scene.camera`` (fixed).

    Returns
    -------
    vtk.vtkActor
        ``actor``, modified in place.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> mapper = vtk.vtkPolyDataMapper()
    >>> mapper.SetInputData(course_mesh(scene.surfaces[0], "gouraud"))
    >>> actor = vtk.vtkActor()
    >>> actor.SetMapper(mapper)
    >>> plotter = pv.Plotter(off_screen=True, window_size=(40, 30))
    >>> _ = plotter.add_actor(course_shading(actor, scene, "gouraud"))
    >>> plotter.screenshot(return_img=True).shape
    (30, 40, 3)
    >>> plotter.close()
    """
    if not isinstance(actor, vtk.vtkActor):
        raise TypeError(f"actor must be a vtkActor, got {type(actor).__name__}")
    mapper = actor.GetMapper()
    data = None if mapper is None or mapper.GetInput() is None else pv.wrap(mapper.GetInput())
    code = course_shader_code(scene, surface, model)
    needed = (NORMAL_ATTRIBUTE, CENTROID_ATTRIBUTE) if model == "flat" else (NORMAL_ATTRIBUTE,)
    if data is None or any(name not in data.point_data for name in needed):
        raise ValueError(f"actor's mapper must draw a mesh with point arrays {needed} (see course_mesh); "
                         f"it has {[] if data is None else list(data.point_data.keys())}")
    if not isinstance(mapper, vtk.vtkOpenGLPolyDataMapper):  # pyvista's add_mesh gives a vtkDataSetMapper
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(data if isinstance(data, pv.PolyData) else data.extract_surface(algorithm=None))
        actor.SetMapper(mapper)
    mapper.ScalarVisibilityOff()
    # VTK shifts and scales vertex coordinates far from the origin before upload (and folds the
    # inverse into its matrices); the shaders read vertexMC as world coordinates, so not here.
    mapper.SetVBOShiftScaleMethod(vtk.vtkPolyDataMapper.DISABLE_SHIFT_SCALE)
    mapper.RemoveAllVertexAttributeMappings()
    for name in needed:
        mapper.MapDataArrayToVertexAttribute(name, name, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, -1)
    properties = actor.GetShaderProperty()
    properties.ClearAllShaderReplacements()
    properties.AddVertexShaderReplacement("//VTK::Normal::Dec", True, code["vertex_dec"], False)
    properties.AddVertexShaderReplacement("//VTK::Normal::Impl", True, code["vertex_impl"], False)
    properties.AddFragmentShaderReplacement("//VTK::Normal::Dec", True, code["fragment_dec"], False)
    properties.AddFragmentShaderReplacement("//VTK::Light::Impl", True, code["fragment_impl"], False)
    if scene.surfaces[surface].material.transparent:
        actor.ForceTranslucentOn()
    else:
        actor.ForceTranslucentOff()
        actor.ForceOpaqueOn()
    camera = vtk.vtkCamera()
    camera.SetPosition(*scene.camera.position)
    camera.SetFocalPoint(*scene.camera.focal_point)
    camera.SetParallelProjection(scene.camera.parallel)
    _camera_uniforms(actor, camera)
    if renderer is not None and not isinstance(renderer, vtk.vtkRenderer):
        raise TypeError(f"renderer must be a vtkRenderer or None, got {type(renderer).__name__}")
    earlier = _CAMERA_OBSERVERS.pop(id(actor), None)  # shading the actor again: one observer, not two
    if earlier is not None:
        earlier[0].RemoveObserver(earlier[1])
    if renderer is not None:
        # Before each render of the renderer: the eye of its camera, as it is now.
        tag = renderer.AddObserver(vtk.vtkCommand.StartEvent, lambda caller, event: _camera_uniforms(
            actor, caller.GetActiveCamera()))
        _CAMERA_OBSERVERS[id(actor)] = (renderer, tag)
    return actor


def interior_pixels(covered, surface_id) -> np.ndarray:
    """Pixels whose 3 x 3 neighbourhood is covered and shows one surface (the agreement's domain).

    A silhouette pixel is half inside a triangle and VTK and shadekit may decide it
    differently (and a pixel where two surfaces meet may show either); interior
    pixels have all eight neighbours covered by the same surface, so both renderers
    certainly shade the same surface there. Face boundaries inside a surface are kept.

    Parameters
    ----------
    covered : array_like of bool, shape (H, W)
        Covered in every render compared (e.g. shadekit's coverage and VTK's).
    surface_id : array_like of int, shape (H, W)
        The surface each pixel shows (-1: none), e.g. ``Frame.surface_id``.

    Returns
    -------
    numpy.ndarray of bool, shape (H, W)
        False on the image border.

    Examples
    --------
    >>> covered = np.ones((4, 5), bool)
    >>> interior_pixels(covered, np.zeros((4, 5), int)).sum()
    np.int64(6)
    """
    covered = np.asarray(covered, bool)
    surface_id = np.asarray(surface_id)
    if covered.ndim != 2 or surface_id.shape != covered.shape:
        raise ValueError(f"covered and surface_id must be (H, W) arrays of one shape, got {covered.shape} and "
                         f"{surface_id.shape}")
    height, width = covered.shape
    inside = np.zeros_like(covered)
    if height < 3 or width < 3:
        return inside
    centre = surface_id[1:-1, 1:-1]
    keep = covered[1:-1, 1:-1] & (centre >= 0)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            keep &= covered[1 + dy:height - 1 + dy, 1 + dx:width - 1 + dx]
            keep &= surface_id[1 + dy:height - 1 + dy, 1 + dx:width - 1 + dx] == centre
    inside[1:-1, 1:-1] = keep
    return inside


def agreement(first, second, where) -> dict:
    """How far two uint8 pictures are apart on the pixels ``where``: the distribution of the differences.

    The statistics of :func:`shadekit.compare.difference_stats` (same keys and
    rounding), computed from the histogram, which is returned too. This module sits
    below :mod:`shadekit.vtkref` (which draws ``shader="course"`` with it), so it does
    not import :mod:`shadekit.compare`.

    Parameters
    ----------
    first, second : array_like of uint8, shape (H, W, 3)
    where : array_like of bool, shape (H, W)
        E.g. :func:`interior_pixels`.

    Returns
    -------
    dict
        ``pixels`` (how many compared), ``max`` and ``mean`` (largest channel
        difference, grey levels), ``within_1`` (share at most 1 level apart) and
        ``histogram`` (pixels at 0, 1, 2, ... levels, up to ``max``).

    Examples
    --------
    >>> a = np.zeros((2, 2, 3), np.uint8); b = a.copy(); b[0, 0] = 2
    >>> agreement(a, b, np.ones((2, 2), bool))
    {'pixels': 4, 'max': 2, 'mean': 0.5, 'within_1': 0.75, 'histogram': [3, 0, 1]}
    """
    first, second = np.asarray(first), np.asarray(second)
    where = np.asarray(where, bool)
    if first.shape != second.shape or first.shape[:2] != where.shape or first.shape[-1:] != (3,):
        raise ValueError(f"first and second must be (H, W, 3) and where (H, W), got {first.shape}, {second.shape} and "
                         f"{where.shape}")
    if not where.any():
        raise ValueError("where selects no pixel")
    histogram = np.bincount(np.abs(first.astype(np.int64) - second.astype(np.int64)).max(axis=-1)[where])
    pixels = int(histogram.sum())
    return {"pixels": pixels, "max": len(histogram) - 1,
            "mean": round(float(histogram @ np.arange(len(histogram)) / pixels), 4),
            "within_1": round(float(histogram[:2].sum() / pixels), 6), "histogram": histogram.tolist()}
