"""Write the API reference pages from ``__all__`` (called by conf.py before every build).

Every name in ``shadekit.__all__`` and in the ``__all__`` of each public subpackage gets
one page (autosummary stubs). An object re-exported by several modules is documented
once, under the first module listed here, and referenced from the others, so no
object is described twice.
"""

from __future__ import annotations

import importlib
import inspect
import types
from pathlib import Path

#: The public modules, in the order of the reference (title, module, what it is).
MODULES = (
    ("shadekit", "The curated public API: scenes, shading, rendering, comparison."),
    ("shadekit.scene", "Frozen, validated scene description: materials, lights, camera, surfaces."),
    ("shadekit.scenes", "Ready-made scenes."),
    ("shadekit.plan", "The effect planner: which passes run in which order, each surface's terms and model, and why."),
    ("shadekit.pipeline", "render(): runs the plan's passes in order; the visibility pass."),
    ("shadekit.terms", "Which terms of the local model run on each surface (the planner's lower half)."),
    ("shadekit.shading.budget", "The accuracy budget: each model's expected error and cost, from the scene alone."),
    ("shadekit.shadows.visibility", "The visibility pass's opaque counts at any list of points."),
    ("shadekit.transparency.transmission", "Light through transparent surfaces: kt at every crossing."),
    ("shadekit.transparency.refraction", "Refraction: the float64 tracer and the refraction pass."),
    ("shadekit.bench.budget", "The accuracy budget against every fixed model, on an ellipsoid and a torus."),
    ("shadekit.lighting", "The local illumination model as pure array functions."),
    ("shadekit.raster", "shadekit's own rasterizer: fragments, layers, projection."),
    ("shadekit.shading", "The shade pass: flat, Gouraud and Phong fields."),
    ("shadekit.shadows", "Ray casting, shadow volumes, stencil counting, VTK's shadow maps."),
    ("shadekit.transparency", "Linear and Kay transparency, compositing, refraction."),
    ("shadekit.colors", "Colour models, interpolation, complements, the spectrum."),
    ("shadekit.colors.plots", "Figures of the colour models."),
    ("shadekit.compare", "VTK's shading beside shadekit's, with measured differences."),
    ("shadekit.vtkref", "The same scenes drawn by VTK's built-in shading."),
    ("shadekit.course_shader", "The course's models drawn by VTK's renderer through shader replacements."),
    ("shadekit.viewer", "``shadekit view``: the browser view where the light moves (trame)."),
    ("shadekit.plots", "Numpy images shown exactly, difference maps, panels."),
    ("shadekit.bench", "Accuracy against time."),
    ("shadekit.accessor", "The ``mesh.shadekit`` accessor on pyvista data sets."),
    ("shadekit.cli", "The ``shadekit`` command."),
    ("shadekit.limits", "The memory budget: a frame above it is refused before allocation."),
    ("shadekit.fields", "Names of the fields shadekit writes on pyvista data sets."),
)


def record_names() -> set[str]:
    """Regular expressions matching the documented dataclasses (for numpydoc's validation).

    Returns
    -------
    set of str
        ``r"\\.Name$"`` for every dataclass listed in a module's ``__all__``.
    """
    import dataclasses

    names = set()
    for module_name, _ in MODULES:
        module = importlib.import_module(module_name)
        for name in _public_names(module):
            obj = getattr(module, name)
            if isinstance(obj, type) and dataclasses.is_dataclass(obj):
                names.add(rf"\.{obj.__name__}$")
    return names


def _slug(module: str) -> str:
    return module.replace(".", "_")


def _public_names(module) -> list[str]:
    names = getattr(module, "__all__", None)
    if names is None:
        return []
    return list(names)


def write_api_pages(folder: Path) -> None:
    """Write ``folder/index.rst`` and one page per module of :data:`MODULES`.

    Parameters
    ----------
    folder : pathlib.Path
        Created if missing; its ``.rst`` files are rewritten only when they change,
        so an unchanged API does not trigger a rebuild.
    """
    folder.mkdir(parents=True, exist_ok=True)
    documented: dict[int, str] = {}  # id(object) -> the full name it is documented under
    pages = []
    for module_name, blurb in MODULES:
        module = importlib.import_module(module_name)
        title = f"``{module_name}``"
        lines = [title, "=" * len(title), "", f".. automodule:: {module_name}", "   :no-members:"]
        parent, _, leaf = module_name.rpartition(".")
        if parent and hasattr(importlib.import_module(parent), leaf) and not isinstance(
                getattr(importlib.import_module(parent), leaf), types.ModuleType):
            lines.append("   :no-index:")  # shadekit.compare and shadekit.plan are also functions
        lines += ["", blurb, ""]
        if module_name == "shadekit.fields":
            lines += [".. automodule:: shadekit.fields", "   :members:", "   :no-index:", ""]
        own, elsewhere, submodules = [], [], []
        for name in _public_names(module):
            obj = getattr(module, name)
            if isinstance(obj, types.ModuleType):
                submodules.append(obj.__name__)
                continue
            key = id(obj)
            # Plain data (numbers, strings, tuples) is documented where it is listed.
            shared = not isinstance(obj, (int, float, str, tuple, frozenset, dict, set))
            if shared and key in documented:
                elsewhere.append((name, documented[key]))
            else:
                own.append(name)
                if shared:
                    documented[key] = f"{module_name}.{name}"
        if own:
            lines += [f".. currentmodule:: {module_name}", "", ".. autosummary::", "   :toctree: generated",
                      "   :nosignatures:", ""]
            lines += [f"   {name}" for name in sorted(own, key=str.lower)]
            lines.append("")
        if elsewhere or submodules:
            lines += ["Also here, documented once elsewhere:", ""]
            lines += [f"- ``{name}``: :obj:`{target}`" for name, target in sorted(elsewhere, key=lambda x: x[0].lower())]
            lines += [f"- ``{sub.rsplit('.', 1)[-1]}``: :doc:`{_slug(sub)}`" for sub in submodules]
            lines.append("")
        _write(folder / f"{_slug(module_name)}.rst", "\n".join(lines))
        pages.append(_slug(module_name))
    index = ["API reference", "=============", "",
             "Generated from the docstrings: every name in ``shadekit.__all__`` and in the",
             "``__all__`` of each public subpackage.", "", ".. toctree::", "   :maxdepth: 1", ""]
    index += [f"   {page}" for page in pages]
    _write(folder / "index.rst", "\n".join(index) + "\n")


def _write(path: Path, text: str) -> None:
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)


if __name__ == "__main__":  # pragma: no cover
    write_api_pages(Path(inspect.getfile(write_api_pages)).parent / "api")
