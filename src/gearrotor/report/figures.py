"""The report's figures: only those it shows, at a screen resolution, drawn again only when
their data changed.

Each analysis of :mod:`gearrotor.report.runner` names the figures the report shows as
:class:`FigureSource` (the API result that draws it, the figure's name among the result's
figures, and the datasets it is drawn from).  :func:`write_figures` writes each one as
``DIR/figures/<key>.png`` (and ``.svg`` when asked) and records in
``DIR/figures/figures.json`` the fingerprint of what it was drawn from: the bytes of
every variable and coordinate of its datasets, the resolution, the formats, the package
version and the source text of :mod:`gearrotor.plots`.  A figure whose fingerprint is
unchanged and whose files exist is not drawn again, so a second run into the same
directory (every store complete and unchanged) draws nothing.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["MANIFEST", "FigureSource", "dataset_digest", "write_figures"]

#: The fingerprints of the figures written, in ``DIR/figures``.
MANIFEST = "figures.json"


@dataclass(frozen=True)
class FigureSource:
    """How to draw one figure of the report.

    ``result``: the API result (its ``figures()`` draws it); ``name``: the figure's key in
    ``result.figures()``; ``datasets``: what the figure is drawn from (its fingerprint).
    """

    result: Any
    name: str
    datasets: tuple[Any, ...]


def dataset_digest(datasets: Sequence[Any]) -> str:
    """SHA-256 of the names, dtypes, shapes and bytes of every variable and coordinate.

    Attributes are left out (a store's attributes carry its run history, which grows on
    every run); the values are what a figure draws.
    """
    import numpy as np

    digest = hashlib.sha256()
    for ds in datasets:
        for name in sorted(map(str, ds.variables)):
            values = np.ascontiguousarray(ds.variables[name].values)
            digest.update(f"{name}|{values.dtype.str}|{values.shape}|".encode())
            digest.update(values.tobytes() if values.dtype != object else repr(
                values.tolist()).encode())
    return digest.hexdigest()


def _code_digest() -> str:
    """The package version and the source text of gearrotor.plots (the drawing code)."""
    from importlib.metadata import PackageNotFoundError, version

    import gearrotor.plots

    try:
        text = version("gearrotor")
    except PackageNotFoundError:
        text = "unknown"
    digest = hashlib.sha256(text.encode())
    for path in sorted(Path(gearrotor.plots.__file__).parent.glob("*.py")):
        digest.update(path.name.encode() + path.read_bytes())
    return digest.hexdigest()


def write_figures(sources: Mapping[str, FigureSource], directory: str | Path, *,
                  dpi: float, svg: bool = False) -> tuple[dict[str, Path], list[str], float]:
    """Write the figures whose data changed; keep the others.

    Parameters
    ----------
    sources : mapping
        Report figure key (``fig2``, ``bifurcation_base``...) -> :class:`FigureSource`.
    directory : str or Path
        ``DIR/figures`` (created).
    dpi : float
        Resolution of the PNG files [dots per inch].
    svg : bool
        Write an SVG beside each PNG.

    Returns
    -------
    tuple
        The PNG of every key, the keys drawn by this call, and the time spent drawing [s].
    """
    from gearrotor.plots.style import save_figure

    started = time.perf_counter()
    folder = Path(directory)
    folder.mkdir(parents=True, exist_ok=True)
    manifest_path = folder / MANIFEST
    try:
        manifest = json.loads(manifest_path.read_text())
    except (OSError, ValueError):
        manifest = {}
    formats = ("png", "svg") if svg else ("png",)
    code = _code_digest()
    pngs, drawn, figures = {}, [], {}  # figures: id(result) -> its figures, drawn once
    for key, source in sources.items():
        stamp = hashlib.sha256(json.dumps(
            [source.name, dataset_digest(source.datasets), dpi, formats, code]).encode()
        ).hexdigest()
        paths = [folder / f"{key}.{kind}" for kind in formats]
        if manifest.get(key) != stamp or not all(p.exists() for p in paths):
            manifest.pop(key, None)  # a figure being rewritten has no valid stamp
            manifest_path.write_text(json.dumps(manifest, indent=1, sort_keys=True) + "\n")
            if id(source.result) not in figures:
                figures[id(source.result)] = source.result.figures()
            save_figure(figures[id(source.result)][source.name], folder / key, dpi=dpi,
                        formats=formats)
            manifest[key] = stamp
            drawn.append(key)
        pngs[key] = folder / f"{key}.png"
    manifest_path.write_text(json.dumps(manifest, indent=1, sort_keys=True) + "\n")
    return pngs, drawn, time.perf_counter() - started
