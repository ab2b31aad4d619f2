"""Numbers the docs quote from a run are checked against a run (or against each other).

- docs/accuracy.md's results table: RMS, max, ΔE share, triangles and silhouette
  pixels are deterministic (no timing in them), so the two coarsest levels are run
  again here at the table's size and must give the quoted values to the printed
  precision (half a unit in the last printed digit). When the engine changes them the
  table must be regenerated (``shadekit bench accuracy``) and this test says so.
- docs/transparency.md's cost table: each "(r x)" is the compositing column over the
  opaque column, and the prose ranges quote the table's smallest and largest ratio.
  The milliseconds themselves are machine-dependent and not re-measured.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"


def _table_rows(text: str, header_start: str) -> list[list[str]]:
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(header_start))
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in line.strip("|").split("|")])
    return rows


def _digits(text: str) -> float:
    return float(text.replace(",", "").replace(" ", ""))


def _half_unit(text: str) -> float:
    """Half a unit in the last printed digit of a number as written."""
    text = text.replace(",", "")
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** -decimals


def test_accuracy_table_is_what_a_run_gives():
    from shadekit.bench.accuracy import DEFAULT_SIZE, run_accuracy_sweep

    text = (DOCS / "accuracy.md").read_text()
    size = re.search(r"## Results \((\d+) x (\d+)", text)
    assert size and (int(size[1]), int(size[2])) == DEFAULT_SIZE
    rows = _table_rows(text, "| level n |")
    quoted = {(int(r[0]), r[2].lower()): r for r in rows if int(r[0]) in (6, 12)}
    assert len(quoted) == 6
    sweep = run_accuracy_sweep(None, levels=(6, 12), size=DEFAULT_SIZE, repeats=1, progress=False)
    reference_pixels = re.search(r"the\s+reference covers ([\d ,]+) pixels", text)
    for run in sweep.runs:
        row = quoted[(run.n_lat, run.model)]
        assert int(_digits(row[1])) == run.triangles
        for cell, value in ((row[3], 255 * run.rms), (row[4], 255 * run.max), (row[5], 100 * run.delta_e_over_1)):
            assert abs(value - _digits(cell)) <= _half_unit(cell) + 1e-9, (run.model, run.n_lat, cell, value)
        assert int(_digits(row[8])) == run.reference_only + run.mesh_only
        assert int(_digits(reference_pixels[1])) == run.pixels_compared + run.reference_only


def test_transparency_cost_ratios_are_the_tables_own():
    text = (DOCS / "transparency.md").read_text()
    rows = _table_rows(text, "| scene (layers max / mean) |")
    ratios = []
    for row in rows:
        opaque = float(row[1])
        compositing, ratio = re.fullmatch(r"(\d+) \(([\d.]+)x\)", row[2]).groups()
        assert float(ratio) == pytest.approx(round(float(compositing) / opaque, 1), abs=1e-9), row
        ratios.append(float(ratio))
    low, high = f"{min(ratios):.1f}", f"{max(ratios):.1f}"
    # Every place that quotes the compositing's cost against the opaque render quotes the table.
    flat = " ".join(text.split())
    claims = re.findall(r"same pixels bit for bit, and takes ([\d.]+) to ([\d.]+) times as long", flat)
    claims += re.findall(r"follows the fragment count, ([\d.]+) to ([\d.]+) times the opaque render", flat)
    assert len(claims) == 2, "the page should say twice what the compositing costs against the opaque render"
    for claim in claims:
        assert claim == (low, high), (claim, (low, high))


def test_readme_phong_claim_is_what_a_run_measures():
    """The README's "Phong matches VTK's within one grey level" on the default scene and the bunny."""
    import pyvista as pv

    from conftest import SHARED_MESH_NAMES, mesh_path
    from shadekit.scenes import default_scene, mesh_scene
    from test_fragment_vtk import agreement

    readme = " ".join((DOCS.parent / "README.md").read_text().split())
    claims = re.findall(r"Phong matches VTK's (?:pixels )?within (one|\d+) grey levels?", readme)
    assert claims, "the README should quote how closely Phong matches VTK"
    quoted = max(1 if claim == "one" else int(claim) for claim in claims)
    # The claim names the bunny: checked where ../shared has it (a fresh clone checks the default scene).
    scenes = [default_scene((240, 180))] + [mesh_scene(pv.read(mesh_path(name)), size=(240, 240))
                                            for name in SHARED_MESH_NAMES if name == "stanford-bunny"]
    for scene in scenes:
        result = agreement(scene)
        assert result["pixels"] > 5000 and result["max"] <= quoted, result
