"""ACRONYM-style HDF5 (h5py): the layout of ACRONYM's grasp files as acronym_tools'
``load_grasps`` reads them (``grasps/transforms`` (N,4,4) in the Franka Panda frame,
``object/file``, ``object/scale``), with thinwall's qualities under
``grasps/qualities/thinwall/{S_G,S_d,S_n,S_c,S_h}`` and its ``grasps/width`` (m) and
``grasps/force_window`` (N,2; N, +inf for an unbounded end). ACRONYM's own
``grasps/qualities/flex/object_in_gripper`` is a FleX simulation result thinwall does not
produce: it is written only on request (``success_from_feasible=True``: 1 where the force window
is non-empty, with an attribute saying so), for readers such as ``load_grasps`` that need it."""
from __future__ import annotations

import numpy as np

from .document import arrays
from .frames import PANDA_IN_GRASP, from_consumer, to_consumer

SCORES = ("S_G", "S_d", "S_n", "S_c", "S_h")


def write(document: dict, out, success_from_feasible=False) -> None:
    """Write the document's grasps as ACRONYM-style HDF5 onto ``out`` (a seekable binary file)."""
    import h5py
    a = arrays(document)
    with h5py.File(out, "w") as f:
        f["grasps/transforms"] = to_consumer(a["frames"], PANDA_IN_GRASP)
        for name in SCORES:
            f[f"grasps/qualities/thinwall/{name}"] = a[name]
        f["grasps/width"] = a["widths"]
        f["grasps/force_window"] = a["force_window"]
        if success_from_feasible:
            flags = np.array([bool(g.get("feasible")) for g in document["grasps"]], dtype=np.int64)
            label = f.create_dataset("grasps/qualities/flex/object_in_gripper", data=flags)
            label.attrs["source"] = "thinwall: force window non-empty (not a FleX simulation)"
        f["object/file"] = document["object"].get("file") or ""
        f["object/scale"] = float(document["object"].get("scale", 1.0))
        gripper = document.get("gripper") or {}
        f["gripper/type"] = gripper.get("name", "point_contacts")
        f.attrs["thinwall_format"] = f"{document['format']} {document['version']}"


def read(path) -> dict:
    """``{"frames": grasp frames (N,4,4), "transforms", "widths", "S_G", ..., "object_file",
    "object_scale"}`` from an ACRONYM-style file."""
    import h5py
    with h5py.File(path, "r") as f:
        transforms = np.array(f["grasps/transforms"])
        out = {"transforms": transforms, "frames": from_consumer(transforms, PANDA_IN_GRASP),
               "widths": np.array(f["grasps/width"]), "force_window": np.array(f["grasps/force_window"]),
               "object_file": f["object/file"][()].decode(), "object_scale": float(f["object/scale"][()])}
        for name in SCORES:
            out[name] = np.array(f[f"grasps/qualities/thinwall/{name}"])
    return out
