"""``shadekit view`` (issue 12): the trame app driven in Debian's Chromium with Playwright.

The app runs as ``python -m shadekit.cli view`` on a free loopback port; the test waits
for both pictures, moves the light through its control and by a drag on shadekit's
picture, and checks that shadekit's picture changes. The server is stopped with
SIGINT (Ctrl-C) in a fixture's ``finally`` and killed if it does not stop in time.
Without Chromium (``.ci/run`` installs it with apt-get) the browser test skips.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from _browser import WEBGL, launched

from shadekit import rasterize, render
from shadekit.viewer import ViewerModel, ViewerState, viewer_models

SIZE = (240, 180)
START_TIMEOUT = 90.0
STOP_TIMEOUT = 20.0


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def own_address() -> str | None:
    """This machine's address on its default route (a UDP connect sends nothing), or None if it has only loopback."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        try:
            probe.connect(("10.255.255.255", 1))
        except OSError:
            return None
        address = probe.getsockname()[0]
    return None if address.startswith("127.") or address == "0.0.0.0" else address


@pytest.fixture
def server(tmp_path):
    """The app on a free loopback port, one per test (no test depends on another's); always stopped
    (Ctrl-C, then kill) when the test ends."""
    port = free_port()
    log = tmp_path / "server.log"
    env = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow")
    with open(log, "w") as out:
        process = subprocess.Popen([sys.executable, "-m", "shadekit.cli", "view", "--port", str(port), "--size",
                                    str(SIZE[0]), str(SIZE[1])], stdout=out, stderr=subprocess.STDOUT, env=env)
    try:
        deadline = time.monotonic() + START_TIMEOUT
        while True:
            if process.poll() is not None:
                pytest.fail(f"shadekit view exited with {process.returncode}: {log.read_text()[-2000:]}")
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
                break
            except OSError:
                if time.monotonic() > deadline:
                    pytest.fail(f"shadekit view did not listen on port {port} within {START_TIMEOUT:g} s")
                time.sleep(0.25)
        yield {"url": f"http://127.0.0.1:{port}/", "process": process, "log": log, "port": port}
    finally:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
            try:
                process.wait(STOP_TIMEOUT)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait(STOP_TIMEOUT)


@pytest.fixture(scope="module")
def browser():
    yield from launched(WEBGL)


def shown(page, selector: str) -> dict:
    """What the page shows of one picture: its source, its natural and its shown size."""
    return page.eval_on_selector(selector, "e => ({src: e.src, natural: [e.naturalWidth, e.naturalHeight], "
                                           "box: [e.getBoundingClientRect().width, e.getBoundingClientRect().height]})")


def test_browser_shows_both_pictures_and_the_light_moves(server, browser, tmp_path):
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.set_default_timeout(30_000)
    try:
        page.goto(server["url"])
        for selector in ("#vtk-picture", "#shadekit-picture", "#difference-picture"):
            page.wait_for_selector(f"{selector}[src^='data:image/png']")
        page.screenshot(path=tmp_path / "before.png")
        vtk_picture, before = shown(page, "#vtk-picture"), shown(page, "#shadekit-picture")
        for picture in (vtk_picture, before):
            assert picture["natural"] == list(SIZE) and min(picture["box"]) > 0
        assert page.get_by_text("light", exact=True).is_visible()
        assert "within 1 level" in page.inner_text("#numbers")
        pixels_before = page.locator("#shadekit-picture").screenshot()

        azimuth = page.locator("[role=slider]").first  # "light azimuth (deg)", the light's first control
        start_value = azimuth.get_attribute("aria-valuenow")
        azimuth.focus()
        for _ in range(40):
            page.keyboard.press("ArrowRight")
        assert azimuth.get_attribute("aria-valuenow") != start_value
        page.wait_for_function("s => document.querySelector('#shadekit-picture').src !== s", arg=before["src"])
        page.wait_for_timeout(300)
        page.screenshot(path=tmp_path / "after.png")
        moved = shown(page, "#shadekit-picture")
        assert moved["src"] != before["src"]
        assert page.locator("#shadekit-picture").screenshot() != pixels_before

        box = page.locator("#shadekit-picture").bounding_box()  # a drag puts the light where the pointer is
        page.mouse.move(box["x"] + 0.2 * box["width"], box["y"] + 0.8 * box["height"])
        page.mouse.down()
        page.mouse.move(box["x"] + 0.1 * box["width"], box["y"] + 0.9 * box["height"], steps=3)
        page.mouse.up()
        page.wait_for_function("s => document.querySelector('#shadekit-picture').src !== s", arg=moved["src"])

        view = page.locator("#course-view")  # the course's shaders in VTK's renderer turn with the mouse
        box = view.bounding_box()
        still = view.screenshot()
        page.mouse.move(box["x"] + 0.5 * box["width"], box["y"] + 0.5 * box["height"])
        page.mouse.down()
        page.mouse.move(box["x"] + 0.8 * box["width"], box["y"] + 0.6 * box["height"], steps=6)
        page.mouse.up()
        page.wait_for_timeout(1000)
        assert view.screenshot() != still
    finally:
        page.close()
    assert (tmp_path / "before.png").stat().st_size > 0 and (tmp_path / "after.png").stat().st_size > 0


def test_server_binds_loopback_and_stops_on_ctrl_c(server):
    if (outside := own_address()) is not None:  # the machine's own address: nothing listens there
        with pytest.raises(OSError):
            socket.create_connection((outside, server["port"]), timeout=2).close()
    process = server["process"]
    process.send_signal(signal.SIGINT)
    process.wait(STOP_TIMEOUT)
    assert process.returncode == 0, server["log"].read_text()[-2000:]
    assert "shadekit view: stopped" in server["log"].read_text()


def test_viewer_model_reshades_the_same_pixels_as_rendering_again():
    viewer = ViewerModel(size=(80, 60))
    try:
        state = ViewerState(model="gouraud", azimuth=-40.0, elevation=10.0, ks=0.5, shininess=60.0)
        update = viewer.update(state)
        assert update.reshaded
        np.testing.assert_array_equal(update.shadekit, render(viewer.scene(state), "gouraud").to_uint8())
        assert rasterize(viewer.base).face_id.tolist() == viewer.fragments.face_id.tolist()
        phong = viewer.update(ViewerState(model="phong"))
        assert phong.stats["max"] <= 1  # VTK's Phong is shadekit's Phong
        assert viewer.update(ViewerState(model="gouraud")).stats["max"] > 5  # VTK's "Gouraud" is not
        if "auto" in viewer_models():  # the planner's budgeted model per surface
            auto = viewer.update(ViewerState(model="auto"))
            assert auto.reshaded and auto.stats["pixels"] > 0
            assert set(viewer.surface_models(ViewerState(model="auto"))) <= {"flat", "gouraud", "phong"}
        with pytest.raises(ValueError, match="kt"):
            ViewerState(kt=1.0)
        with pytest.raises(ValueError, match="model"):
            ViewerState(model="toon")
    finally:
        viewer.close()


def test_view_command_refuses_a_bad_port_and_a_missing_mesh():
    from shadekit.cli import main

    with pytest.raises(SystemExit, match="shadekit view: --port"):
        main(["view", "--port", "70000"])
    with pytest.raises(SystemExit, match="shadekit view: mesh file 'no-such-mesh.obj' does not exist"):
        main(["view", "no-such-mesh.obj", "--port", "0"])
