"""The gripper drawn over the Fig. 1-style score figure: the object's panels as in
:func:`thinwall.plot.score_figure`, with the gripper's collision surface at the best grasp's pose
over panel (b), semi-transparent grey."""
from __future__ import annotations

import numpy as np
from matplotlib.collections import PolyCollection

from ._files import save_figure
from .plot import default_facing, facing_for, project_faces, render, score_figure, view_basis


def draw_gripper(ax, vertices, faces, basis, colour=(0.35, 0.35, 0.4), alpha=0.55):
    """Draws a gripper surface (far to near, shaded) on top of what ax already shows."""
    xy, corners, normal, light = project_faces(vertices, faces, basis)
    shade = 0.45 + 0.55 * np.abs(normal @ light)
    rgba = np.zeros((len(faces), 4))
    rgba[:, :3] = np.asarray(colour)[None, :] * shade[:, None]
    rgba[:, 3] = alpha
    order = np.argsort(-(corners.mean(axis=1) @ basis[2]))
    ax.add_collection(PolyCollection(xy[faces[order]], facecolors=rgba[order], edgecolors="none",
                                     zorder=5))
    both = np.vstack([xy, np.column_stack([ax.get_xlim(), ax.get_ylim()])])
    pad = 0.03 * np.ptp(both, axis=0).max()
    ax.set_xlim(both[:, 0].min() - pad, both[:, 0].max() + pad)
    ax.set_ylim(both[:, 1].min() - pad, both[:, 1].max() + pad)


def gripper_figure(smap, maps, grasps, gripper, path=None, title=None, up=(0.0, 0.0, 1.0),
                   arrows=5):
    """:func:`thinwall.plot.score_figure` with the gripper at the best grasp over panel (b)."""
    if not grasps:
        return score_figure(smap, maps, grasps, path=path, title=title, up=up, arrows=arrows)
    fig = score_figure(smap, maps, grasps, path=None, title=title, up=up, arrows=arrows)
    best = grasps[0]
    vertices, faces = gripper.surface(best.pose, best.width)
    if len(faces):
        draw_gripper(fig.axes[1], vertices, faces, view_basis(up, facing_for(list(grasps), up)))
    if path is not None:
        save_figure(fig, path, 110)
        import matplotlib.pyplot as plt
        plt.close(fig)
    return fig


def hand_figure(smap, maps, grasps, hand, path=None, title=None, up=(0.0, 0.0, 1.0)):
    """:func:`thinwall.plot.score_figure` with the hand closed at the best hand grasp over
    panel (b) (the figure's default view)."""
    fig = score_figure(smap, maps, (), path=None, title=title, up=up)
    if grasps:
        best = grasps[0]
        vertices, faces = hand.surface(best.pose, best.joints)
        draw_gripper(fig.axes[1], vertices, faces, view_basis(up, default_facing(up)))
    if path is not None:
        save_figure(fig, path, 110)
        import matplotlib.pyplot as plt
        plt.close(fig)
    return fig


__all__ = ["draw_gripper", "gripper_figure", "hand_figure", "render"]
