"""
Moving a light: rasterize once, shade again
===========================================

Which pixel shows which face does not depend on the lights: it depends on the
surfaces, the camera and the frame size. So a scene whose light moves is rasterized
once, and each new light position only runs the shade pass on the existing
fragments (``shadekit.shade_fragments``): flat lights the faces that own a pixel,
Gouraud the vertices of those faces, Phong each covered pixel.

**How to read this figure.** Top row: the same sphere under a point light at four
places around it, Phong shading from one set of fragments, each panel's title giving
the time of its re-shade. Bottom: the time each model takes to re-shade the fragments
of a finer sphere filling an 800 x 800 frame, beside a full render (rasterize +
shade), as bars: flat is the cheapest model, Phong the dearest, and re-shading costs
less than rendering again because the rasterization is skipped.
"""

# %%
# One rasterization, four lights
# ------------------------------
import os
import statistics
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyvista as pv  # noqa: E402

import shadekit as sk  # noqa: E402

out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)

sphere = sk.Surface(pv.Sphere(theta_resolution=24, phi_resolution=16),
                    sk.Material(color=(0.85, 0.45, 0.3), ka=0.1, kd=0.65, ks=0.35, shininess=30))
camera = sk.Camera(position=(0, 0, 2.1), focal_point=(0, 0, 0), view_up=(0, 1, 0))
size = (320, 320)


def lit_from(angle_degrees: float, surface=sphere, frame=size) -> sk.Scene:
    """The same surface, camera and size, with the light at ``angle_degrees`` around the view axis."""
    angle = np.radians(angle_degrees)
    light = sk.PointLight((2.0 * np.cos(angle), 2.0 * np.sin(angle), 2.0), attenuation=(1.0, 0.05, 0.0), clamp=False)
    return sk.Scene([surface], [light], camera, size=frame)


scene = lit_from(0)
fragments = sk.rasterize(scene)  # once


REPEATS = int(os.environ.get("SHADEKIT_GALLERY_REPEATS", "5"))  # SHADEKIT_GALLERY_REPEATS: fewer for the test suite's smoke run (its times are not read)


def median_seconds(function, repeat: int = REPEATS) -> float:
    function()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


angles = (0, 90, 180, 270)
frames, times = [], []
for angle in angles:
    moved = lit_from(angle)
    frames.append(sk.shade_fragments(moved, fragments, "phong"))
    times.append(median_seconds(lambda: sk.shade_fragments(moved, fragments, "phong")))

# %%
# What a re-shade costs per model, against rendering again
# --------------------------------------------------------
# Timed where the algorithms' costs show: a 80 k-triangle sphere filling an 800 x 800 frame.
fine = sk.Surface(pv.Sphere(theta_resolution=200, phi_resolution=200), sphere.material)
timed_scene = lit_from(0, fine, (800, 800))
timed_fragments = sk.rasterize(timed_scene)
models = ("flat", "gouraud", "phong")
reshade = [median_seconds(lambda: sk.shade_fragments(timed_scene, timed_fragments, model)) for model in models]
full = [median_seconds(lambda: sk.render(timed_scene, model)) for model in models]

figure = plt.figure(figsize=(10, 6.2), layout="constrained")
grid = figure.add_gridspec(2, 4, height_ratios=(1.0, 0.8))
for column, (angle, frame, seconds) in enumerate(zip(angles, frames, times)):
    axes = figure.add_subplot(grid[0, column])
    axes.imshow(np.clip(frame.rgb, 0, 1))
    axes.set_title(f"light at {angle}°\nre-shade {seconds * 1e3:.1f} ms", fontsize=10)
    axes.set_axis_off()
bars = figure.add_subplot(grid[1, :])
positions = np.arange(len(models))
bars.bar(positions - 0.2, np.array(reshade) * 1e3, width=0.4, label="re-shade existing fragments",
         color="tab:blue")
bars.bar(positions + 0.2, np.array(full) * 1e3, width=0.4, label="render again (rasterize + shade)",
         color="tab:orange")
bars.set_xticks(positions, [f"{model}" for model in models])
bars.set_ylabel("time per frame (ms, median of 5)")
bars.set_title(f"timed on {timed_fragments.coverage.sum():,} covered pixels, {len(fine.prepared.triangles):,} "
               "triangles, 800 x 800", fontsize=10)
bars.set_ylim(0, 1.3 * max(full + reshade) * 1e3)
bars.legend(loc="upper left", frameon=False, ncols=2)
figure.suptitle("Moving a light: the fragments stay, only the shade pass runs again")
figure.savefig(out_dir / "relighting.png", dpi=100)
print("re-shade / render: " + ", ".join(f"{m} {r / f:.2f}" for m, r, f in zip(models, reshade, full)))
