"""The versioned grasps JSON that ``thinwall rank --json`` and ``thinwall batch`` write and every
exporter reads (format ``thinwall.grasps``, version 1; docs/databases.md lists the fields).

Each grasp carries ``pose`` (the gripper's root link in the object frame; for point contacts the
grasp frame itself) and ``grasp_frame``: DESIGN.md §7's frame, origin at the contact midpoint,
x the closing axis finger 1 -> finger 2, z the approach, y = z x x. Exporters convert
``grasp_frame`` to each consumer's own gripper frame.
"""
from __future__ import annotations

import json
import math
import os

import numpy as np

from .._json import finite as _finite

FORMAT = "thinwall.grasps"
VERSION = 1


def _gripper_section(gripper) -> dict | None:
    """What exporters need to know of a gripper without loading its URDF again."""
    if gripper is None:
        return None
    return {"name": gripper.name, "urdf": os.path.abspath(gripper.path), "root_link": gripper.root_link,
            "closing_joint": gripper.closing_joint, "joint_names": [j.name for j in gripper.joints
                                                                     if j.type != "fixed"],
            "width_range": list(gripper.width_range), "closing_axis": gripper.closing_axis.tolist(),
            "approach_axis": gripper.approach_axis.tolist(),
            "open_joints": gripper.joint_values(gripper.width_range[1])}


def _without_timings(value):
    """A provenance without its wall-clock fields (keys ending in '_seconds'), recursively."""
    if isinstance(value, dict):
        return {k: _without_timings(v) for k, v in value.items() if not k.endswith("_seconds")}
    return value


def grasps_document(grasps, gripper=None, mesh_file=None, scale=1.0, map_file=None,
                    pregrasp_margin=0.01, up=(0.0, 0.0, 1.0), timings=True) -> dict:
    """The version-1 grasps document of :class:`thinwall.Grasps` ranked with ``gripper`` (a
    :class:`thinwall.Gripper`, or None for point contacts) on the object ``mesh_file`` (scaled
    by ``scale``); ``pregrasp_margin`` (m) opens the pre-grasp posture beyond each grasp's width;
    ``timings=False`` leaves wall-clock fields out of the provenance (reproducible files)."""
    items = []
    for g in grasps:
        item = g.to_dict()  # with the library's grasp_frame (tw_grasp.grasp_frame)
        if gripper is None:
            item["pre_grasp_joints"] = {}
        else:
            item["pre_grasp_joints"] = gripper.joint_values(
                min(g.width + pregrasp_margin, gripper.width_range[1]))
        items.append(item)
    provenance = dict(grasps.provenance) if timings else _without_timings(grasps.provenance)
    model = provenance.get("contact_model") or "point_tip"
    return _finite({
        "format": FORMAT, "version": VERSION,
        "object": {"file": None if mesh_file is None else os.fspath(mesh_file), "scale": float(scale),
                   "map": None if map_file is None else os.fspath(map_file), "frame": "object",
                   "mesh_hash": provenance.get("map", {}).get("mesh_hash") or provenance.get("mesh_hash"),
                   "up": [float(u) for u in up]},
        "gripper": _gripper_section(gripper),
        "contact_model": model.get("name") if isinstance(model, dict) else model,
        "grasps": items, "provenance": provenance})


def save_document(document: dict, path) -> None:
    """Write a grasps document as strict JSON through a temporary file and a rename (never
    over a symlink, directory or special file)."""
    from .._files import write_json
    write_json(path, document)


def load_document(path) -> dict:
    """Read a grasps JSON file, checking its format and version (ValueError naming the file)."""
    with open(path, encoding="utf-8") as stream:
        try:
            document = json.load(stream)
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path}: not a grasps JSON file ({exc})") from None
    return check_document(document, path)


def check_document(document, path="<document>") -> dict:
    """The document itself when it is a version-1 thinwall grasps document (ValueError if not)."""
    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise ValueError(f"{path}: not a thinwall grasps document (expected \"format\": \"{FORMAT}\"; "
                         "write one with `thinwall rank --json` or `thinwall batch`)")
    if document.get("version") != VERSION:
        raise ValueError(f"{path}: grasps document version {document.get('version')!r} is not "
                         f"supported (this thinwall reads version {VERSION})")
    for i, g in enumerate(document.get("grasps", [])):
        for key in ("grasp_frame", "pose", "width", "contacts", "scores"):
            if key not in g:
                raise ValueError(f"{path}: grasp {i} has no '{key}'")
    return document


def arrays(document) -> dict:
    """The per-grasp numbers of a document as numpy arrays: frames (N,4,4) grasp frames, poses
    (N,4,4) root poses, widths (N,), contacts (N,2,3), normals (N,2,3), S_G/S_d/S_n/S_c/S_h (N,),
    force_window (N,2) with +inf for an unbounded end."""
    grasps = document["grasps"]
    n = len(grasps)

    def stack(key, shape):
        return np.array([g[key] for g in grasps], dtype=float).reshape((n,) + shape)

    out = {"frames": stack("grasp_frame", (4, 4)), "poses": stack("pose", (4, 4)),
           "widths": stack("width", ()), "contacts": stack("contacts", (2, 3)),
           "normals": stack("normals", (2, 3))}
    for name in ("S_G", "S_d", "S_n", "S_c", "S_h"):
        out[name] = np.array([g["scores"][name] for g in grasps], dtype=float)
    window = [[math.inf if v is None else v for v in g.get("force_window", [None, None])] for g in grasps]
    out["force_window"] = np.array(window, dtype=float).reshape(n, 2)
    return out
