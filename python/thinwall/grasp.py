"""Ranked grasps: :class:`Grasp` (one grasp with every score component and its force window) and
:class:`Grasps` (a best-first list with the provenance of how it was found).

A grasp's frame (DESIGN.md §7) has its origin at the midpoint of the two contacts, x along the
closing axis (finger 1 -> finger 2), z along the approach direction, y = z x x; ``pose`` is that
frame (point contacts) or the gripper's root link (gripper planner) in the object frame.
"""
from __future__ import annotations

import ctypes
import json
import math
from ctypes import byref, c_char_p, c_int32, c_void_p
from dataclasses import dataclass, field

import numpy as np

from . import _abi
from ._abi import lib


def _finite_or_none(value: float):
    return float(value) if math.isfinite(value) else None


@dataclass(frozen=True, eq=False)
class Grasp:
    """One ranked grasp; arrays of two rows are (finger 1, finger 2). SI units."""
    pose: np.ndarray           # 4 x 4 pose of the gripper's root link in the object frame
                               # (point tips have no root link: their grasp frame)
    width: float               # opening |contact 2 - contact 1| (m)
    contacts: np.ndarray       # 2 x 3 contact points (m)
    normals: np.ndarray        # 2 x 3 outward unit surface normals at the contacts
    centre: np.ndarray         # contact midpoint (m)
    axis: np.ndarray           # unit closing axis finger 1 -> finger 2
    S_d: float                 # deformation score (from the larger |u| of the pair)
    S_n: float                 # contact score, product over the fingers
    S_c: float                 # curvature score, product over the fingers
    S_h: float                 # height score at the grasp centre
    S_G: float                 # the product of the four
    S_n_contact: np.ndarray    # contact score of each finger
    S_c_contact: np.ndarray    # curvature score of each finger
    overlap: np.ndarray        # overlap fraction of each finger's contact (1 for point tips)
    deformation: float         # predicted max(|u_1|, |u_2|) at the grasp force (m)
    force: float               # the grasp force F_G of the scores (N)
    force_min: float           # smallest grip force holding the weight (N; inf: never holds)
    force_max: float           # largest grip force before the deformation reaches delta_max (N)
    feasible: bool             # force_min <= force_max
    vertices: np.ndarray       # mesh vertex id of each contact
    joints: dict = field(default_factory=dict)  # joint values by URDF joint name
    # higher-order force window (a model given to rank_point_contacts / plan), else defaults:
    nonlinear: bool = False    # force_max (and with order 2 S_d) from the nonlinear pinch curve
    buckles_below_grip_force: bool = False  # the curve's first limit point lies below F_G
    limit_force: float = math.inf  # first limit / bifurcation force on the curve (N)
    force_max_linear: float = math.nan  # the linear window's upper end (N)
    curve: object = None       # the thinwall.PinchCurve of the contact pair
    grasp_frame: np.ndarray = None  # 4 x 4 grasp frame (contact midpoint, x closing, z approach)

    @property
    def approach(self) -> np.ndarray:
        """Unit approach direction (the frame's z axis, palm -> object)."""
        return self.pose[:3, 2].copy()

    @classmethod
    def _from_struct(cls, g: _abi.Grasp, joints: dict, curve=None) -> "Grasp":
        def array(values, shape):
            return np.array(values[:], dtype=float).reshape(shape)
        return cls(pose=array(g.pose, (4, 4)), width=g.width, contacts=array(g.contact, (2, 3)),
                   normals=array(g.normal, (2, 3)), centre=array(g.centre, (3,)),
                   axis=array(g.axis, (3,)), S_d=g.S_d, S_n=g.S_n, S_c=g.S_c, S_h=g.S_h,
                   S_G=g.S_G, S_n_contact=array(g.S_n_contact, (2,)),
                   S_c_contact=array(g.S_c_contact, (2,)), overlap=array(g.overlap, (2,)),
                   deformation=g.deformation, force=g.force, force_min=g.force_min,
                   force_max=g.force_max, feasible=bool(g.feasible),
                   vertices=np.array(g.vertex[:], dtype=np.int32), joints=dict(joints),
                   nonlinear=bool(g.nonlinear),
                   buckles_below_grip_force=bool(g.buckles_below_grip_force),
                   limit_force=g.limit_force if g.nonlinear else math.inf,
                   force_max_linear=g.force_max_linear if g.nonlinear else g.force_max,
                   curve=curve, grasp_frame=array(g.grasp_frame, (4, 4)))

    def to_dict(self) -> dict:
        """Plain JSON-ready values (lists and floats; an infinite force bound becomes None)."""
        return {
            "pose": self.pose.tolist(),
            **({"grasp_frame": self.grasp_frame.tolist()} if self.grasp_frame is not None else {}),
            "width": self.width, "contacts": self.contacts.tolist(),
            "normals": self.normals.tolist(), "centre": self.centre.tolist(),
            "axis": self.axis.tolist(), "approach": self.approach.tolist(),
            "scores": {"S_d": self.S_d, "S_n": self.S_n, "S_c": self.S_c, "S_h": self.S_h,
                       "S_G": self.S_G, "S_n_contact": self.S_n_contact.tolist(),
                       "S_c_contact": self.S_c_contact.tolist()},
            "overlap": self.overlap.tolist(), "deformation": self.deformation,
            "force": self.force, "force_window": [_finite_or_none(self.force_min),
                                                  _finite_or_none(self.force_max)],
            "feasible": self.feasible, "vertices": self.vertices.tolist(),
            "joints": dict(self.joints),
            **({"nonlinear": {"limit_force": _finite_or_none(self.limit_force),
                              "buckles_below_grip_force": self.buckles_below_grip_force,
                              "force_max_linear": _finite_or_none(self.force_max_linear)}}
               if self.nonlinear else {}),
        }


class Grasps(list):
    """Grasps best first; ``provenance`` says how they were found (options, counts, version)."""

    def __init__(self, grasps=(), provenance=None):
        super().__init__(grasps)
        self.provenance = provenance or {}

    def to_dict(self) -> dict:
        """``{"grasps": [...], "provenance": {...}}`` ready for json.dump."""
        return {"grasps": [g.to_dict() for g in self], "provenance": self.provenance}

    def table(self, count=None) -> str:
        """The grasps as a fixed-width text table: rank, centre height, closing-axis azimuth
        about z, width, scores, predicted deformation and force window."""
        lines = [f"{'#':>3} {'centre z':>9} {'axis':>5} {'width':>7} {'S_G':>6} {'S_d':>6} "
                 f"{'S_n':>6} {'S_c':>6} {'S_h':>6} {'|u| mm':>7} {'F window N':>15}"]
        for rank, g in enumerate(self[:count] if count else self, 1):
            high = "inf" if not math.isfinite(g.force_max) else f"{g.force_max:.1f}"
            low = "inf" if not math.isfinite(g.force_min) else f"{g.force_min:.1f}"
            azimuth = math.degrees(math.atan2(g.axis[1], g.axis[0])) % 180.0
            lines.append(f"{rank:>3} {g.centre[2] * 1e3:>7.1f}mm {azimuth:>4.0f}° "
                         f"{g.width * 1e3:>5.1f}mm {g.S_G:>6.3f} {g.S_d:>6.3f} {g.S_n:>6.3f} "
                         f"{g.S_c:>6.3f} {g.S_h:>6.3f} {g.deformation * 1e3:>7.2f} "
                         f"{low + ' - ' + high:>15}")
        return "\n".join(lines)


def grasps_from_set(pointer: c_void_p, model=None, scores=None, nonlinear_top=10, order=1,
                    steps=20, progress=False) -> Grasps:
    """Read every grasp of a tw_grasp_set handle into :class:`Grasps`, then release the handle.
    With a :class:`thinwall.Model`, the first ``nonlinear_top`` grasps first get the nonlinear
    force window (tw_grasp_set_nonlinear_window; ``scores`` the ScoreOptions of the ranking,
    ``order`` 2 also recomputes S_d)."""
    if model is not None:
        from ._progress import Progress
        options = _abi.options(_abi.NonlinearWindowOptions, lib.tw_nonlinear_window_options_default)
        options.top, options.order, options.steps = int(nonlinear_top), int(order), int(steps)
        if scores is not None:
            options.scores = scores
        window = c_void_p()
        try:
            with Progress(progress) as callback:
                lib.tw_grasp_set_nonlinear_window(pointer, model.handle, byref(options),
                                                  callback.fn, None, byref(window))
        finally:
            lib.tw_grasp_set_release(pointer)
        pointer = window
    try:
        count = c_int32()
        lib.tw_grasp_set_size(pointer, byref(count))
        grasps = []
        for i in range(count.value):
            struct = _abi.out_struct(_abi.Grasp)
            lib.tw_grasp_set_get(pointer, i, byref(struct))
            n = c_int32()
            names = ctypes.POINTER(c_char_p)()
            values = _abi.c_double_p()
            lib.tw_grasp_set_joints(pointer, i, byref(n), byref(names), byref(values))
            joints = {names[k].decode(): values[k] for k in range(n.value)}
            borrowed = c_void_p()
            lib.tw_grasp_set_curve(pointer, i, byref(borrowed))
            curve = None
            if borrowed.value:
                from .pinch_curve import PinchCurve
                curve = PinchCurve._copy_of(borrowed)
            grasps.append(Grasp._from_struct(struct, joints, curve))
        text = c_char_p()
        lib.tw_grasp_set_provenance(pointer, byref(text))
        return Grasps(grasps, json.loads(text.value.decode()) if text.value else {})
    finally:
        lib.tw_grasp_set_release(pointer)
