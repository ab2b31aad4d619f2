"""
Mach bands: flat, Gouraud and Phong along one scanline
======================================================

A coarse cylinder (12 facets round, 6 of them facing the camera) lit by one
directional light, without a highlight, rendered by shadekit's rasterizer three
ways. Along the scanline through the middle of the picture:

- **flat** shading is a staircase: one intensity per facet, a step at every edge;
- **Gouraud** shading is piecewise linear: continuous, but its slope jumps at every
  vertex column (a kink);
- **Phong** shading follows the cosine of the true normal: smooth.

The eye does not see intensities: neighbouring receptors inhibit each other
(lateral inhibition), which is modelled here by a difference of Gaussians, a
narrow excitatory centre minus a wider inhibitory surround,
``B = (G_c * I - k G_s * I) / (1 - k)``. Where the intensity has a step or a
kink, the response overshoots on the bright side and undershoots on the dark
side: the bright and dark **Mach bands** one sees along the edges of flat
shading, and, more weakly, along the vertex columns of Gouraud shading. Over
Phong's smooth curve the model's response stays nearly flat (its largest
wiggle is on the last facet before the limb, where the interpolated normal turns
fastest and its slope still changes a little from one facet to the next). The third
column shows the bands alone (perceived minus intensity); mind its scale, the
Gouraud bands are some twenty times weaker than the flat ones.

**How to read this figure.** One row per model. Left: the picture, with the scanline
in yellow. Middle: the intensity along that scanline (black) and the perceived
brightness the model predicts (red, dashed); the grey vertical lines are the facet
edges. Right: perceived minus intensity, on its own scale (given in the title): the
spikes at the grey lines are the Mach bands.
"""

# %%
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyvista as pv  # noqa: E402

import shadekit as sk  # noqa: E402

pv.OFF_SCREEN = True
out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

# %%
# The scene: a grey cylinder of 12 facets, a directional light from the upper left.
# A parallel camera looks at it from the front, so every pixel column of the
# picture sees the same normal all the way up: the scanline is the whole story.
cylinder = pv.Cylinder(direction=(0, 1, 0), radius=1.0, height=1.6, resolution=12, capping=False)
cylinder = cylinder.rotate_y(15, inplace=False)  # a facet edge, not a facet, faces the camera
matte = sk.Material(color=(0.85, 0.85, 0.85), ka=0.12, kd=0.8, ks=0.0)
scene = sk.Scene([sk.Surface(cylinder, matte, name="cylinder")], [sk.DirectionalLight((-0.6, 0.0, 1.0))],
                 sk.Camera(position=(0, 0, 5), focal_point=(0, 0, 0), view_up=(0, 1, 0), parallel_scale=0.85),
                 size=(480, 320))
frames = {model: sk.render(scene, model) for model in ("flat", "gouraud", "phong")}

# %%
# The scanline, and the lateral-inhibition model of perceived brightness.
row = scene.size[1] // 2
# Inside the silhouette and on the lit side of the terminator (where N.L > 0 the
# curves are the shading's own; at the terminator diffuse light stops, a kink of its own).
lit = np.flatnonzero(frames["phong"].coverage[row] & (frames["phong"].diffuse[row, :, 0] > 1e-3))
columns = np.arange(lit.min() + 3, lit.max() - 2)


def perceived(intensity, centre=1.0, surround=5.0, k=0.6):
    """Difference of Gaussians along the scanline (edge values continued beyond its ends)."""
    def blur(sigma):
        x = np.arange(-int(4 * sigma), int(4 * sigma) + 1)
        kernel = np.exp(-0.5 * (x / sigma) ** 2)
        padded = np.pad(intensity, len(x) // 2, mode="edge")
        return np.convolve(padded, kernel / kernel.sum(), mode="valid")
    return (blur(centre) - k * blur(surround)) / (1 - k)


profiles = {model: frame.rgb[row, columns, 0] for model, frame in frames.items()}
responses = {model: perceived(profile) for model, profile in profiles.items()}
# The ends of the scanline have no neighbours on one side: leave the surround's reach out.
reach = 20
columns = columns[reach:-reach]
profiles = {model: profile[reach:-reach] for model, profile in profiles.items()}
responses = {model: response[reach:-reach] for model, response in responses.items()}
for model in profiles:
    slope = np.diff(profiles[model])
    print(f"{model:8s}: largest step between neighbouring pixels {np.abs(slope).max():.4f}, "
          f"largest change of slope {np.abs(np.diff(slope)).max():.4f}, "
          f"perceived overshoot beyond the intensity range "
          f"{max(responses[model].max() - profiles[model].max(), profiles[model].min() - responses[model].min()):.4f}")

# %%
# The figure: each picture with its scanline; beside it the intensity along the
# scanline (solid) and the perceived brightness (dashed); then the bands alone.
titles = {"flat": "flat: steps", "gouraud": "Gouraud: kinks at the vertex columns", "phong": "Phong: smooth"}
fig, axes = plt.subplots(3, 3, figsize=(15, 9), gridspec_kw={"width_ratios": [1, 1.2, 1.2]}, constrained_layout=True)
edges = columns[:-1][np.abs(np.diff(profiles["flat"])) > 1e-6] + 0.5  # where flat steps: the facet edges
bands = {model: responses[model] - profiles[model] for model in profiles}
for (model, frame), (image_ax, plot_ax, band_ax) in zip(frames.items(), axes):
    image_ax.imshow(frame.to_uint8())
    image_ax.axhline(row, color=(1.0, 0.8, 0.0), lw=1)
    image_ax.set_title(f"shadekit {model}", fontsize=11)
    image_ax.set_xticks([])
    image_ax.set_yticks([])
    for ax in (plot_ax, band_ax):
        for edge in edges:
            ax.axvline(edge, color="0.85", lw=0.8, zorder=0)
        ax.set_xlim(columns[0], columns[-1])
    plot_ax.plot(columns, profiles[model], color="black", lw=1.6, label="intensity I on the scanline")
    plot_ax.plot(columns, responses[model], color="tab:red", lw=1.2, ls="--",
                 label="perceived brightness B (difference of Gaussians)")
    plot_ax.set_title(titles[model], fontsize=11)
    plot_ax.set_ylim(0.0, 1.0)
    plot_ax.set_ylabel("linear intensity")
    band_ax.axhline(0, color="black", lw=0.8)
    band_ax.plot(columns, bands[model], color="tab:red", lw=1.2)
    limit = 1.15 * max(np.abs(bands[model]).max(), 1e-3)
    band_ax.set_ylim(-limit, limit)
    band_ax.set_title(f"{model}: the bands, B - I (largest {np.abs(bands[model]).max():.3f}; own scale)", fontsize=11)
axes[0, 1].legend(loc="lower left", fontsize=9)
for ax in axes[-1, 1:]:
    ax.set_xlabel("pixel column (grey lines: facet edges)")
fig.suptitle("Mach bands: lateral inhibition overshoots at steps (flat) and at kinks (Gouraud), "
             "not on a smooth curve (Phong)", fontsize=12)
path = out / "mach_bands.png"
fig.savefig(path, dpi=100)
print(f"wrote {path}")
