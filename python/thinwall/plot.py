"""Headless figures in the style of the paper's Fig. 1: the object seen from the side, coloured by
its stiffness map (log scale, N/m) and its scores, with the best grasps drawn as opposing arrows.

Rendering is matplotlib (Agg) 2-D polygons drawn far to near (painter's algorithm) under an
orthographic side view with two-sided Lambert shading; nothing needs a display.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

from ._files import save_figure  # noqa: E402

SCORE_CMAP = "RdYlGn"
STIFFNESS_CMAP = "viridis"


@dataclass
class Panel:
    """One picture: a mesh coloured by per-vertex ``values`` (``kind`` 'stiffness' or 'score'),
    optionally with grasps drawn on it."""
    vertices: np.ndarray
    faces: np.ndarray
    values: np.ndarray
    title: str
    kind: str = "score"
    grasps: list = field(default_factory=list)


def default_facing(up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """The viewing direction when no grasp suggests one: +y (or +x when up is near y)."""
    return np.array([0.0, 1.0, 0.0]) if abs(up[1]) < 0.9 * np.linalg.norm(up) else np.array([1.0, 0.0, 0.0])


def view_basis(up=(0.0, 0.0, 1.0), facing=None, elevation_deg=12.0):
    """(right, screen_up, depth) unit vectors of an orthographic side view: looking horizontally
    along ``facing`` (perpendicular to up; default: a fixed horizontal direction), tilted down
    by ``elevation_deg``; depth points away from the viewer."""
    up = np.asarray(up, float) / np.linalg.norm(up)
    facing = default_facing(up) if facing is None else np.asarray(facing, float)
    facing = facing - facing.dot(up) * up
    facing /= np.linalg.norm(facing)
    e = np.radians(elevation_deg)
    depth = np.cos(e) * facing - np.sin(e) * up
    right = np.cross(depth, up)
    right /= np.linalg.norm(right)
    screen_up = np.cross(right, depth)
    return right, screen_up, depth


def facing_for(grasps, up=(0.0, 0.0, 1.0)):
    """A viewing direction perpendicular to the best grasp's closing axis (its arrows then lie
    in the picture plane), or None when there is no grasp or its axis is vertical."""
    if not grasps:
        return None
    up = np.asarray(up, float) / np.linalg.norm(up)
    facing = np.cross(up, grasps[0].axis)
    return facing if np.linalg.norm(facing) > 1e-3 else None


def _power_of_ten(value, _position=None) -> str:
    """A tick label like 2x10^4."""
    mantissa, exponent = f"{value:.0e}".split("e")
    return f"${mantissa}\\times10^{{{int(exponent)}}}$" if mantissa != "1" else f"$10^{{{int(exponent)}}}$"


def _face_values(values, faces, log):
    v = np.asarray(values, float)
    if log:
        v = np.log10(np.clip(v, 1e-300, None))  # +inf (clamped) stays +inf: the top colour
    with np.errstate(invalid="ignore"):
        mean = np.mean(v[faces], axis=1)
    return 10.0 ** mean if log else mean


def project_faces(vertices, faces, basis):
    """Screen coordinates of the vertices, the face corners, unit face normals and the unit
    direction of the light every panel is shaded with."""
    right, screen_up, depth = basis
    xy = np.stack([vertices @ right, vertices @ screen_up], axis=1)
    corners = vertices[faces]
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-30)
    light = -depth + 0.6 * screen_up - 0.4 * right
    return xy, corners, normal, light / np.linalg.norm(light)


def draw_mesh(ax, vertices, faces, values, basis, cmap, norm, log=False):
    """Draws the mesh into ax, each face coloured by the mean of its vertices' values (geometric
    mean when log) and shaded; returns the ScalarMappable for a colour bar."""
    vertices = np.asarray(vertices, float)
    faces = np.asarray(faces, np.int64)
    xy, corners, normal, light = project_faces(vertices, faces, basis)
    shade = 0.5 + 0.5 * np.abs(normal @ light)
    face_values = _face_values(values, faces, log)
    mapper = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    rgba = mapper.to_rgba(np.nan_to_num(face_values, nan=norm.vmin))
    rgba[:, :3] *= shade[:, None]
    order = np.argsort(-(corners.mean(axis=1) @ basis[2]))  # far first
    polygons = PolyCollection(xy[faces[order]], facecolors=rgba[order], edgecolors=rgba[order],
                              linewidths=0.25, antialiaseds=False)
    ax.add_collection(polygons)
    pad = 0.04 * np.ptp(xy, axis=0).max()
    ax.set_xlim(xy[:, 0].min() - pad, xy[:, 0].max() + pad)
    ax.set_ylim(xy[:, 1].min() - pad, xy[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.axis("off")
    return mapper


def distinct_grasps(grasps, count, spacing, depth=None):
    """(rank, grasp) of the first ``count`` grasps whose centres lie at least ``spacing`` from
    every better one shown (rotations of one grasp about a body of revolution look alike) and,
    given the view's depth axis, whose closing axis is within 45 degrees of the picture plane."""
    shown = []
    for rank, g in enumerate(grasps, 1):
        if len(shown) == count:
            break
        if depth is not None and abs(np.dot(g.axis, depth)) > np.sqrt(0.5):
            continue
        if all(np.linalg.norm(g.centre - other.centre) >= spacing for _, other in shown):
            shown.append((rank, g))
    return shown


def draw_grasps(ax, grasps, basis, length, count=5):
    """Pairs of opposing arrows pushing on the contacts of the best ``count`` grasps with
    distinct centres, numbered by rank (the best drawn boldest)."""
    right, screen_up, depth = basis

    def to2d(p):
        return np.array([p @ right, p @ screen_up])

    for rank, g in reversed(distinct_grasps(grasps, count, 0.25 * length, depth)):
        colour = "black" if rank == 1 else "#303080"
        width = 2.2 if rank == 1 else 1.4
        for contact, push in ((g.contacts[0], g.axis), (g.contacts[1], -g.axis)):
            tail, head = to2d(contact - length * push), to2d(contact)
            ax.annotate("", xy=head, xytext=tail, zorder=10,
                        arrowprops=dict(arrowstyle="-|>", color=colour, lw=width,
                                        mutation_scale=12 + 4 * (rank == 1), shrinkA=0, shrinkB=0))
        head, tail = to2d(g.contacts[0]), to2d(g.contacts[0] - length * g.axis)
        away = (tail - head) / max(np.linalg.norm(tail - head), 1e-12)
        label = tail + 0.08 * length * away  # beyond the tail of finger 1's arrow
        ax.text(label[0], label[1], str(rank), fontsize=8, color=colour, va="center", zorder=11,
                ha="right" if away[0] < 0 else "left")


def render(panels, up=(0.0, 0.0, 1.0), facing=None, path=None, title=None, arrows=5, dpi=110):
    """A figure of side-by-side panels (see :class:`Panel`), each with a colour bar, all seen
    along ``facing`` (None: each panel faces its own best grasp, see :func:`facing_for`); saved
    to ``path`` when given. Returns the matplotlib Figure."""
    fig, axes = plt.subplots(1, len(panels), figsize=(3.6 * len(panels), 5.2), squeeze=False)
    for ax, panel in zip(axes[0], panels):
        v = np.asarray(panel.values, float)
        if panel.kind == "stiffness":
            finite = v[np.isfinite(v) & (v > 0)]
            low, high = (np.percentile(finite, 1), np.percentile(finite, 99)) if finite.size else (1, 10)
            norm, cmap, log, label = LogNorm(low, max(high, low * 1.01)), STIFFNESS_CMAP, True, "stiffness s (N/m)"
        else:
            norm, cmap, log, label = Normalize(0.0, 1.0), SCORE_CMAP, False, "score"
        basis = view_basis(up, facing if facing is not None else facing_for(panel.grasps, up))
        mapper = draw_mesh(ax, panel.vertices, panel.faces, v, basis, cmap, norm, log)
        if panel.grasps:
            height = np.ptp(np.asarray(panel.vertices) @ (np.asarray(up) / np.linalg.norm(up)))
            draw_grasps(ax, panel.grasps, basis, 0.22 * height, arrows)
        ax.set_title(panel.title, fontsize=10)
        bar = fig.colorbar(mapper, ax=ax, orientation="horizontal", fraction=0.05, pad=0.02,
                           shrink=0.85)
        if log:
            bar.ax.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
            bar.ax.xaxis.set_major_formatter(FuncFormatter(_power_of_ten))
            bar.ax.xaxis.set_minor_formatter(NullFormatter())
        bar.set_label(label, fontsize=8)
        bar.ax.tick_params(labelsize=7)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.95 if title else 1))
    if path is not None:
        save_figure(fig, path, dpi)
        plt.close(fig)
    return fig


def score_figure(smap, maps, grasps=(), path=None, title=None, up=(0.0, 0.0, 1.0), arrows=5):
    """The paper's Fig. 1 for one object: (a) stiffness map, (b) grasp score S_G with the best
    grasps as arrows, (c) deformation score S_d."""
    mesh = smap.mesh
    vertices, faces = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    panels = [Panel(vertices, faces, np.asarray(smap.stiffness), "(a) stiffness map", "stiffness"),
              Panel(vertices, faces, maps["S_G"], "(b) grasp score $S_G$", "score", list(grasps)),
              Panel(vertices, faces, maps["S_d"], "(c) deformation score $S_d$", "score")]
    facing = facing_for(list(grasps), up)
    return render(panels, up=up, facing=default_facing(up) if facing is None else facing,
                  path=path, title=title, arrows=arrows)
