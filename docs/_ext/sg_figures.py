"""A sphinx-gallery image scraper for matplotlib Figures made without pyplot.

:mod:`ambcontact.report` builds every figure with
:class:`matplotlib.figure.Figure` directly (headless, no global state), so
sphinx-gallery's matplotlib scraper, which looks only at pyplot's figures,
does not see them. This scraper looks for such figures among the tutorial's
variables (also inside dicts, lists and tuples) after each code block and
writes each new one once.
"""

from __future__ import annotations

import weakref

from matplotlib.figure import Figure
from sphinx_gallery.scrapers import figure_rst

_SEEN: weakref.WeakSet = weakref.WeakSet()


def _figures(namespace: dict) -> list[Figure]:
    found: list[Figure] = []

    def visit(value, depth: int) -> None:
        if isinstance(value, Figure):
            if value.canvas.manager is None and value not in found:  # not pyplot's
                found.append(value)
        elif depth < 2 and isinstance(value, dict):
            for v in value.values():
                visit(v, depth + 1)
        elif depth < 2 and isinstance(value, (list, tuple)):
            for v in value:
                visit(v, depth + 1)

    for name, value in namespace.items():
        if not name.startswith("__"):
            visit(value, 0)
    return found


def figure_scraper(block, block_vars, gallery_conf, **kwargs):
    """Save the Figures that appeared in this block; return their reST."""
    new = [f for f in _figures(block_vars["example_globals"]) if f not in _SEEN]
    paths = []
    for fig, path in zip(new, block_vars["image_path_iterator"], strict=False):
        fig.savefig(path, dpi=100)
        _SEEN.add(fig)
        paths.append(path)
    if not paths:
        return ""
    return figure_rst(paths, gallery_conf["src_dir"])
