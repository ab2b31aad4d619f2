"""The course's shadow-volume picture, computed: a caster's shadow polygons drawn over its scene.

Figure code only: the polygons, silhouettes and counts come from
:mod:`shadekit.shadows.volumes`; the scene is drawn by VTK as :func:`shadekit.vtkref.vtk_render`
lights it.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from shadekit.scene import PointLight, Scene
from shadekit.shadows.volumes import shadow_volumes, silhouette_edges

__all__ = ["FRONT_COLOUR", "BACK_COLOUR", "shadow_volume_figure", "silhouette_lines"]

#: Shadow polygons facing the viewer (crossing one adds its multiplicity to the count).
FRONT_COLOUR = (1.0, 0.55, 0.0)
#: Shadow polygons facing away (crossing one subtracts).
BACK_COLOUR = (0.0, 0.75, 1.0)
SILHOUETTE_COLOUR = (0.9, 0.0, 0.0)
LIGHT_COLOUR = (1.0, 0.95, 0.2)


def silhouette_lines(surface, light) -> pv.PolyData:
    """The surface's silhouette edges seen from ``light``, as lines with their ``multiplicity``.

    Parameters
    ----------
    surface : Surface
    light : PointLight or DirectionalLight

    Returns
    -------
    pyvista.PolyData
        One line per silhouette edge; cell data ``multiplicity``.
    """
    edges, multiplicity = silhouette_edges(surface.prepared.points, surface.prepared.triangles, light)
    lines = pv.PolyData(surface.prepared.points.copy(), lines=np.hstack([np.full((len(edges), 1), 2), edges]).ravel())
    lines.cell_data["multiplicity"] = multiplicity
    return lines


def _vtk_light(light):
    return pv.Light(position=light.position, focal_point=(0, 0, 0), color=light.color, intensity=light.intensity,
                    positional=True, cone_angle=180, light_type="scene light")


def shadow_volume_figure(scene: Scene, *, name: str = "caster", outlines: bool = True, margin: float = 1.5,
                         fill: float = 0.82) -> pv.Plotter:
    """The scene as VTK lights it, with the first caster's shadow polygons, silhouette and light.

    Orange sheets: shadow polygons that face the viewer (a view ray crossing one enters
    the volume: +multiplicity); blue lines (their edges, over a faint blue sheet):
    polygons that face away (it leaves: -multiplicity);
    red: the silhouette seen from the light; yellow ball: the point light. The
    polygons stop ``margin`` past where the caster's centre ray meets the floor (the
    volumes shadekit counts with reach past the whole scene). The camera keeps the
    scene's direction and is pulled back or in so that the caster, the drawn
    polygons and the light fill ``fill`` of the picture, below the title.

    Parameters
    ----------
    scene : Scene
        A caster (surface 0) over a floor, one point light (:func:`caster_over_plane`).
    name : str, keyword-only
        What the caster is, for the title.
    outlines : bool, keyword-only
        Draw each polygon's outline (readable for coarse casters).
    margin : float, keyword-only
        World units the drawn polygons reach past the floor point of the caster's centre.
    fill : float, keyword-only
        Share of the picture the framed points span.

    Returns
    -------
    pyvista.Plotter
        Off-screen, not shown; ``screenshot`` it.
    """
    from shadekit.plots.labels import add_label, fit_font_size, place_labels  # noqa: PLC0415
    from shadekit.scenes import fit_camera  # noqa: PLC0415
    from shadekit.vtkref import scene_plotter  # noqa: PLC0415

    light = scene.lights[0]
    if not isinstance(light, PointLight):
        raise ValueError(f"scene.lights[0] must be a PointLight, got {type(light).__name__}")
    plotter = scene_plotter(scene)
    plotter.renderer.AddLight(_vtk_light(light))
    for surface in scene.surfaces:
        m = surface.material
        plotter.add_mesh(surface.prepared.to_polydata(), color=m.color, ambient=float(m.ka[0]),
                         diffuse=float(m.kd[0]), specular=float(m.ks[0]), specular_power=m.shininess,
                         smooth_shading=surface.name != "plane")
    centre = np.asarray(scene.surfaces[0].mesh.center)
    light_to_centre = centre - np.asarray(light.position)
    to_floor = light.position[2] / -light_to_centre[2] * np.linalg.norm(light_to_centre)
    sides = shadow_volumes(scene, far_distance=to_floor + margin, casters=[0])["light 0"]
    # The two kinds overlap on the screen (a volume's near and far sides): front sheets are
    # translucent orange surfaces, back sheets blue lines (their edges), so both show through.
    for facing in (0, 1):
        part = sides.extract_cells(np.flatnonzero(sides["front_facing"] == facing)).extract_surface(algorithm=None)
        if facing:
            plotter.add_mesh(part, color=FRONT_COLOUR, opacity=0.4, lighting=False)
            if outlines:
                plotter.add_mesh(part.extract_feature_edges(boundary_edges=True, feature_edges=False,
                                                            manifold_edges=False, non_manifold_edges=True),
                                 color=FRONT_COLOUR, line_width=1, lighting=False)
        else:
            plotter.add_mesh(part, color=BACK_COLOUR, opacity=0.12, lighting=False)
            plotter.add_mesh(part.extract_all_edges(), color=BACK_COLOUR, line_width=2 if outlines else 1,
                             opacity=0.9 if outlines else 0.5, lighting=False)
    silhouette = silhouette_lines(scene.surfaces[0], light)
    plotter.add_mesh(silhouette, color=SILHOUETTE_COLOUR, line_width=3 if outlines else 1, lighting=False)
    radius = 0.04 * float(np.linalg.norm(light_to_centre))
    plotter.add_mesh(pv.Sphere(radius=radius, center=light.position), color=LIGHT_COLOUR, lighting=False)
    plotter.enable_depth_peeling(8, 0.0)

    # Frame the caster, the drawn polygons and the light (with room for the ball), below the title.
    width, height = scene.size
    text = max(9, round(16 * min(width / 640, height / 480)))
    title = (f"Shadow volume of the {name}: {silhouette.n_cells} silhouette edges seen from the light\n"
             f"z-pass counts +1 entering a volume, -1 leaving it")
    longest = max(title.split("\n"), key=len)
    title_actor = add_label(plotter.renderer, title, (width / 2, height - 3), justify="center", valign="top",
                            font_size=fit_font_size(plotter.renderer, longest, text, width - 8), color=(1, 1, 1),
                            background=(0, 0, 0), background_opacity=0.6)
    box = [0.0] * 4
    title_actor.GetBoundingBox(plotter.renderer, box)
    band = (height - 3 - (box[3] - box[2]) - 4) / height
    texts = [(0.0, band * height, float(width), float(height))]  # the title's band: no label there
    offsets = np.array([[dx, dy, dz] for dx in (-1, 1) for dy in (-1, 1) for dz in (-1, 1)]) * radius
    points = np.vstack([scene.surfaces[0].prepared.points, sides.points, light.position + offsets])
    camera = scene.camera
    camera = fit_camera(points, direction=np.subtract(camera.position, camera.focal_point), view_up=camera.view_up,
                        size=(width, round(band * height)), fill=fill, view_angle=camera.view_angle or 40.0)
    plotter.camera_position = [camera.position, camera.focal_point, camera.view_up]
    plotter.camera.view_angle = 2 * np.degrees(np.arctan(np.tan(np.radians(camera.view_angle / 2)) / band))
    plotter.camera.SetWindowCenter(0.0, band - 1.0)
    plotter.camera.reset_clipping_range()

    legend = [("orange sheets: shadow polygons facing the viewer (+1)", FRONT_COLOUR),
              ("blue lines: shadow polygons facing away (-1)", BACK_COLOUR),
              ("red: silhouette seen from the light", SILHOUETTE_COLOUR)]
    size = fit_font_size(plotter.renderer, legend[0][0], max(8, round(0.85 * text)), 0.5 * width)
    y = 4
    for label, colour in reversed(legend):
        actor = add_label(plotter.renderer, label, (6, y), font_size=size, color=colour, background=(0, 0, 0),
                          background_opacity=0.65)
        actor.GetBoundingBox(plotter.renderer, box)
        texts.append((6 + box[0], y + box[2], 6 + box[1], y + box[3]))
        y += box[3] - box[2] + 3
    place_labels(plotter.renderer, [(light.position, "point light", (1.0, 0.0))], font_size=size,
                 color=(0, 0, 0), background=LIGHT_COLOUR, avoid=texts)
    return plotter
