"""The figure of a nonlinear pinch curve (``thinwall curve``): force against deflection, the
linear model's line F = s(x) |u_x|, delta_max, the grip force F_G, the first limit or
bifurcation point and where the tangent halved."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ._files import save_figure  # noqa: E402


def draw_curve(ax, curve, delta_max=5e-3, grip_force=None, label="nonlinear"):
    """Draws one curve (deflection in mm against force in N) with its linear line, delta_max,
    F_G and its critical and half-tangent points on ax."""
    d = 1e3 * np.asarray(curve.deflection)
    line, = ax.plot(d, curve.force, "-", lw=1.8, label=f"{label} (EICR shell)")
    top = max(float(np.max(curve.force)), grip_force or 0.0) * 1.1
    linear_d = np.array([0.0, 1e3 * top / curve.linear_stiffness])
    ax.plot(linear_d, [0.0, top], "--", color=line.get_color(), lw=1, alpha=0.7,
            label=f"linear, s(x) = {curve.linear_stiffness:.0f} N/m")
    ax.axvline(1e3 * delta_max, color="0.4", lw=1, ls=":", label=f"δ_max = {1e3 * delta_max:g} mm")
    if grip_force is not None:
        ax.axhline(grip_force, color="tab:red", lw=1, ls=":", label=f"F_G = {grip_force:g} N")
    if curve.critical:
        ax.plot(1e3 * curve.critical_deflection, curve.critical_force, "v", color="k", ms=8,
                label=f"{curve.critical} point, {curve.critical_force:.2f} N")
    if curve.half_stiffness_force is not None:
        ax.plot(1e3 * curve.half_stiffness_deflection, curve.half_stiffness_force, "o", mfc="none",
                color=line.get_color(), ms=7, label=f"tangent halved, {curve.half_stiffness_force:.2f} N")


def curve_figure(curve, path=None, delta_max=5e-3, grip_force=None, title=None, dpi=110):
    """A one-panel figure of a pinch curve, written to path when given; returns the figure."""
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    draw_curve(ax, curve, delta_max=delta_max, grip_force=grip_force)
    ax.set_xlabel("deflection |u_x| (mm)")
    ax.set_ylabel("pinch force F (N)")
    reach = 1e3 * max(float(np.max(curve.deflection)), 1.2 * delta_max)
    ax.set_xlim(0, reach)
    ax.set_ylim(bottom=min(0.0, float(np.min(curve.force))))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    partner = "single-point load" if curve.partner < 0 else f"partner {curve.partner}"
    ax.set_title(title or f"pinch curve at vertex {curve.vertex} ({partner})", fontsize=10)
    fig.tight_layout()
    if path:
        save_figure(fig, path, dpi)
    return fig
