"""Contact-GraspNet-style ``.npz``: ``pred_grasps_cam`` (N,4,4) Panda-frame poses (as its
``build_6d_grasp`` makes them: x the base direction from the contact towards the other finger,
z the approach, origin 0.1034 m behind the contact midpoint), ``scores`` (N,) = S_G,
``contact_pts`` (N,3) = finger 1's contact, ``gripper_openings`` (N,) = widths, and
``cam_pose`` (4,4): the camera in the object frame the poses are expressed in (identity: the
object frame). Contact-GraspNet's own results file keeps these per segment in pickled dicts;
this file holds plain arrays (np.load without allow_pickle)."""
from __future__ import annotations

import zipfile

import numpy as np

from .document import arrays
from .frames import PANDA_IN_GRASP, from_consumer, to_consumer


def write(document: dict, out, cam_pose=None) -> None:
    """Write the document's grasps; ``cam_pose`` (4x4, camera in the object frame) expresses
    poses and contacts in that camera's frame (default: the object frame)."""
    a = arrays(document)
    cam_pose = np.eye(4) if cam_pose is None else np.asarray(cam_pose, dtype=float)
    to_cam = np.linalg.inv(cam_pose)
    contacts = a["contacts"][:, 0, :] @ to_cam[:3, :3].T + to_cam[:3, 3]
    _savez(out, pred_grasps_cam=to_cam @ to_consumer(a["frames"], PANDA_IN_GRASP),
           scores=a["S_G"], contact_pts=contacts, gripper_openings=a["widths"], cam_pose=cam_pose)


def _savez(out, **arrays) -> None:
    """np.savez onto the binary file out with fixed entry dates, so the same grasps give the
    same bytes."""
    with zipfile.ZipFile(out, "w", zipfile.ZIP_STORED) as archive:
        for key, value in arrays.items():
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            with archive.open(info, "w", force_zip64=True) as entry:
                np.lib.format.write_array(entry, np.asanyarray(value), allow_pickle=False)


def read(path) -> dict:
    """``{"pred_grasps_cam", "scores", "contact_pts", "gripper_openings", "cam_pose", "frames":
    grasp frames in the object frame, "S_G"}``."""
    with np.load(path, allow_pickle=False) as data:
        out = {key: np.array(data[key]) for key in data.files}
    out["frames"] = out["cam_pose"] @ from_consumer(out["pred_grasps_cam"], PANDA_IN_GRASP)
    out["S_G"] = out["scores"]
    return out
