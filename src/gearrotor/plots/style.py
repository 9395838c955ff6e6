"""A paper-like figure style and the one way figures are written to disk.

The style (serif STIX text, inward ticks on all four sides, thin lines, small
sizes for a journal column) is applied with :func:`paper_style` around the
creation of a figure; :func:`save_figure` writes a PNG and an SVG next to each
other with reproducible metadata.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import matplotlib as mpl
from matplotlib.figure import Figure

__all__ = [
    "EXCITATION_STYLES",
    "PAPER_RC",
    "WHIRL_COLORS",
    "new_figure",
    "paper_style",
    "save_figure",
]

#: Matplotlib rc settings of the paper style.
PAPER_RC: dict[str, object] = {
    "font.family": "serif",
    "font.serif": ["STIXGeneral", "DejaVu Serif"],
    "mathtext.fontset": "stix",
    "font.size": 9.0,
    "axes.labelsize": 9.0,
    "axes.titlesize": 9.0,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "xtick.minor.visible": True,
    "ytick.minor.visible": True,
    "xtick.major.size": 3.5,
    "ytick.major.size": 3.5,
    "xtick.minor.size": 2.0,
    "ytick.minor.size": 2.0,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.minor.width": 0.5,
    "ytick.minor.width": 0.5,
    "axes.linewidth": 0.6,
    "lines.linewidth": 1.0,
    "lines.markersize": 4.0,
    "grid.linewidth": 0.4,
    "legend.frameon": False,
    "figure.dpi": 100.0,
    "savefig.dpi": 300.0,
    "savefig.bbox": "tight",
    "svg.fonttype": "path",
    "svg.hashsalt": "gearrotor",
}

#: Line colour of each whirl label of a Campbell diagram ("" = no mode there).
WHIRL_COLORS: dict[str, str] = {
    "forward": "#b2182b",
    "backward": "#2166ac",
    "torsional": "#1b7837",
    "mixed": "#7f7f7f",
    "": "#bdbdbd",
}

#: Line style and legend label of each excitation line of a Campbell diagram.
EXCITATION_STYLES: dict[str, dict[str, object]] = {
    "rotor1_1x": {"color": "black", "linestyle": "-", "label": "1× rotor 1"},
    "rotor2_1x": {"color": "black", "linestyle": "--", "label": "1× rotor 2"},
    "mesh": {"color": "black", "linestyle": "-.", "label": "mesh $z_1 f_1$"},
}


@contextmanager
def paper_style() -> Iterator[None]:
    """Context in which figures and artists are created in the paper style."""
    with mpl.rc_context(PAPER_RC):
        yield


def new_figure(width: float = 3.5, height: float = 2.6, **subplots: object) -> Figure:
    """A pyplot-free :class:`~matplotlib.figure.Figure` of ``width`` x ``height`` [inch].

    Call inside :func:`paper_style`. Keyword arguments go to
    :meth:`Figure.subplots`; the figure is not registered with pyplot, so it
    needs no closing.
    """
    fig = Figure(figsize=(width, height), layout="constrained")
    fig.subplots(**subplots)
    return fig


def save_figure(fig: Figure, path_without_suffix: str | Path, *, dpi: float | None = None,
                formats: tuple[str, ...] = ("png", "svg")) -> tuple[Path, ...]:
    """Write ``fig`` as ``<path>.png`` (300 dpi) and ``<path>.svg``.

    Parent folders are created. The SVG carries no date, so rewriting an
    unchanged figure gives an identical file.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path_without_suffix : str or Path
        Target path without a suffix, e.g. ``out/figures/campbell``.
    dpi : float, optional
        Resolution of the PNG [dots per inch] (default: the style's 300; the report
        embeds its figures at a lower one).
    formats : tuple of {"png", "svg"}
        The files written, in this order (default: both).

    Returns
    -------
    tuple of Path
        The paths written, one per format (the PNG and the SVG by default).

    Raises
    ------
    ValueError
        If the path ends in an image suffix (".png", ".svg", ".pdf", ...).
    """
    base = Path(path_without_suffix)
    if base.suffix.lower() in {".png", ".svg", ".pdf", ".eps", ".jpg", ".jpeg", ".tif", ".tiff"}:
        raise ValueError(
            f"save_figure writes both .png and .svg: give the path without a suffix, "
            f"got {str(base)!r} (use {str(base.with_suffix(''))!r})"
        )
    unknown = [f for f in formats if f not in _METADATA]
    if unknown or not formats:
        raise ValueError(f"formats must be among {', '.join(_METADATA)}, got {formats!r}")
    base.parent.mkdir(parents=True, exist_ok=True)
    paths = tuple(base.with_name(f"{base.name}.{kind}") for kind in formats)
    with paper_style():
        for kind, path in zip(formats, paths, strict=True):
            fig.savefig(path, format=kind, metadata=_METADATA[kind],
                        **({"dpi": dpi} if dpi is not None and kind == "png" else {}))
    return paths


#: Metadata that would make a rewritten, unchanged figure differ (software version, date).
_METADATA: dict[str, dict[str, None]] = {"png": {"Software": None}, "svg": {"Date": None}}
