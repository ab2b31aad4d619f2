"""
Shadows through glass: kt at every crossing
===========================================

A transparent surface lets part of the light through: a shadow ray crossing it is
multiplied by its kt (the course's ``I = (1 - kt) I1 + kt I2`` with the light as
``I2``), so a closed glass sphere, crossed twice, passes ``kt^2`` and casts a
lighter shadow than an opaque one; a Kay material passes
``kt = kt_min + (kt_max - kt_min)(1 - (1 - |N.L|)^m)``, more through its middle than
its rim. Opaque casters are counted by the scene's shadow method (here z-pass shadow
volumes); transparent receivers show shadows too.

**How to read this figure.** Top row: the sphere opaque, linear glass (kt = 0.5) and
Kay glass (kt 0.2 at the rim to 0.9 facing the light), each casting its shadow on
the floor. Bottom row: the share of the light reaching each visible fragment
(``frame.light_visibility``), dark purple 0 to yellow 1 on its colour bar, grey where
no surface is: the opaque
shadow is 0, the glass shadow 0.25 = 0.5 x 0.5, Kay's shadow brightens toward its
centre where the light crosses the glass head on.
"""

# %%
# One scene, three casters
# ------------------------
import dataclasses
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import shadekit as sk  # noqa: E402
from shadekit.shadows.scenes import caster_over_plane  # noqa: E402

out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)

base = caster_over_plane(light="directional", size=(320, 240), to_light=(0.35, -0.25, 1.0),
                         camera_position=(0.0, -5.0, 3.6))
sphere, floor = base.surfaces
look = dict(color=(0.55, 0.75, 0.95), ka=0.1, kd=0.5, ks=0.4, shininess=40)
casters = {
    "opaque": sphere.material,
    "linear glass, kt = 0.5": sk.Material(**look, kt=0.5),
    "Kay glass, kt 0.2 to 0.9": sk.Material(**look, kt_min=0.2, kt_max=0.9, kay_exponent=2.0),
}
frames = {}
for name, material in casters.items():
    scene = dataclasses.replace(base, surfaces=(sk.Surface(sphere.mesh, material, name="sphere"), floor),
                                shadows="zpass")
    frames[name] = sk.render(scene, "phong")
    print(name, "| passes:", ", ".join(sk.plan(scene).step_names))

# %%
# The pictures and the light that reaches each fragment
# -----------------------------------------------------
figure, axes = plt.subplots(2, 3, figsize=(12, 6.2), layout="constrained")
colour_map = plt.get_cmap("viridis").with_extremes(bad="#d9d9d9")  # grey: no surface
for column, (name, frame) in enumerate(frames.items()):
    axes[0, column].imshow(frame.to_uint8())
    axes[0, column].set_title(name, fontsize=11)
    share = np.where(frame.coverage, frame.light_visibility[0], np.nan)
    image = axes[1, column].imshow(share, cmap=colour_map, vmin=0, vmax=1)
    on_floor = frame.light_visibility[0][(frame.surface_id == 1) & (frame.light_visibility[0] < 1)]
    darkest = on_floor.min() if on_floor.size else 1.0
    axes[1, column].set_title(f"share of the light; the shadow's darkest: {darkest:.2f}", fontsize=10)
for ax in axes.ravel():
    ax.set_axis_off()
colour_bar = figure.colorbar(image, ax=axes[1, :].tolist(), fraction=0.03, pad=0.01)
colour_bar.set_label("share of the light (0 blocked, 1 lit)")
figure.suptitle("Shadows through transparent casters: each crossing multiplies the light by kt\n"
                "(bottom: the sphere's own far side is 0 where it faces away from the light)", fontsize=12)
figure.savefig(out_dir / "shadows_through_glass.png", dpi=90)
plt.close(figure)
