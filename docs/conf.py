"""Sphinx configuration of the shadekit site (builds offline: no intersphinx, no remote assets).

Build it with ``python -m pip install ".[docs]" && python -m sphinx -W -b html docs docs/_build/html``.
Every gallery script runs and its pictures (the PNGs it writes) go on its page. The API
reference is generated from ``__all__`` of ``shadekit`` and its public subpackages, so every
public name has a page. ``SHADEKIT_DOCS_EXAMPLES`` (a regular expression on the script's
path) runs only the matching gallery scripts; the others become pages with their code only.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS))  # _gallery_hooks

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import pyvista  # noqa: E402

pyvista.OFF_SCREEN = True
pyvista.BUILDING_GALLERY = True
pyvista.set_plot_theme("document_build")
pyvista.set_jupyter_backend(None)

import shadekit  # noqa: E402
from _api_pages import record_names, write_api_pages  # noqa: E402

project = "shadekit"
author = "the shadekit authors"
copyright = "the shadekit authors, BSD-3-Clause"  # noqa: A001
release = version = shadekit.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "**.ipynb_checkpoints", "gallery/**/*.py", "gallery/**/*.ipynb",
                    "gallery/**/*.zip", "gallery/**/*.json", "gallery/**/*.md5"]
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath"]

# API reference: one page per public name, written from the modules' __all__ before the build.
write_api_pages(DOCS / "api")
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": False}
autodoc_typehints = "none"  # the numpydoc Parameters sections say the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_attributes_as_param_list = False
# Checked on every documented object; a failure is a warning, and -W makes it an error:
# every public object has a docstring (GL08), which names every parameter (PR01) and no
# parameter that does not exist (PR02). Style checks (capitals, full stops, the Returns
# line) are left to review: the project writes "mesh : pyvista.DataSet" lines its own way.
numpydoc_validation_checks = {"GL08", "PR01", "PR02"}
numpydoc_validation_exclude = {r"\.__init__$", r"\.__post_init__$", r"\.__repr__$", r"\.__str__$"}
# Records (dataclasses) document their fields in prose or as attributes, not as constructor
# parameters: PR01 would ask for a Parameters section repeating each field.
numpydoc_validation_exclude |= record_names()
# Being rewritten in the same checkout by the rasterizer work (issue 14): shadekit.raster and
# shadekit.geometry are not edited from here. Remove these once their docstrings name every
# parameter.
numpydoc_validation_exclude |= {r"\.Fragments\.pixels_of$", r"\.LayeredFragments\.from_layers$",
                                r"\.PreparationReport\.as_dict$",
                                # shadekit/shadows/rays.py is being deduplicated (issue 15)
                                r"\.BVH\.locate$", r"\.RayHits\.points$"}

# Gallery: every script in gallery/ a page; the PNGs each script writes are its pictures.
sphinx_gallery_conf = {
    "examples_dirs": ["../gallery"],
    "gallery_dirs": ["gallery"],
    "filename_pattern": os.environ.get("SHADEKIT_DOCS_EXAMPLES", r"/plot_"),
    "image_scrapers": ("_gallery_hooks.png_scraper",),
    "reset_modules": ("_gallery_hooks.reset",),
    "abort_on_example_error": True,
    "write_computation_times": False,
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": False,
}

html_theme = "pydata_sphinx_theme"
html_title = f"shadekit {release}"
html_static_path = ["_static"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "navbar_end": ["navbar-icon-links"],  # no theme switcher script fetching anything
    "icon_links": [],
}
html_show_sourcelink = False
html_last_updated_fmt = None
