"""Draws docs/figures/pinch_curves.png for docs/validation.md: the nonlinear pinch curves of the
containers of issue 14, as tests/python/test_pinch_curve.py computes them (plain and banded cup
rims at resolution 48, the bottle of 80 mm diameter at mid-body at resolution 32 with the issue's
CalculiX figures), each against its linear line, delta_max and F_G = 10 N:

    .venv/bin/python docs/make_pinch_figures.py
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from thinwall import shapes  # noqa: E402
from thinwall._files import save_figure  # noqa: E402
from thinwall.curve_plot import draw_curve  # noqa: E402
from thinwall.model import Model  # noqa: E402

FIGURE = Path(__file__).resolve().parents[1] / "docs" / "figures" / "pinch_curves.png"
DELTA_MAX = 5e-3


def wall_vertex(model, height):
    """The wall vertex (normal within ~11 degrees of horizontal) nearest the height."""
    v, n = np.asarray(model.mesh.vertices), np.asarray(model.mesh.normals)
    wall = np.where(np.abs(n[:, 2]) < 0.2)[0]
    return int(wall[np.argmin(np.abs(v[wall, 2] - height))])


def main():
    cases = [("plain cup, rim", shapes.cup(rim="none", resolution=48), 0.1, 2 * DELTA_MAX),
             ("banded cup, rim", shapes.cup(rim="band", resolution=48), 0.1, 2 * DELTA_MAX),
             ("bottle (80 mm), mid-body", shapes.bottle(radius=0.04, resolution=32), 0.07, 1.2 * DELTA_MAX)]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    for ax, (title, (mesh, thickness), height, reach) in zip(axes, cases):
        model = Model(mesh, thickness=thickness)
        curve = model.pinch_curve(wall_vertex(model, height), force_max=10.0, steps=20,
                                  max_deflection=reach)
        draw_curve(ax, curve, delta_max=DELTA_MAX, grip_force=10.0)
        if title.startswith("bottle"):
            ax.plot([3.7, 5.0], [5.0, 6.7], "s", color="tab:green", label="CalculiX NLGEOM (issue 14)")
        ax.set_xlim(0, 1e3 * reach)
        ax.set_ylim(min(0.0, float(np.min(curve.force))), 12)
        ax.set_title(f"{title} (PET, 0.35 mm)", fontsize=10)
        ax.set_xlabel("deflection |u_x| (mm)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
        print(f"{title}: {curve}")
    axes[0].set_ylabel("pinch force F (N)")
    fig.tight_layout()
    save_figure(fig, FIGURE, 110)
    print(f"wrote {FIGURE}")


if __name__ == "__main__":
    main()
