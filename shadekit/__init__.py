"""shadekit: the classic illumination and shading algorithms, computed and measured
on real meshes, beside VTK's own rendering."""

import os as _os

# VTK would first try an X server (and print "bad X server connection"); off-screen EGL works here.
if not _os.environ.get("DISPLAY"):
    _os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

from shadekit._memory import keep_freed_memory as _keep_freed_memory  # noqa: E402

_keep_freed_memory()  # frame buffers reused, not faulted in afresh per render (see shadekit._memory)

from shadekit import fields  # noqa: E402
from shadekit.geometry.prepare import PreparationReport, PreparedMesh, prepare_mesh  # noqa: E402
from shadekit.lighting import Illumination, illuminate  # noqa: E402
from shadekit.plan import Plan, plan  # noqa: E402
from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface  # noqa: E402
from shadekit.scenes import default_scene, mesh_scene  # noqa: E402
from shadekit.shading import shade  # noqa: E402
from shadekit.raster import Fragments, rasterize  # noqa: E402
from shadekit.shading.fragment import Frame, shade_fragments  # noqa: E402
from shadekit.pipeline import render  # noqa: E402
from shadekit.vtkref import VTKFidelityWarning, vtk_render  # noqa: E402
from shadekit.compare import compare  # noqa: E402
from shadekit.shadows import pixel_shadows, shadow_volumes, vertex_shadow_mask  # noqa: E402
from shadekit import accessor as _accessor  # noqa: E402,F401  (registers mesh.shadekit)

__version__ = "0.1.0"

__all__ = [
    "Camera", "DirectionalLight", "Fragments", "Frame", "Illumination", "Material", "Plan", "PointLight", "PreparationReport",
    "PreparedMesh", "Scene", "Surface", "VTKFidelityWarning", "compare", "default_scene", "fields",
    "illuminate", "mesh_scene", "plan", "prepare_mesh", "pixel_shadows", "rasterize", "render", "shade", "shade_fragments",
    "shadow_volumes", "vertex_shadow_mask", "vtk_render",
]
