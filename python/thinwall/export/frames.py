"""Each consumer's gripper frame expressed in DESIGN.md §7's grasp frame (origin at the contact
midpoint, x closing finger 1 -> finger 2, z approach, y = z x x): ``consumer = grasp_frame @ T``.

- Franka Panda as ACRONYM and Contact-GraspNet use it: x along the closing (base) direction, z the
  approach, origin on the hand's base, the fingers' contact midpoint ``PANDA_DEPTH`` = 0.1034 m
  ahead along z (Contact-GraspNet's ``build_6d_grasp`` default ``gripper_depth``).
- graspnetAPI: x the approach, y the closing direction (left finger at -y, right at +y: its
  ``plot_gripper_pro_max``), z = x x y; origin at the grasp point between the fingers.
"""
from __future__ import annotations

import numpy as np

PANDA_DEPTH = 0.1034


def _transform(rotation=np.eye(3), translation=(0.0, 0.0, 0.0)) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = translation
    return out


# Panda (ACRONYM, Contact-GraspNet): same axes, origin PANDA_DEPTH behind the contact midpoint.
PANDA_IN_GRASP = _transform(translation=(0.0, 0.0, -PANDA_DEPTH))
# graspnetAPI: its x is our z (approach), its y our x (closing), its z our y.
GRASPNET_IN_GRASP = _transform(rotation=np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]))


def to_consumer(frames: np.ndarray, consumer_in_grasp: np.ndarray) -> np.ndarray:
    """(N,4,4) grasp frames -> (N,4,4) consumer frames."""
    return np.asarray(frames, dtype=float).reshape(-1, 4, 4) @ consumer_in_grasp


def from_consumer(frames: np.ndarray, consumer_in_grasp: np.ndarray) -> np.ndarray:
    """(N,4,4) consumer frames -> (N,4,4) grasp frames (the exact inverse of to_consumer)."""
    return np.asarray(frames, dtype=float).reshape(-1, 4, 4) @ np.linalg.inv(consumer_in_grasp)
