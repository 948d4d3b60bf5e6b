"""Figure of a fatigue verification: the bending stress history of the governing train."""

from __future__ import annotations

import io


def stress_history_png(result, dpi: int = 110) -> bytes:
    """PNG of the stress [N/mm^2] at the reading point over time for the governing train."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = next(r for r in result.trains if r.name == result.governing_train)
    fig, ax = plt.subplots(figsize=(8, 3.2))
    ax.plot(t.time, t.stress, lw=0.8)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("bending stress M / W [N/mm$^2$]")
    ax.set_title(f"{t.name} at {t.speed_kmh:g} km/h, x = {result.position_m:.2f} m")
    ax.grid(alpha=0.3)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()
