"""Figures of the critical maps (paper Figs. 10, 13) and of the sensitivity chart (Fig. 14).

Draw only: the data come from a store of :func:`gearrotor.analysis.critical.critical_point`
(over the speed) and from :func:`gearrotor.analysis.sensitivity.variation_rates`.  Every
data artist carries a gid so that tests and users can find what was drawn.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from gearrotor.plots.style import new_figure, paper_style
from gearrotor.plots.sweep import sweep_x_axis

__all__ = ["plot_critical_map", "plot_sensitivity"]


def plot_critical_map(ds: xr.Dataset, *, scale: float, y_label: str,
                      chaotic_side: str) -> Figure:
    """The critical value against the speed, with the final bisection bracket.

    Parameters
    ----------
    ds : xarray.Dataset
        A critical-search store (``critical``, ``bracket_low``, ``bracket_high``,
        ``status``, ``done``) over ``speed``.
    scale : float
        Factor from the SI value to the plotted one (1e3 for cP, 1/rated torque for
        the dimensionless torque) [-].
    y_label : str
        Label of the y axis.
    chaotic_side : {"below", "above"}
        Where chaos lies; the chaotic side of the curve is shaded.

    Returns
    -------
    matplotlib.figure.Figure
        gids: ``critical`` (the curve, bracketed speeds), ``bracket`` (the band
        between the bracket ends), ``never_chaotic`` (markers at the range end on
        the chaotic side: no chaos anywhere in the range), ``always_chaotic``
        (markers at the other end) and ``range`` (dotted lines at the range searched).
    """
    _, speeds, x_label = sweep_x_axis(ds)
    done = np.asarray(ds["done"].values, dtype=bool)
    status = np.where(done, np.asarray(ds["status"].values), -1)
    meanings = ds["status"].attrs.get("flag_meanings", "").split()
    code = {name: i for i, name in enumerate(meanings)}
    low = np.asarray(ds["bracket_low"].values, dtype=float) * scale
    high = np.asarray(ds["bracket_high"].values, dtype=float) * scale
    critical = np.asarray(ds["critical"].values, dtype=float) * scale
    bracketed = status == code.get("bracketed", 0)
    never = status == code.get("never_chaotic", 1)
    always = status == code.get("always_chaotic", 2)
    with paper_style():
        fig = new_figure(3.5, 2.6)
        ax = fig.axes[0]
        ax.plot(speeds, np.where(bracketed, critical, np.nan), color="black", marker="o",
                markersize=2.5, label="critical value", gid="critical")
        ax.fill_between(speeds, np.where(bracketed, low, np.nan),
                        np.where(bracketed, high, np.nan), color="0.75", linewidth=0,
                        label="bisection bracket", gid="bracket")
        edge_never = low if chaotic_side == "below" else high
        edge_always = high if chaotic_side == "below" else low
        if never.any():
            ax.plot(speeds[never], edge_never[never], linestyle="none", marker="v" if
                    chaotic_side == "below" else "^", color="#2166ac", markersize=3,
                    label="no chaos in the range", gid="never_chaotic")
        if always.any():
            ax.plot(speeds[always], edge_always[always], linestyle="none", marker="x",
                    color="#b2182b", markersize=3, label="chaotic over the range",
                    gid="always_chaotic")
        tried = np.asarray(ds["evaluated_value"].values, dtype=float)[done] * scale
        if np.isfinite(tried).any():  # the searched range, so that "no chaos" has a scale
            for edge in (np.nanmin(tried), np.nanmax(tried)):
                ax.axhline(edge, color="0.5", linestyle=":", linewidth=0.6, gid="range")
            ax.set_ylim(*_padded(np.nanmin(tried), np.nanmax(tried)))
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
        ax.set_title(f"chaos {chaotic_side} the curve; dotted: range searched", loc="left")
        ax.legend(loc="best")
    return fig


def _padded(low: float, high: float) -> tuple[float, float]:
    pad = 0.05 * (high - low) if high > low else 0.05 * abs(high) + 1e-12
    return low - pad, high + pad


def plot_sensitivity(rates: dict[str, tuple[np.ndarray, np.ndarray]]) -> Figure:
    """|ΔQ/Q| against the parameter variation rate, one series per parameter (Fig. 14).

    Parameters
    ----------
    rates : dict of str to (array, array)
        Parameter label (e.g. "viscosity |Δη/η0|") -> (parameter variation rates,
        chaotic-range variation rates) [-]; NaN rates (no chaos at the base value)
        are not drawn.

    Returns
    -------
    matplotlib.figure.Figure
        One marker line per parameter with gid ``sensitivity_<index>``; when no rate
        is defined (no chaos at the base point), a note with gid ``undefined_note``.
    """
    with paper_style():
        fig = new_figure(3.5, 2.6)
        ax = fig.axes[0]
        for i, (label, (p, q)) in enumerate(rates.items()):
            order = np.argsort(p, kind="stable")
            ax.plot(np.asarray(p)[order], np.asarray(q)[order], marker=("o", "s", "^")[i % 3],
                    linestyle=("-", "--", ":")[i % 3], color="black", markersize=3,
                    label=label, gid=f"sensitivity_{i}")
        ax.set_xlabel("parameter variation rate [-]")
        ax.set_ylabel(r"chaotic speed range variation $|\Delta Q/Q|$ [-]")
        drawn = [np.asarray(q, float) for _, q in rates.values()]
        if not any(np.isfinite(q).any() for q in drawn):
            # Q = 0 at the base point: say so instead of leaving an empty chart.
            top = max((float(np.nanmax(p)) for p, _ in rates.values() if len(p)), default=1.0)
            ax.set_xlim(0.0, 1.1 * top if top > 0 else 1.0)
            ax.set_ylim(0.0, 1.0)
            ax.text(0.5, 0.5, "no chaotic speed at the base point:\n"
                    r"$Q = 0$, so $|\Delta Q/Q|$ is undefined", transform=ax.transAxes,
                    ha="center", va="center", gid="undefined_note")
        ax.legend(loc="best")
    return fig
