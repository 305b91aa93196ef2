"""MoveIt ``moveit_msgs/Grasp`` messages as YAML (``.yaml``/``.yml``) or JSON (``.json``), with
ROS 1 field names (``header.stamp.secs``), no ROS needed.

Per grasp: ``grasp_pose`` (PoseStamped, quaternion x y z w: the pose of the end effector's
"parent_link" as moveit_msgs/Grasp defines it; thinwall knows the gripper's root link, so
``parent_in_root`` gives that parent link in the root frame, identity when the root is the parent;
point contacts: the grasp frame), ``pre_grasp_posture`` / ``grasp_posture``
(JointTrajectory by URDF joint name, one point each, mimic joints included),
``pre_grasp_approach`` (along the gripper's approach axis, in the root link's frame) and
``post_grasp_retreat`` (along the object's up axis, in the object frame), ``grasp_quality`` = S_G,
``max_contact_force`` = the upper end of the force window (N; 0 = MoveIt's "no limit" when the
window is unbounded)."""
from __future__ import annotations

import json
import math

import numpy as np

APPROACH_DISTANCE = 0.05   # the planner's default approach_distance (m)
RETREAT_DISTANCE = 0.10


def _duration(seconds: float) -> dict:
    whole = int(math.floor(seconds))
    return {"secs": whole, "nsecs": int(round((seconds - whole) * 1e9))}


def _header(frame_id: str) -> dict:
    return {"seq": 0, "stamp": {"secs": 0, "nsecs": 0}, "frame_id": frame_id}


def _trajectory(joints: dict, names: list, seconds: float) -> dict:
    names = [n for n in names if n in joints] or list(joints)
    return {"header": _header(""), "joint_names": names,
            "points": [{"positions": [float(joints[n]) for n in names], "velocities": [],
                        "accelerations": [], "effort": [], "time_from_start": _duration(seconds)}]}


def _translation(frame_id: str, direction, desired: float) -> dict:
    x, y, z = (float(v) for v in direction)
    return {"direction": {"header": _header(frame_id), "vector": {"x": x, "y": y, "z": z}},
            "desired_distance": desired, "min_distance": 0.5 * desired}


def _pose(matrix) -> dict:
    from scipy.spatial.transform import Rotation
    m = np.asarray(matrix, dtype=float)
    qx, qy, qz, qw = Rotation.from_matrix(m[:3, :3]).as_quat()
    return {"position": {"x": float(m[0, 3]), "y": float(m[1, 3]), "z": float(m[2, 3])},
            "orientation": {"x": float(qx), "y": float(qy), "z": float(qz), "w": float(qw)}}


def messages(document: dict, object_frame="object", object_id="object",
             approach_distance=APPROACH_DISTANCE, retreat_distance=RETREAT_DISTANCE,
             parent_in_root=None) -> list:
    """The document's grasps as a list of moveit_msgs/Grasp dictionaries; ``parent_in_root``
    (4x4) is the end effector's parent link in the gripper's root frame (default identity)."""
    parent = np.eye(4) if parent_in_root is None else np.asarray(parent_in_root, dtype=float)
    gripper = document.get("gripper") or {}
    names = gripper.get("joint_names", [])
    root = gripper.get("root_link", object_frame)
    approach = gripper.get("approach_axis", [0.0, 0.0, 1.0])
    up = document["object"].get("up", [0.0, 0.0, 1.0])
    out = []
    for rank, g in enumerate(document["grasps"]):
        high = (g.get("force_window") or [None, None])[1]
        out.append({
            "id": f"{object_id}#{rank}",
            "pre_grasp_posture": _trajectory(g.get("pre_grasp_joints") or {}, names, 0.0),
            "grasp_posture": _trajectory(g.get("joints") or {}, names, 0.5),
            "grasp_pose": {"header": _header(object_frame), "pose": _pose(np.asarray(g["pose"]) @ parent)},
            "grasp_quality": float(g["scores"]["S_G"]),
            "pre_grasp_approach": _translation(root if gripper else object_frame, approach, approach_distance),
            "post_grasp_retreat": _translation(object_frame, up, retreat_distance),
            "post_place_retreat": _translation(object_frame, up, retreat_distance),
            "max_contact_force": 0.0 if high is None else float(high),
            "allowed_touch_objects": [object_id]})
    return out


def write(document: dict, out, as_json=False, **options) -> None:
    """Write the grasps as a YAML (or, with ``as_json``, JSON) list of moveit_msgs/Grasp onto the
    binary file ``out``."""
    grasps = messages(document, **options)
    if as_json:
        text = json.dumps(grasps, indent=1)
    else:
        import yaml
        text = yaml.safe_dump(grasps, sort_keys=False)
    out.write(text.encode("utf-8"))


def pose_matrix(pose: dict) -> np.ndarray:
    """4x4 matrix of a geometry_msgs/Pose dictionary."""
    from scipy.spatial.transform import Rotation
    q = pose["orientation"]
    out = np.eye(4)
    out[:3, :3] = Rotation.from_quat([q["x"], q["y"], q["z"], q["w"]]).as_matrix()
    out[:3, 3] = [pose["position"][k] for k in "xyz"]
    return out


def read(path) -> dict:
    """``{"messages", "poses": root poses (N,4,4), "S_G", "max_contact_force", "joints": [dict]}``."""
    with open(path, encoding="utf-8") as stream:
        if str(path).endswith(".json"):
            grasps = json.load(stream)
        else:
            import yaml
            grasps = yaml.safe_load(stream)
    return {"messages": grasps,
            "poses": np.array([pose_matrix(g["grasp_pose"]["pose"]) for g in grasps]).reshape(-1, 4, 4),
            "S_G": np.array([g["grasp_quality"] for g in grasps], dtype=float),
            "max_contact_force": np.array([g["max_contact_force"] for g in grasps], dtype=float),
            "joints": [dict(zip(g["grasp_posture"]["joint_names"], g["grasp_posture"]["points"][0]["positions"]))
                       for g in grasps]}
