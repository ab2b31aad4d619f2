"""Mutation check: small deliberate bugs in a copy of the project, and whether the tests notice.

Each entry of :data:`MUTANTS` names a file, an exact source snippet, its replacement,
the rule the snippet implements and the test files that guard it. The script copies
the project into a temporary folder (never touching the original), runs the tests
once unmutated (a failure there is reported, and those tests are not used as
evidence), then for each mutant: writes the replacement (the snippet must occur
exactly once, else the mutant is reported as "not applied" with the reason), runs
its tests with ``-x`` and a per-mutant timeout, and restores the file. One line per
mutant says where, what, and CAUGHT (by which test) or SURVIVED; the last line is
``N mutants, M caught``. A survivor must have a written reason (``survives``) or it
is a failure of the suite; the script exits 1 when an unexplained mutant survives.

mutmut is not used: it rewrites every function of a module and recompiles numba
kernels for each, which takes hours here; a list of meaningful mutants of the rules
the docs promise takes minutes.

Run:  python benchmarks/mutants.py [--from head|worktree] [--only ID ...] [--timeout S] [--list]

``--from head`` (the default) copies the last commit (``git archive``), so that work in
progress in the checkout does not decide the score; ``--from worktree`` copies the files
as they are. NUMBA_CACHE_DIR points inside the copy, so compiled kernels are not shared
with the checkout. The raster and shading entries locate code that is being rewritten:
when a snippet is no longer found the entry says "not applied" and needs re-pointing
(one table entry each).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Mutant:
    """One deliberate bug: ``find`` (exact, once in ``path``) becomes ``replace``."""

    id: str
    area: str
    path: str
    find: str
    replace: str
    what: str
    tests: tuple[str, ...]
    survives: str = ""  # why the suite may legitimately let it through (empty: it must be caught)
    extra: tuple[str, ...] = field(default=())  # extra pytest arguments (e.g. -k)


M = Mutant
MUTANTS: tuple[Mutant, ...] = (
    # ------------------------------------------------------------------ lighting
    M("L1", "lighting", "shadekit/lighting/model.py",
      "return np.minimum(fat, 1.0) if clamp else fat", "return fat",
      "attenuation clamp min(fat, 1) dropped", ("tests/test_lighting.py",)),
    M("L2", "lighting", "shadekit/lighting/model.py",
      "denominator = c1 + c2 * d + c3 * d * d", "denominator = c1 + c2 * d + c3 * d",
      "attenuation: c3 d^2 becomes c3 d", ("tests/test_lighting.py",)),
    M("L3", "lighting", "shadekit/lighting/model.py",
      "    cosine = np.clip(_dot(R, V), 0.0, 1.0)\n    return np.where(n_dot_l > 0, _power(cosine, shininess), 0.0)",
      "    cosine = np.clip(_dot(R, V), 0.0, 1.0)\n    return _power(cosine, shininess)",
      "Phong highlight without the lum gate (N.L > 0)", ("tests/test_lighting.py",)),
    M("L4", "lighting", "shadekit/lighting/model.py",
      "R = 2.0 * N * n_dot_l[..., None] - np.asarray(L, dtype=float)",
      "R = N * n_dot_l[..., None] - np.asarray(L, dtype=float)",
      "reflection R = 2N(N.L) - L loses its 2", ("tests/test_lighting.py",)),
    M("L5", "lighting", "shadekit/lighting/model.py",
      "H, _ = normalize(np.add(L, V))", "H, _ = normalize(np.asarray(L, dtype=float))",
      "Blinn's halfway vector H = L (V ignored)", ("tests/test_lighting.py",)),
    M("L6", "lighting", "shadekit/lighting/model.py",
      "return np.maximum(_dot(N, L), 0.0)", "return np.abs(_dot(N, L))",
      "Lambert max(N.L, 0) becomes |N.L|", ("tests/test_lighting.py",)),
    M("L7", "lighting", "shadekit/lighting/model.py",
      "    if shininess == 0:\n        return np.ones_like(cosine)",
      "    if shininess == 0:\n        return np.zeros_like(cosine)",
      "cos^0 = 0 instead of 1", ("tests/test_lighting.py", "tests/test_fragment_hard_cases.py")),
    M("L8", "lighting", "shadekit/lighting/model.py",
      "zeros + np.multiply(ambient, material.ka_rgb)", "zeros + np.asarray(material.ka_rgb)",
      "ambient term ignores the scene's Ia", ("tests/test_lighting.py", "tests/test_shading.py")),
    M("L9", "lighting", "shadekit/lighting/model.py",
      "diffuse_term += (fat * lambert(normals, L))[..., None] * (Il * kd)",
      "diffuse_term = (fat * lambert(normals, L))[..., None] * (Il * kd)",
      "diffuse of the last light only (no sum over lights)", ("tests/test_lighting.py", "tests/test_shading.py")),
    M("L10", "lighting", "shadekit/lighting/model.py",
      "        return -np.asarray(camera.direction, dtype=float)",
      "        return np.asarray(camera.direction, dtype=float)",
      "parallel camera: V points away from the viewer", ("tests/test_lighting.py", "tests/test_shading.py")),
    # ------------------------------------------------------------------ scene
    M("S1", "scene", "shadekit/scene.py",
      "return self.attenuation != (1.0, 0.0, 0.0)", "return self.attenuation[1:] != (0.0, 0.0)",
      "PointLight.attenuates ignores c1", ("tests/test_rules.py", "tests/test_scene.py")),
    M("S2", "scene", "shadekit/scene.py",
      "return tuple(a * c for a, c in zip(self.ks, self.specular_color))",
      "return tuple(a * c for a, c in zip(self.ks, self.color))",
      "ks_rgb uses the base colour, not specular_color", ("tests/test_scene.py", "tests/test_lighting.py")),
    M("S3", "scene", "shadekit/scene.py",
      "return max(self.kt_min, self.kt_max) > 0 if self.kay else self.kt > 0",
      "return max(self.kt_min, self.kt_max) > 0 if self.kay else self.kt > 0.5",
      "Material.transparent only above kt = 0.5", ("tests/test_rules.py", "tests/test_scene.py",
                                                   "tests/test_transparency.py")),
    # ------------------------------------------------------------------ planner
    M("P1", "planner", "shadekit/plan.py",
      "and scene.camera.parallel\n", "\n",
      "constant halfway vector also under a perspective camera", ("tests/test_rules.py", "tests/test_shading.py")),
    M("P2", "planner", "shadekit/plan.py",
      'if any(s.decisions["transparency"].runs for s in surfaces):', "if False:",
      "shadows not switched off for transparent scenes", ("tests/test_shading.py", "tests/test_transparency.py",
                                                          "tests/test_shadows_render.py")),
    M("P3", "planner", "shadekit/plan.py",
      "if np.all(clip[:, axis] > w) or np.all(clip[:, axis] < -w):", "if False:",
      "surfaces outside the view still run transparency", ("tests/test_transparency.py", "tests/test_shading.py")),
    M("P4", "planner", "shadekit/plan.py",
      "attenuating = [l for l in lit if isinstance(l, PointLight) and l.attenuates]", "attenuating = []",
      "attenuation never planned", ("tests/test_rules.py", "tests/test_shading.py")),
    # ------------------------------------------------------------------ camera
    M("C1", "camera", "shadekit/geometry/camera.py",
      "return np.stack([sideways, np.cross(normal, sideways), normal])",
      "return np.stack([sideways, np.cross(sideways, normal), normal])",
      "view-up axis flipped", ("tests/test_fragment_geometry.py",)),
    M("C2", "camera", "shadekit/geometry/camera.py",
      "matrix[2, 3] = -2 * far * near / (far - near)", "matrix[2, 3] = -far * near / (far - near)",
      "perspective depth mapping off (NDC z)", ("tests/test_fragment_geometry.py",)),
    M("C3", "camera", "shadekit/geometry/camera.py",
      "x = 2.0 * (cols + 0.5) / width - 1.0", "x = 2.0 * cols / width - 1.0",
      "pixel rays through pixel corners, not centres", ("tests/test_shadows_masks.py",
                                                       "tests/test_transparency_refraction.py",
                                                       "tests/test_bench_accuracy.py")),
    # ------------------------------------------------------------------ colours
    M("K1", "colours", "shadekit/colors/conversions.py",
      "offset = np.where(r_is_max, dtype.type(0), np.where(g_is_max, dtype.type(120), dtype.type(240)))",
      "offset = np.where(r_is_max, dtype.type(0), np.where(g_is_max, dtype.type(240), dtype.type(120)))",
      "RGB -> hue: green and blue sectors swapped", ("tests/test_colors_conversions.py",)),
    M("K2", "colours", "shadekit/colors/conversions.py",
      "    for channel, n in enumerate((5, 3, 1)):\n        k = sector + dtype.type(n)",
      "    for channel, n in enumerate((5, 1, 3)):\n        k = sector + dtype.type(n)",
      "HSV -> RGB: G and B ramps swapped", ("tests/test_colors_conversions.py",)),
    M("K3", "colours", "shadekit/colors/conversions.py",
      "[0.596, -0.275, -0.321],", "[0.596, -0.321, -0.275],",
      "YIQ: I row coefficients swapped", ("tests/test_colors_conversions.py",)),
    M("K4", "colours", "shadekit/colors/conversions.py",
      "    lightness = total / 2\n", "    lightness = maxc\n",
      "HLS lightness = max (HSV's value)", ("tests/test_colors_conversions.py",)),
    M("K5", "colours", "shadekit/colors/interpolation.py",
      "step = np.where(step > 180, step - 360, step)", "step = step",
      "hue interpolation takes the longer arc", ("tests/test_colors_interpolation.py",)),
    M("K6", "colours", "shadekit/colors/interpolation.py",
      "start, step = _shorter_arc(np.where(_near_grey(c1), np.nan, a[..., 0]),",
      "start, step = _shorter_arc(a[..., 0],",
      "a start within rounding of grey keeps its meaningless hue", ("tests/test_colors_interpolation.py",)),
    # (Mutating the borrowing lines of _shorter_arc, "start = np.where(np.isnan(hue1), hue2, hue1)" ->
    # "start = hue1" or "end = np.where(np.isnan(hue2), start, hue2)" -> "end = hue2", is equivalent:
    # each borrowing is done twice there. Not listed.)
    # ------------------------------------------------------------------ shadows
    M("H1", "shadows", "shadekit/shadows/masks.py",
      "count[row][coverage] = viewer[row] + sums", "count[row][coverage] = sums",
      "z-pass without the eye's initial count (eye inside a shadow volume)",
      ("tests/test_shadows_masks.py", "tests/test_shadows_volumes.py")),
    M("H2", "shadows", "shadekit/shadows/masks.py",
      "mask = (count > 0) & coverage[None]", "mask = (count > 1) & coverage[None]",
      "shadowed only inside two or more shadow volumes",
      ("tests/test_rules.py", "tests/test_shadows_masks.py", "tests/test_shadows_volumes.py")),
    # ("count > 0" -> "count != 0" is equivalent on the suite's closed casters, where a correct
    # count is never negative. Not listed.)
    M("H3", "shadows", "shadekit/shadows/masks.py",
      "seen = points - ray_offset(points, scale)[:, None] * unit", "seen = points",
      "shadow rays start on the surface (self-shadowing acne)",
      ("tests/test_shadows_masks.py", "tests/test_shadows_rays.py", "tests/test_shadows_render.py")),
    M("H4", "shadows", "shadekit/shadows/rays.py",
      "return OFFSET_SCALE * scale + OFFSET_MAGNITUDE * np.abs(points).max(axis=1)",
      "return OFFSET_SCALE * scale + 0 * np.abs(points).max(axis=1)",
      "ray offset ignores the coordinates' magnitude (far from the origin)", ("tests/test_shadows_rays.py",)),
    M("H5", "shadows", "shadekit/shadows/rays.py",
      "                            if closest:\n                                hi = t",
      "                            if closest:\n                                pass",
      "closest hit keeps the last hit found, not the nearest", ("tests/test_shadows_rays.py",)),
    # ------------------------------------------------------------------ transparency
    M("T1", "transparency", "shadekit/transparency/kay.py",
      "return kt_min + (kt_max - kt_min) * (1.0 - base ** m)", "return kt_min + (kt_max - kt_min) * base ** m",
      "Kay: kt_max at the silhouette, kt_min facing the viewer", ("tests/test_transparency.py", "tests/test_rules.py")),
    M("T2", "transparency", "shadekit/transparency/kay.py",
      "base = 1.0 - np.clip(np.abs(nz), 0.0, 1.0)", "base = 1.0 - np.clip(nz, 0.0, 1.0)",
      "Kay without |Nz| (back faces get kt_min)", ("tests/test_transparency.py",)),
    M("T3", "transparency", "shadekit/transparency/composite.py",
      "rgb[p, c] = (1.0 - kt) * colors[f, c] + kt * rgb[p, c]", "rgb[p, c] = kt * colors[f, c] + (1.0 - kt) * rgb[p, c]",
      "render's compositor: kt and 1 - kt swapped", ("tests/test_rules.py", "tests/test_depth_ties.py")),
    M("T4", "transparency", "shadekit/transparency/composite.py",
      "for f in range(offsets[p + 1] - 1, offsets[p] - 1, -1):  # farthest fragment first",
      "for f in range(offsets[p], offsets[p + 1]):",
      "render's compositor: nearest fragment first (wrong order)", ("tests/test_rules.py",)),
    M("T5", "transparency", "shadekit/transparency/composite.py",
      "rank = np.lexsort((_list_painter_keys(scene, layers), layers.pixel))",
      "rank = np.lexsort((-_list_painter_keys(scene, layers), layers.pixel))",
      "painter's order painted nearest first", ("tests/test_transparency.py",)),
    # ------------------------------------------------------------------ raster (being rewritten: re-point here)
    M("R1", "raster", "shadekit/raster/kernels.py",
      "if _in_front(z, depth[p]):", "if z < depth[p]:",
      "z-buffer GL_LEQUAL made GL_LESS (equal depth: the earlier triangle wins)", ("tests/test_depth_ties.py",)),
    M("R2", "raster", "shadekit/raster/kernels.py",
      "while q >= first and _in_front(z, depth[q]):", "while q >= first and z < depth[q]:",
      "fragment lists: an equal-depth later fragment stays behind", ("tests/test_depth_ties.py",)),
    M("R3", "raster", "shadekit/raster/kernels.py",
      "wa, wb, wc = e0 * inv_wa, e1 * inv_wb, e2 * inv_wc", "wa, wb, wc = e0, e1, e2",
      "barycentrics not perspective-correct", ("tests/test_fragment_geometry.py",)),
    M("R4", "raster", "shadekit/raster/kernels.py",
      "if dy < 0 or (dy == 0 and dx * fill_rule > 0):", "if dy <= 0:",
      "fill rule: horizontal edges always own their pixel centres", ("tests/test_raster.py",)),
    # ------------------------------------------------------------------ interpolation (shading is being rewritten)
    M("I1", "interpolation", "shadekit/raster/scanline.py",
      "span[c] = span[c] + step[c]  # I' = I + C", "span[c] = span[c] + 0.5 * step[c]  # I' = I + C",
      "scanline increment I' = I + C halved", ("tests/test_raster_scanline.py", "tests/test_fragment.py")),
    M("I2", "interpolation", "shadekit/pipeline.py",
      "screen_linear=interpolates and not perspective_correct,", "screen_linear=False,",
      "perspective_correct=False ignores the screen-linear weights", ("tests/test_rules.py", "tests/test_fragment.py")),
)


def _copy_project(source: str, into: Path) -> Path:
    project = into / "main"
    if source == "head":
        project.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", "HEAD"], check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(project)], input=archive, check=True)
    else:
        shutil.copytree(ROOT, project, ignore=shutil.ignore_patterns(
            ".git", "__pycache__", "*.egg-info", ".pytest_cache", ".hypothesis", "_build", "outputs"))
    shared = ROOT.parent / "shared"
    if shared.is_dir():  # the tests find the real meshes in ../shared/meshes
        (into / "shared").symlink_to(shared)
    return project


def _environment(project: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(project) + os.pathsep + env.get("PYTHONPATH", "")
    env["NUMBA_CACHE_DIR"] = str(project / ".numba_cache")
    env.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def _pytest(project: Path, tests, env, timeout: float, *, first_failure: bool = True, extra=()):
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:randomly", "-rf", "--no-header",
               "-o", f"cache_dir={project / '.pytest_cache'}", *extra, *tests]
    if first_failure:
        command.insert(3, "-x")
    try:
        done = subprocess.run(command, cwd=project, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, ""
    return done.returncode, done.stdout + done.stderr


def _failed(output: str) -> list[str]:
    return re.findall(r"^(?:FAILED|ERROR) (\S+)", output, flags=re.MULTILINE)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--from", dest="source", choices=("head", "worktree"), default="head")
    parser.add_argument("--only", nargs="+", help="mutant ids to run")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per mutant's test run")
    parser.add_argument("--list", action="store_true", help="print the table and exit")
    args = parser.parse_args()
    mutants = [m for m in MUTANTS if not args.only or m.id in args.only]
    if args.list:
        for m in mutants:
            print(f"{m.id:<4} {m.area:<13} {m.path}: {m.what}  [{', '.join(m.tests)}]")
        return 0
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="shadekit-mutants-") as folder:
        project = _copy_project(args.source, Path(folder))
        env = _environment(project)
        tests = sorted({t for m in mutants for t in m.tests})
        print(f"copy of the project ({args.source}) in {project}; baseline run of {len(tests)} test files ...",
              flush=True)
        code, output = _pytest(project, tests, env, timeout=1800, first_failure=False)
        broken = set(_failed(output))
        if code is None:
            print("baseline timed out; nothing can be concluded")
            return 2
        if code not in (0, 1):
            print(output[-3000:])
            print(f"baseline pytest exited {code}; nothing can be concluded")
            return 2
        if broken:
            print(f"baseline: {len(broken)} tests fail unmutated (not counted as catching anything): "
                  + ", ".join(sorted(broken)))
        print(f"baseline done in {time.perf_counter() - start:.0f} s", flush=True)
        applied = caught = 0
        unexplained = []
        for m in mutants:
            target = project / m.path
            label = f"{m.id:<4} {m.area:<13} {m.path}"
            if not target.is_file():
                print(f"{label}: NOT APPLIED (file not found) - {m.what}", flush=True)
                continue
            original = target.read_text()
            occurrences = original.count(m.find)
            if occurrences != 1:
                why = "snippet not found: the code changed, re-point this entry" if occurrences == 0 \
                    else f"snippet found {occurrences} times: make it unique"
                print(f"{label}: NOT APPLIED ({why}) - {m.what}", flush=True)
                continue
            line = original[:original.index(m.find)].count("\n") + 1
            target.write_text(original.replace(m.find, m.replace))
            t0 = time.perf_counter()
            try:
                code, output = _pytest(project, m.tests, env, timeout=args.timeout, extra=m.extra)
            finally:
                target.write_text(original)
            applied += 1
            seconds = time.perf_counter() - t0
            where = f"{m.id:<4} {m.area:<13} {m.path}:{line}"
            if code is None:
                caught += 1
                print(f"{where}: {m.what} -> CAUGHT (timeout after {args.timeout:.0f} s) [{seconds:.0f} s]", flush=True)
                continue
            failing = [name for name in _failed(output) if name not in broken]
            if code != 0 and failing:
                caught += 1
                print(f"{where}: {m.what} -> CAUGHT by {failing[0]} [{seconds:.0f} s]", flush=True)
            elif code not in (0, 1):
                caught += 1
                tail = output.strip().splitlines()[-1] if output.strip() else f"exit {code}"
                print(f"{where}: {m.what} -> CAUGHT (collection/import error: {tail}) [{seconds:.0f} s]", flush=True)
            else:
                reason = f" - expected: {m.survives}" if m.survives else " - NO REASON GIVEN: the suite misses this"
                if not m.survives:
                    unexplained.append(m.id)
                print(f"{where}: {m.what} -> SURVIVED{reason} [{seconds:.0f} s]", flush=True)
        not_applied = len(mutants) - applied
        print(f"time {time.perf_counter() - start:.0f} s; "
              + (f"{not_applied} listed mutants not applied (see above); " if not_applied else "")
              + (f"unexplained survivors: {', '.join(unexplained)}" if unexplained else "no unexplained survivor"))
        print(f"{applied} mutants, {caught} caught")
    return 1 if unexplained else 0


if __name__ == "__main__":
    sys.exit(main())
