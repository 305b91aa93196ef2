"""graspnetAPI ``GraspGroup`` arrays: an (N,17) float64 ``.npy`` that ``GraspGroup().from_npy``
loads; each row is score, width, height, depth, rotation (3x3, row-major), translation (3),
object_id. The rotation is graspnetAPI's gripper frame (x approach, y closing, z = x x y) and the
translation the grasp point between the fingers (our contact midpoint)."""
from __future__ import annotations

import numpy as np

from .document import arrays
from .frames import GRASPNET_IN_GRASP, from_consumer, to_consumer

ROW = 17
DEFAULT_HEIGHT = 0.02   # graspnetAPI's default Grasp() height and depth (m)
DEFAULT_DEPTH = 0.02


def write(document: dict, out, object_id=-1, height=DEFAULT_HEIGHT, depth=DEFAULT_DEPTH) -> None:
    """Write the document's grasps as a GraspGroup array (score = S_G) onto the binary file ``out``."""
    a = arrays(document)
    frames = to_consumer(a["frames"], GRASPNET_IN_GRASP)
    n = len(frames)
    rows = np.empty((n, ROW))
    rows[:, 0] = a["S_G"]
    rows[:, 1] = a["widths"]
    rows[:, 2] = height
    rows[:, 3] = depth
    rows[:, 4:13] = frames[:, :3, :3].reshape(n, 9)
    rows[:, 13:16] = frames[:, :3, 3]
    rows[:, 16] = object_id
    np.save(out, rows)


def read(path) -> dict:
    """``{"rows": (N,17), "frames": grasp frames, "S_G", "widths", "object_id"}`` from a
    GraspGroup ``.npy``."""
    rows = np.load(path, allow_pickle=False)
    if rows.ndim != 2 or rows.shape[1] != ROW:
        raise ValueError(f"{path}: a GraspGroup array has shape (N, {ROW}), got {rows.shape}")
    n = len(rows)
    frames = np.tile(np.eye(4), (n, 1, 1))
    frames[:, :3, :3] = rows[:, 4:13].reshape(n, 3, 3)
    frames[:, :3, 3] = rows[:, 13:16]
    return {"rows": rows, "frames": from_consumer(frames, GRASPNET_IN_GRASP), "S_G": rows[:, 0].copy(),
            "widths": rows[:, 1].copy(), "object_id": rows[:, 16].astype(int)}
