"""Draws docs/figures/export_frames.png for docs/databases.md: the best two_tip grasp on the
built-in cup, exported in each format, each panel drawing that consumer's gripper schematic in
its own frame read back from the exported file (so the fingers landing on the contacts is the
round trip made visible):

    .venv/bin/python docs/make_export_figure.py
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import thinwall  # noqa: E402
from thinwall import export, shapes  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIGURE = ROOT / "docs" / "figures" / "export_frames.png"
AXIS = 0.04  # drawn length of each frame axis (m)
HALF_RANGE = 0.12  # half the side of the drawn box (m)


def panda_lines(width):
    """ACRONYM / Contact-GraspNet Panda schematic in its frame: stem, palm, two fingers."""
    half, palm, tip = width / 2, 0.066, 0.1034 + 0.009
    return [[(0, 0, 0), (0, 0, palm)], [(-half, 0, palm), (half, 0, palm)],
            [(-half, 0, palm), (-half, 0, tip)], [(half, 0, palm), (half, 0, tip)]]


def graspnet_lines(width, depth=0.02):
    """graspnetAPI's plot_gripper_pro_max outline: fingers along x at y = +-width/2."""
    half, base = width / 2, 0.02
    return [[(-base - 0.04, 0, 0), (-base, 0, 0)], [(-base, -half, 0), (-base, half, 0)],
            [(-base, -half, 0), (depth, -half, 0)], [(-base, half, 0), (depth, half, 0)]]


def thinwall_lines(width):
    """DESIGN §7 grasp frame: the two fingertips at x = +-width/2 and the approach behind."""
    half = width / 2
    return [[(-half, 0, -0.03), (-half, 0, 0)], [(half, 0, -0.03), (half, 0, 0)],
            [(-half, 0, -0.03), (half, 0, -0.03)], [(0, 0, -0.06), (0, 0, -0.03)]]


def draw(ax, mesh, contacts, frame, lines, title):
    v = np.asarray(mesh.vertices)
    ax.scatter(*v[::3].T, s=0.3, c="0.8")
    ax.scatter(*contacts.T, s=40, c="k", marker="o", depthshade=False, label="contacts")
    for a, b in lines:
        p = frame[:3, :3] @ np.array([a, b]).T + frame[:3, 3:4]
        ax.plot(*p, c="tab:orange", lw=2.5)
    for column, colour, name in zip(range(3), ("tab:red", "tab:green", "tab:blue"), "xyz"):
        tip = frame[:3, 3] + AXIS * frame[:3, column]
        ax.plot(*np.array([frame[:3, 3], tip]).T, c=colour, lw=2)
        ax.text(*tip, name, color=colour)
    centre = contacts.mean(axis=0)
    for set_lim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        set_lim(c - HALF_RANGE, c + HALF_RANGE)
    ax.set_box_aspect((1, 1, 1))
    ax.set_title(title, fontsize=9)
    ax.set_xticklabels([])
    ax.set_yticklabels([])
    ax.set_zticklabels([])


def main() -> None:
    mesh, field = shapes.cup(resolution=48)
    smap = thinwall.Model(mesh, thickness=field).stiffness_map(force=10.0)
    gripper = thinwall.Gripper.from_urdf(ROOT / "grippers" / "two_tip" / "two_tip.urdf")
    document = export.grasps_document(thinwall.plan(smap, gripper, force=10.0, top=1), gripper)
    grasp = document["grasps"][0]
    contacts, width = np.array(grasp["contacts"]), grasp["width"]
    with tempfile.TemporaryDirectory() as scratch:
        back = {f: export.read(f, export.export(document, f, Path(scratch) / f"g{s}"))
                for f, (_, s) in export.FORMATS.items()}
    panels = [
        (np.array(grasp["grasp_frame"]), thinwall_lines(width), "thinwall (DESIGN §7): x closing, z approach,\n"
         "origin at the contact midpoint"),
        (back["acronym"]["transforms"][0], panda_lines(width), "ACRONYM HDF5 / Contact-GraspNet:\nPanda frame, "
         "contacts 0.1034 m along z"),
        (np.vstack([np.hstack([back["graspnet"]["rows"][0, 4:13].reshape(3, 3),
                               back["graspnet"]["rows"][0, 13:16, None]]), [0, 0, 0, 1]]),
         graspnet_lines(width), "graspnetAPI GraspGroup: x approach,\ny closing, origin between the fingers"),
        (back["moveit"]["poses"][0], [], "MoveIt grasp_pose: the gripper's root link\n"
         f"({gripper.root_link})"),
    ]
    # Look along the grasp frame's y (fingers and approach in view), tilted a little.
    view = np.array(grasp["grasp_frame"])[:3, :3] @ np.array([0.3, -1.0, 0.35])
    azimuth, elevation = np.degrees(np.arctan2(view[1], view[0])), np.degrees(np.arcsin(view[2] / np.linalg.norm(view)))
    figure = plt.figure(figsize=(13, 4.2))
    for i, (frame, lines, title) in enumerate(panels):
        ax = figure.add_subplot(1, 4, i + 1, projection="3d")
        ax.view_init(elev=elevation, azim=azimuth)
        draw(ax, mesh, contacts, frame, lines, title)
    figure.suptitle(f"One grasp (two_tip on the built-in cup, width {width * 1e3:.1f} mm, "
                    f"S_G {grasp['scores']['S_G']:.3f}) in each exporter's gripper frame", fontsize=10)
    figure.subplots_adjust(left=0.01, right=0.99, top=0.85, bottom=0.02, wspace=0.05)
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(FIGURE, dpi=110)
    print(f"wrote {FIGURE}")


if __name__ == "__main__":
    main()
