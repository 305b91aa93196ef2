"""Grippers from URDF, contact-patch plugins and the gripper planner (issue 5).

:class:`Gripper` wraps a ``tw_gripper``: the URDF's joints, the derived parallel jaw (closing
joint, the two pads and their contact faces, closing/approach axes, TCP, width range), link
poses at an opening, and collision/distance queries against a :class:`thinwall.Mesh`.
:func:`plugins` lists every contact plugin found (and every refused file); :func:`plan` ranks
gripper poses on a stiffness map and returns :class:`thinwall.Grasps`.
"""
from __future__ import annotations

import json
import os
from ctypes import byref, c_char_p, c_double, c_int32, c_void_p
from dataclasses import dataclass

import numpy as np

from . import _abi
from ._abi import lib
from .grasp import Grasps, grasps_from_set
from .mesh import _Handle
from .scores import _pointer, rank_options
from .units import parse_quantity

JOINT_TYPES = ("fixed", "prismatic", "revolute", "continuous")
JOINT_ROLES = ("other", "closing", "coupled", "mimic")


@dataclass(frozen=True)
class Joint:
    """One URDF joint; ``role`` says what it does in the parallel jaw."""
    name: str
    type: str
    role: str
    parent: str
    child: str
    lower: float
    upper: float
    axis: np.ndarray
    mimic: str | None
    multiplier: float
    offset: float


@dataclass(frozen=True)
class Pad:
    """A finger pad's contact face in its link frame (normal towards the other finger)."""
    link: str
    centre: np.ndarray
    normal: np.ndarray
    width_axis: np.ndarray
    height_axis: np.ndarray
    width: float
    height: float


def _matrix(values, count):
    return np.array(values[:16 * count], dtype=float).reshape(count, 4, 4)


def _pose_array(pose) -> "c_double * 16":
    pose = np.ascontiguousarray(pose, dtype=float).reshape(4, 4)
    return (c_double * 16)(*pose.ravel())


class Gripper:
    """A URDF gripper with its parallel-jaw abstraction (immutable)."""

    def __init__(self, handle: _Handle, path: str):
        self._handle = handle
        self.path = path
        info = _abi.out_struct(_abi.GripperInfo)
        lib.tw_gripper_get_info(handle.pointer, byref(info))
        self.name = info.name.decode()
        self.root_link = info.root_link.decode()
        self.closing_joint = info.closing_joint.decode()
        self.width_range = (info.width_min, info.width_max)
        self.closing_axis = np.array(info.closing[:])
        self.approach_axis = np.array(info.approach[:])
        self.derivation = json.loads(info.derivation.decode())
        self._links = []
        for i in range(info.link_count):
            name, ignored = c_char_p(), c_int32()
            lib.tw_gripper_link(handle.pointer, i, byref(name), byref(ignored))
            self._links.append((name.value.decode(), bool(ignored.value)))
        self._joints = []
        for i in range(info.joint_count):
            j = _abi.out_struct(_abi.JointInfo)
            lib.tw_gripper_joint(handle.pointer, i, byref(j))
            self._joints.append(Joint(
                name=j.name.decode(), type=JOINT_TYPES[j.type], role=JOINT_ROLES[j.role],
                parent=j.parent.decode(), child=j.child.decode(), lower=j.lower, upper=j.upper,
                axis=np.array(j.axis[:]), mimic=j.mimic.decode() if j.mimic else None,
                multiplier=j.multiplier, offset=j.offset))
        self._pads = []
        for finger in range(2):
            p = _abi.out_struct(_abi.PadInfo)
            lib.tw_gripper_pad(handle.pointer, finger, byref(p))
            self._pads.append(Pad(link=p.link.decode(), centre=np.array(p.centre[:]),
                                  normal=np.array(p.normal[:]), width_axis=np.array(p.width_axis[:]),
                                  height_axis=np.array(p.height_axis[:]), width=p.width,
                                  height=p.height))

    @classmethod
    def from_urdf(cls, path, config=None, package_path=None,
                  ignore_self_collision=True) -> "Gripper":
        """Load a URDF; ``config`` is an override JSON (default: ``<stem>.gripper.json`` beside
        the URDF when present), ``package_path`` folders (list or colon-separated) for
        ``package://`` URIs before ROS_PACKAGE_PATH."""
        options = _abi.options(_abi.GripperOptions, lib.tw_gripper_options_default)
        if config is not None:
            options.config_path = os.fsencode(config)
        if package_path:
            if not isinstance(package_path, str):
                package_path = ":".join(os.fspath(p) for p in package_path)
            options.package_path = os.fsencode(package_path)
        options.ignore_self_collision = 1 if ignore_self_collision else 0
        out = c_void_p()
        lib.tw_gripper_load(os.fsencode(path), byref(options), byref(out))
        return cls(_Handle(out, lib.tw_gripper_release), os.fspath(path))

    @property
    def handle(self) -> c_void_p:
        """The tw_gripper handle (borrowed)."""
        return self._handle.pointer

    @property
    def joints(self) -> list:
        """Every joint (URDF tree order) as :class:`Joint`."""
        return list(self._joints)

    @property
    def links(self) -> list:
        """Link names in tree order."""
        return [name for name, _ in self._links]

    @property
    def ignored_links(self) -> list:
        """Links left out of collision queries (self-collision only, e.g. ``*_sc``)."""
        return [name for name, ignored in self._links if ignored]

    @property
    def pads(self) -> list:
        """The two finger pads (finger 1, finger 2) as :class:`Pad`."""
        return list(self._pads)

    @staticmethod
    def _width(width) -> float:
        """A width in metres from a number or a string with units ('35mm')."""
        return parse_quantity(width, "length") if isinstance(width, str) else float(width)

    def tcp(self, width=None) -> np.ndarray:
        """4x4 TCP frame in the root frame (pad-face midpoint, x closing, z approach) at a width
        (default: fully open)."""
        width = self.width_range[1] if width is None else self._width(width)
        pose = (c_double * 16)()
        lib.tw_gripper_tcp(self.handle, width, pose)
        return _matrix(pose, 1)[0]

    def joint_values(self, width) -> dict:
        """Every joint's value (mimics included) by name at an opening width (m)."""
        values = (c_double * len(self._joints))()
        lib.tw_gripper_joint_values(self.handle, self._width(width), values)
        return {j.name: values[i] for i, j in enumerate(self._joints)}

    def width_at(self, closing_value: float) -> float:
        """Opening width (m) at a value of the closing joint."""
        out = c_double()
        lib.tw_gripper_width_at(self.handle, float(closing_value), byref(out))
        return out.value

    def pose_at(self, width) -> dict:
        """Link poses (4x4, root frame) by link name at an opening width, plus the pad faces
        under the keys ``"pad:0"`` and ``"pad:1"``."""
        poses = (c_double * (16 * len(self._links)))()
        pads = (c_double * 32)()
        lib.tw_gripper_pose_at(self.handle, self._width(width), poses, pads)
        links = _matrix(poses, len(self._links))
        out = {name: links[i] for i, (name, _) in enumerate(self._links)}
        pad = _matrix(pads, 2)
        out["pad:0"], out["pad:1"] = pad[0], pad[1]
        return out

    def link_surface(self, link) -> tuple:
        """(vertices n x 3, faces m x 3) of a link's collision surface in its own frame."""
        i = link if isinstance(link, int) else self.links.index(link)
        nv, nf = c_int32(), c_int32()
        lib.tw_gripper_link_surface(self.handle, i, byref(nv), byref(nf), None, None)
        vertices = np.empty((nv.value, 3))
        faces = np.empty((nf.value, 3), dtype=np.int32)
        lib.tw_gripper_link_surface(self.handle, i, byref(nv), byref(nf),
                                    vertices.ctypes.data_as(_abi.c_double_p),
                                    faces.ctypes.data_as(_abi.c_int32_p))
        return vertices, faces

    def surface(self, pose=None, width=None) -> tuple:
        """The whole non-ignored collision surface (vertices, faces) with the root at ``pose``
        (object frame, default identity) at ``width`` (default fully open)."""
        pose = np.eye(4) if pose is None else np.asarray(pose, dtype=float)
        width = self.width_range[1] if width is None else width
        poses = self.pose_at(width)
        all_v, all_f, offset = [], [], 0
        for name, ignored in self._links:
            if ignored:
                continue
            v, f = self.link_surface(name)
            if not len(f):
                continue
            t = pose @ poses[name]
            all_v.append(v @ t[:3, :3].T + t[:3, 3])
            all_f.append(f + offset)
            offset += len(v)
        if not all_v:
            return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32)
        return np.vstack(all_v), np.vstack(all_f)

    def collides(self, mesh, pose, width) -> bool:
        """Whether the gripper (root at ``pose`` in the object frame) at ``width`` touches the
        mesh or lies inside it."""
        hit, link = c_int32(), c_int32()
        lib.tw_gripper_collides(self.handle, mesh.handle, _pose_array(pose),
                                self._width(width), byref(hit), byref(link))
        return bool(hit.value)

    def distance(self, mesh, pose, width, link=None) -> float:
        """Smallest distance (m; 0 when colliding) between the mesh and ``link`` (name; default
        every link) of the gripper at ``pose`` and ``width``."""
        index = -1 if link is None else self.links.index(link)
        out, nearest = c_double(), c_int32()
        lib.tw_gripper_distance(self.handle, mesh.handle, _pose_array(pose),
                                self._width(width), index, byref(out), byref(nearest))
        return out.value

    def describe(self) -> str:
        """A few lines: joints, fingers, width range and pad sizes."""
        lines = [f"{self.path}: gripper '{self.name}', root link {self.root_link}"]
        lines.append(f"  closing joint {self.closing_joint} ({self.derivation['closing']}); "
                     f"width {self.width_range[0] * 1e3:.1f} .. {self.width_range[1] * 1e3:.1f} mm")
        lines.append(f"  closing axis {np.round(self.closing_axis, 4).tolist()}, approach axis "
                     f"{np.round(self.approach_axis, 4).tolist()} (root frame; {self.derivation['axes']})")
        for i, pad in enumerate(self._pads):
            lines.append(f"  finger {i + 1}: pad link {pad.link}, face {pad.width * 1e3:.1f} x "
                         f"{pad.height * 1e3:.1f} mm at {np.round(pad.centre * 1e3, 2).tolist()} mm, "
                         f"normal {np.round(pad.normal, 4).tolist()} ({self.derivation['pads']})")
        lines.append("  joints:")
        for j in self._joints:
            extra = f", mimics {j.mimic} x{j.multiplier:g}{j.offset:+g}" if j.mimic else ""
            if j.role == "coupled":
                extra = f", coupled x{j.multiplier:g}"
            limits = "" if j.type == "fixed" else f" [{j.lower:g}, {j.upper:g}]"
            lines.append(f"    {j.name}: {j.type}{limits} {j.parent} -> {j.child} ({j.role}{extra})")
        if self.ignored_links:
            lines.append(f"  ignored links (self-collision only): {', '.join(self.ignored_links)}")
        return "\n".join(lines)


@dataclass(frozen=True)
class PluginRecord:
    """One file met by the plugin discovery: a loaded plugin or a refusal."""
    path: str
    name: str | None = None
    description: str | None = None
    abi_version: int | None = None
    refusal: str | None = None

    @property
    def abi(self) -> str | None:
        """The ABI version as 'major.minor'."""
        return None if self.abi_version is None else f"{self.abi_version >> 16}.{self.abi_version & 0xffff}"


def plugins(extra_paths=None) -> list:
    """Every plugin file found (extra paths, the build's plugin folder, THINWALL_PLUGIN_PATH),
    as :class:`PluginRecord` (``refusal`` set for files that were refused)."""
    records = []

    def found(_user, path, info, refusal):
        if info:
            i = info.contents
            records.append(PluginRecord(path.decode(), i.name.decode(), i.description.decode(),
                                        i.abi_version))
        else:
            records.append(PluginRecord(path.decode(), refusal=refusal.decode()))
        return 0

    if extra_paths and not isinstance(extra_paths, str):
        extra_paths = ":".join(os.fspath(p) for p in extra_paths)
    callback = _abi.PLUGIN_FOUND_FN(found)
    lib.tw_plugins_discover(os.fsencode(extra_paths) if extra_paths else None, callback, None)
    return records


def plugin_folders() -> list:
    """The folders searched for plugins, in order."""
    text = c_char_p()
    lib.tw_plugin_folders(byref(text))
    return [p for p in (text.value or b"").decode().split(":") if p]


def plan(smap, gripper: Gripper, contact=None, force=10.0, top=20, approaches=8, seed=1,
         contact_config=None, pregrasp_margin=0.01, approach_distance=0.05, approach_step=0.0,
         contact_clearance=5e-4, max_pairs=0, threads=0, ground=True, model=None,
         nonlinear_top=10, order=1, **options) -> Grasps:
    """Ranked gripper poses on a stiffness map: each :class:`thinwall.Grasp` carries the root
    pose (4x4, object frame), width, joint values by name, contacts, every score component,
    deformation and provenance. ``contact`` is a plugin name or path (default flat_pad, or
    point_tip for pads without area); ``contact_config`` a dict or JSON string of its settings;
    ``ground``: the object stands on the plane through its lowest point along ``up`` and the
    gripper may not reach below it; ``model``, ``nonlinear_top``, ``order``: the nonlinear force
    window as in :func:`thinwall.rank_point_contacts`; other keywords are its score/rank options."""
    struct = _abi.options(_abi.PlanOptions, lib.tw_plan_options_default)
    struct.rank = rank_options(force, gripper.width_range[1], top, **options)
    struct.approaches = int(approaches)
    for name, value in (("pregrasp_margin", pregrasp_margin), ("approach_distance", approach_distance),
                        ("approach_step", approach_step), ("contact_clearance", contact_clearance)):
        setattr(struct, name, parse_quantity(value, "length") if isinstance(value, str) else float(value))
    struct.seed = int(seed)
    struct.max_pairs = int(max_pairs)
    struct.threads = int(threads)
    struct.ground = 1 if ground else 0
    keep = []
    if contact is not None:
        keep.append(os.fsencode(contact))
        struct.contact = keep[-1]
    if contact_config is not None:
        text = contact_config if isinstance(contact_config, str) else json.dumps(contact_config)
        keep.append(text.encode())
        struct.contact_config = keep[-1]
    out = c_void_p()
    lib.tw_plan(_pointer(smap), gripper.handle, byref(struct), _abi.PROGRESS_FN(), None, byref(out))
    return grasps_from_set(out, model=model, scores=struct.rank.scores, nonlinear_top=nonlinear_top,
                           order=order)
