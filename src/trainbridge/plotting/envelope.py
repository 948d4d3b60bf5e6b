"""Envelope figure of a speed sweep: max deck acceleration (and displacement) against speed.

matplotlib is imported here only (Agg backend, no display needed).
"""

from __future__ import annotations

import numpy as np

from ..codes.en1990_a2 import BALLASTED_LIMIT


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_envelope(
    result,
    ax=None,
    limit: float | None = BALLASTED_LIMIT,
    displacement: bool = False,
    label_trains: bool | None = None,
):
    """Draw max acceleration [m/s^2] against speed [km/h] for each train of a SweepResult.

    Parameters
    ----------
    result : SweepResult
    ax : matplotlib Axes, optional
        Where to draw (a new figure if ``None``).
    limit : float or None
        Horizontal limit line [m/s^2] (3.5 ballasted track, EN 1990 A2.4.4.2.1); ``None`` for none.
    displacement : bool
        Draw max displacement [mm] instead of acceleration (no limit line).
    label_trains : bool, optional
        Legend entry per train (default when there are at most 10 trains).

    Returns
    -------
    matplotlib Axes
    """
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.2))
    v = result.speeds_kmh
    order = np.argsort(v)
    field = result.max_displacement * 1e3 if displacement else result.max_acceleration
    n = len(result.trains)
    if label_trains is None:
        label_trains = n <= 10
    marker = "o" if v.size < 30 else None
    for j, name in enumerate(result.trains):
        ax.plot(
            v[order],
            field[j][order],
            lw=0.8,
            alpha=0.8 if n > 1 else 1.0,
            marker=marker,
            ms=3,
            label=name if label_trains else None,
        )
    if n > 1:
        ax.plot(v[order], field.max(axis=0)[order], color="k", lw=1.8, label="envelope")
    if limit is not None and not displacement:
        ax.axhline(limit, color="r", ls="--", lw=1.2, label=f"limit {limit:g} m/s²")
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("max displacement [mm]" if displacement else "max acceleration [m/s²]")
    ax.set_title(f"{result.model}: maxima at the output point")
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, ncol=2 if n > 5 else 1)
    return ax


def save_envelope(result, path, limit: float | None = BALLASTED_LIMIT, dpi: int = 120) -> None:
    """Write the acceleration envelope (top) and displacement envelope (bottom) to ``path`` (PNG)."""
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.5, 7.0), sharex=True)
    plot_envelope(result, ax=a1, limit=limit)
    plot_envelope(result, ax=a2, displacement=True, label_trains=False)
    a2.set_title("")
    a2.get_legend() and a2.get_legend().remove()
    fig.tight_layout()
    try:
        fig.savefig(path, dpi=dpi)
    finally:
        plt.close(fig)
