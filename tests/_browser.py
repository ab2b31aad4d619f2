"""Debian's Chromium driven by Playwright, for the browser tests (the docs site, ``shadekit view``).

Playwright cannot download its own browser here; Debian's ``chromium`` package is launched
through ``executable_path`` (``.ci/run`` installs it with apt-get when missing). Without it the
tests that need it skip, and say how to install it.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

CHROMIUM = os.environ.get("SHADEKIT_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
#: Headless, no sandbox (containers), no GPU, no calls home.
ARGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-dev-shm-usage",
        "--no-first-run")
#: WebGL without a GPU (vtk.js, trame).
WEBGL = ("--enable-unsafe-swiftshader",)


def launched(extra_args=()):
    """The browser for a fixture (``yield from launched()``): skips without Chromium, closed afterwards.

    Parameters
    ----------
    extra_args : sequence of str
        Added to :data:`ARGS` (e.g. :data:`WEBGL`).

    Yields
    ------
    playwright.sync_api.Browser
    """
    if not Path(CHROMIUM).is_file():
        pytest.skip(f"no Chromium at {CHROMIUM}: install Debian's package (apt-get install -y chromium) "
                    "or set SHADEKIT_CHROMIUM; .ci/run installs it")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=[*ARGS, *extra_args])
        try:
            yield browser
        finally:
            browser.close()
