"""The compiled kernels load from a read-only install: NUMBA_CACHE_DIR honoured, import never fails."""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import shadekit

PROBE = (
    "import shadekit.raster.kernels as k, shadekit.shading.kernels as i, shadekit.raster.scanline as s\n"
    "caches = [f._cache for f in (k.raster_bands, k.resolve, i.shade_samples, s._walk)]\n"
    "print(';'.join(getattr(c, '_cache_path', 'none') for c in caches))\n"
)


def _read_only_copy(tmp_path: Path) -> Path:
    site = tmp_path / "site"
    shutil.copytree(Path(shadekit.__file__).parent, site / "shadekit",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    for path in [site, *site.rglob("*")]:
        mode = path.stat().st_mode
        path.chmod(mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
    return site


def _run(site: Path, env_extra: dict, prefix: str = "") -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_CACHE")}
    env.update({"PYTHONPATH": str(site), "PYTHONDONTWRITEBYTECODE": "1"}, **env_extra)
    return subprocess.run([sys.executable, "-c", prefix + PROBE], env=env, capture_output=True, text=True,
                          timeout=120, cwd=site.parent)


def test_read_only_install_uses_numba_cache_dir(tmp_path):
    """(Run as root the copy is still writable; NUMBA_CACHE_DIR must win all the same.)"""
    site = _read_only_copy(tmp_path)
    cache = tmp_path / "numba-cache"
    done = _run(site, {"NUMBA_CACHE_DIR": str(cache)})
    assert done.returncode == 0, done.stderr
    paths = done.stdout.strip().split(";")
    assert all(p.startswith(str(cache)) for p in paths), paths


def test_import_survives_when_nothing_is_writable(tmp_path):
    """No cache location at all (simulated: numba finds no locator): kernels compile uncached."""
    site = _read_only_copy(tmp_path)
    no_locator = "import numba.core.caching as c\nc.CacheImpl._locator_classes = []\n"
    done = _run(site, {}, prefix=no_locator)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().split(";") == ["none"] * 4
