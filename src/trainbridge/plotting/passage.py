"""Time history of one passage: deck displacement and acceleration against time.

Called by :meth:`trainbridge.passage_result.PassageResult.plot`. matplotlib
is imported here only (Agg backend).
"""

from __future__ import annotations

from ..codes.en1990_a2 import BALLASTED_LIMIT


def plot_passage(result, ax=None, limit: float | None = BALLASTED_LIMIT):
    """Draw ``w(x_out, t)`` [mm] and ``w''(x_out, t)`` [m/s^2] of a PassageResult.

    Parameters
    ----------
    result : PassageResult
    ax : sequence of two Axes, or one Axes, optional
        Two axes: displacement on the first, acceleration on the second; one
        axes: acceleration only; ``None``: a new figure with two panels.
    limit : float or None
        +/- acceleration limit lines [m/s^2] (3.5 ballasted track).

    Returns
    -------
    the axes drawn on (a tuple of two, or one Axes)
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if ax is None:
        _, axes = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True)
    elif hasattr(ax, "__len__"):
        axes = tuple(ax)
    else:
        axes = (None, ax)
    t = result.time
    title = (
        f"{result.train}, {result.model}, {result.speed * 3.6:g} km/h, x = {result.position_m:g} m"
    )
    if axes[0] is not None:
        axes[0].plot(t, result.displacement * 1e3, lw=0.9)
        axes[0].set_ylabel("displacement [mm]\n(positive down)")
        axes[0].grid(True, alpha=0.3)
        axes[0].set_title(title)
    a = axes[1]
    a.plot(t, result.acceleration, lw=0.7, color="C1")
    if limit is not None:
        for s in (1, -1):
            a.axhline(s * limit, color="r", ls="--", lw=1.0)
    a.set_xlabel("time [s] (0 = first axle enters)")
    a.set_ylabel("acceleration [m/s²]")
    a.grid(True, alpha=0.3)
    if axes[0] is None:
        a.set_title(title)
    return axes if axes[0] is not None else a
