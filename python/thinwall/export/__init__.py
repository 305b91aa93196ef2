"""Grasps in the formats learning pipelines read (docs/databases.md): ACRONYM-style HDF5,
graspnetAPI GraspGroup arrays, Contact-GraspNet npz and MoveIt moveit_msgs/Grasp YAML/JSON,
each converted from thinwall's grasp frame (DESIGN.md §7) to the consumer's own gripper frame.

``export(document_or_path, format, path)`` writes one; ``read(format, path)`` reads it back
(every reader returns the thinwall grasp frames or root poses, so a round trip is checkable).
"""
from __future__ import annotations

import importlib
import os

from .._files import write_atomically
from .document import (FORMAT, VERSION, arrays, check_document, grasps_document, load_document,
                       save_document)

# format name -> (its module in this package, imported on first use; default file suffix)
FORMATS = {"acronym": ("acronym", ".h5"), "graspnet": ("graspnet", ".npy"),
           "contact_graspnet": ("contact_graspnet", ".npz"), "moveit": ("moveit", ".yaml")}


def _module(format):
    if format not in FORMATS:
        raise ValueError(f"unknown export format '{format}' (known: {', '.join(FORMATS)})")
    return importlib.import_module(f".{FORMATS[format][0]}", __name__)


def default_path(grasps_json, format) -> str:
    """Where ``thinwall export GRASPS.json --format F`` writes by default: beside the JSON,
    ``<stem>.<format><suffix>`` (e.g. grasps.acronym.h5)."""
    _module(format)
    stem = os.fspath(grasps_json)
    stem = stem[:-5] if stem.endswith(".json") else stem
    return f"{stem}.{format}{FORMATS[format][1]}"


def export(document, format, path, **options) -> str:
    """Write ``document`` (a grasps document dict, or the path of a grasps JSON) in ``format``
    at ``path`` atomically, never over a symlink or special file (ThinwallIOError); ``options``
    go to the format's writer. Returns the path."""
    module = _module(format)
    if not isinstance(document, dict):
        document = load_document(document)
    else:
        check_document(document)
    if format == "moveit":  # YAML or JSON by the target's suffix, as moveit.read decides
        options.setdefault("as_json", os.fspath(path).endswith(".json"))
    write_atomically(path, lambda out: module.write(document, out, **options))
    return os.fspath(path)


def read(format, path) -> dict:
    """Read an exported file back (see each module's ``read``)."""
    return _module(format).read(path)


__all__ = ["FORMAT", "VERSION", "FORMATS", "arrays", "check_document", "default_path", "export",
           "grasps_document", "load_document", "read", "save_document"]
