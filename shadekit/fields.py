"""Names of the fields shadekit writes on pyvista data sets (one place, used everywhere)."""

#: Per-face colour of the flat model, cell data, (n_cells, 3) float, linear RGB, unclamped.
FLAT_RGB = "flat_rgb"
#: Per-vertex colour of the Gouraud model, point data, (n_points, 3).
GOURAUD_RGB = "gouraud_rgb"
#: Per-fragment colour of the Phong model, cell data of a pv.ImageData, (H * W, 3).
PHONG_RGB = "phong_rgb"
#: The separate terms of the local model, same association and shape as the colour.
AMBIENT = "ambient"
DIFFUSE = "diffuse"
SPECULAR = "specular"
#: Shadow flags (1 = shadowed from at least one light).
SHADOW_MASK = "shadow_mask"
#: Shadow-volume counts per pixel (number of volumes containing the visible point).
SHADOW_COUNT = "shadow_count"
#: Transmission coefficient of the visible fragment (linear or Kay), per pixel.
KT = "kt"
#: Product of (kt) over the layers in front of the background: how much of it shows.
TRANSMITTANCE = "transmittance"
#: Number of fragments (layers) composited at each pixel.
LAYER_COUNT = "layer_count"
#: Vertex normals used by the shading (point data, unit or 0 where undefined).
NORMALS = "Normals"
#: Face normals by winding (cell data).
FACE_NORMALS = "face_normals"
#: Index of the input cell each triangle came from (cell data).
SOURCE_CELL = "source_cell"

#: Per-fragment colour of a frame whose surfaces the accuracy budget shaded (``render(scene, "auto")``).
AUTO_RGB = "auto_rgb"
#: Pixels whose colour behind a refracting surface came from traced rays (1) or not (0).
TRACED = "traced"
#: Share of each light reaching the visible fragment (0 blocked, kt products through glass, 1 lit).
LIGHT_VISIBILITY = "light_visibility"

#: Colour field of each shading model.
MODEL_FIELDS = {"flat": FLAT_RGB, "gouraud": GOURAUD_RGB, "phong": PHONG_RGB}
