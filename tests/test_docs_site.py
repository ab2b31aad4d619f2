"""The Sphinx site builds offline with -W, and its pages and pictures render in a real browser.

The site is built into a temporary folder from a copy of docs/ and gallery/ (so a
build here never touches the checkout's docs/_build), running one gallery script,
the Mach-band figure, whose picture is also on the index page: the pictures checked
are real, produced by the build. The other gallery pages are built with their code
(``SHADEKIT_DOCS_EXAMPLES``); .ci/run builds the whole site, every script run.

Pages are opened in headless Chromium (Debian's ``chromium`` package, driven by
Playwright; Playwright's own browser download is not used). Without a browser the test
skips and says how to install one.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from _browser import launched

ROOT = Path(__file__).resolve().parents[1]
GALLERY_PAGE = "gallery/01_shading/plot_mach_bands.html"


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The site, built offline with warnings as errors (about 40 s).

    ``SHADEKIT_DOCS_HTML=DIR`` names a site already built from this checkout with ``-W``
    (``.ci/run`` builds the whole site, every gallery script run, before the tests): its
    pages are checked instead of a partial build.
    """
    built = os.environ.get("SHADEKIT_DOCS_HTML")
    if built:
        assert (Path(built) / "index.html").is_file(), f"SHADEKIT_DOCS_HTML={built!r} holds no built site"
        return Path(built)
    pytest.importorskip("sphinx", reason="the docs extra is needed: python -m pip install '.[docs]'")
    source = tmp_path_factory.mktemp("site-source")
    ignore = shutil.ignore_patterns("_build", "api", "__pycache__")
    shutil.copytree(ROOT / "docs", source / "docs", ignore=shutil.ignore_patterns("_build", "api", "gallery",
                                                                                  "__pycache__"))
    shutil.copytree(ROOT / "gallery", source / "gallery", ignore=ignore)
    out = source / "html"
    env = dict(os.environ, SHADEKIT_DOCS_EXAMPLES=r"plot_mach_bands", VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow")
    result = subprocess.run([sys.executable, "-m", "sphinx", "-W", "-q", "-b", "html", "-d", str(source / "doctrees"),
                             str(source / "docs"), str(out)], env=env, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, f"sphinx -W failed:\n{result.stdout[-3000:]}\n{result.stderr[-6000:]}"
    return out


@pytest.fixture(scope="module")
def browser():
    yield from launched()


def open_page(browser, path: Path):
    """The page loaded from disk, with every request it made that was not a local file."""
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    remote, errors = [], []
    page.on("request", lambda request: None if request.url.startswith(("file:", "data:", "about:"))
            else remote.append(request.url))
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.goto(path.as_uri(), wait_until="load", timeout=60_000)
    page.wait_for_function("Array.from(document.images).every(img => img.complete)", timeout=30_000)
    return page, remote, errors


def images(page) -> list[dict]:
    return page.evaluate("""Array.from(document.images).map(img => ({
        src: img.getAttribute('src'), width: img.naturalWidth, height: img.naturalHeight,
        shown: img.getBoundingClientRect().width}))""")


def test_index_renders_with_its_pictures(site, browser, tmp_path):
    page, remote, errors = open_page(browser, site / "index.html")
    try:
        assert "shadekit" in page.title()
        text = page.inner_text("body")
        assert "Mach bands" in text and "API reference" in text and "Gallery" in text
        pictures = images(page)
        assert any("mach_bands" in p["src"] for p in pictures), pictures
        broken = [p["src"] for p in pictures if p["width"] == 0]
        assert not broken, f"pictures that did not load: {broken}"
        assert all(p["shown"] > 0 for p in pictures if "mach_bands" in p["src"])
        assert not remote, f"the page fetched remote resources: {remote}"
        assert not errors, errors
        page.screenshot(path=str(tmp_path / "index.png"), full_page=False)
    finally:
        page.close()


def test_gallery_page_shows_its_figure_and_code(site, browser, tmp_path):
    page, remote, errors = open_page(browser, site / GALLERY_PAGE)
    try:
        assert "Mach bands" in page.title()
        figures = [p for p in images(page) if "sphx_glr_plot_mach_bands" in p["src"]]
        assert figures, images(page)
        assert all(p["width"] >= 1000 and p["height"] >= 500 and p["shown"] > 100 for p in figures), figures
        assert "def perceived" in page.inner_text("div.highlight-Python >> nth=0") or \
            "def perceived" in page.inner_text("body")
        assert not remote, f"the page fetched remote resources: {remote}"
        assert not errors, errors
        page.screenshot(path=str(tmp_path / "gallery.png"), full_page=False)
    finally:
        page.close()
    # The gallery index shows the script's thumbnail.
    page, remote, _ = open_page(browser, site / "gallery" / "index.html")
    try:
        thumbnails = [p for p in images(page) if "thumb" in p["src"] and "mach_bands" in p["src"]]
        assert thumbnails and all(p["width"] > 0 for p in thumbnails), images(page)
        assert not remote, remote
    finally:
        page.close()


def test_every_public_name_has_an_api_page(site):
    import shadekit

    generated = site / "api" / "generated"
    missing = [name for name in shadekit.__all__ if name != "fields" and not (generated / f"shadekit.{name}.html").is_file()]
    assert not missing, missing
    assert (site / "api" / "shadekit_fields.html").is_file()
