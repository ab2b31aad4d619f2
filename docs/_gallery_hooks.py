"""sphinx-gallery hooks: each gallery script's PNGs become the pictures on its page.

The scripts write their figures into ``$SHADEKIT_GALLERY_OUT`` (and close their
plotters), so instead of scraping live figures the scraper picks up every PNG the
block just wrote, in the order written.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

_state = {"dir": None, "seen": {}}


def reset(gallery_conf, fname):
    """Before and after each script: a fresh output folder, no figures left open."""
    import matplotlib.pyplot as plt
    import pyvista

    plt.close("all")
    pyvista.close_all()
    _state["dir"] = Path(tempfile.mkdtemp(prefix="shadekit-gallery-"))
    _state["seen"] = {}
    os.environ["SHADEKIT_GALLERY_OUT"] = str(_state["dir"])


def png_scraper(block, block_vars, gallery_conf):
    """The PNGs written (or rewritten) since the previous block, as sphinx-gallery images."""
    from sphinx_gallery.scrapers import figure_rst

    folder = _state["dir"]
    if folder is None:
        return ""
    fresh = []
    for path in sorted(folder.rglob("*.png"), key=lambda p: p.stat().st_mtime_ns):
        stamp = path.stat().st_mtime_ns
        if _state["seen"].get(path) != stamp:
            _state["seen"][path] = stamp
            fresh.append(path)
    names = []
    for path in fresh:
        target = next(block_vars["image_path_iterator"])
        shutil.copyfile(path, target)
        names.append(target)
    return figure_rst(names, gallery_conf["src_dir"])
