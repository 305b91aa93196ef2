"""The nonlinear pinch curve at a vertex (``tw_model_pinch_curve``): force against deflection of
the paired pinch on the EICR corotational shell, with the first limit point and the deflection
where the tangent stiffness has halved."""
from __future__ import annotations

from ctypes import byref, c_char_p, c_void_p

import numpy as np

from . import _abi
from ._abi import lib
from ._progress import Progress
from ._handle import Handle

_KINDS = {0: None, 1: "limit", 2: "bifurcation"}


class PinchCurve:
    """Arrays force (N), deflection |u_x| and closing (u_x along the closing axis, m) and
    negative_pivots per point; linear_stiffness (the map's s(x), N/m); critical (None, 'limit'
    or 'bifurcation') with critical_force and critical_deflection; half_stiffness_deflection
    and half_stiffness_force (None when the tangent never halves); completed, cutbacks,
    factorizations and notes."""

    def __init__(self, handle: Handle):
        self._handle = handle
        info = _abi.out_struct(_abi.PinchCurveInfo)
        lib.tw_pinch_curve_get_info(handle.pointer, byref(info))
        n = info.points

        def array(getter, pointer_type, dtype):
            pointer = pointer_type()
            getter(handle.pointer, byref(pointer))
            return np.array(np.ctypeslib.as_array(pointer, shape=(n,)), dtype=dtype) if n else \
                np.zeros(0, dtype=dtype)

        self.force = array(lib.tw_pinch_curve_force, _abi.c_double_p, np.float64)
        self.deflection = array(lib.tw_pinch_curve_deflection, _abi.c_double_p, np.float64)
        self.closing = array(lib.tw_pinch_curve_closing, _abi.c_double_p, np.float64)
        self.negative_pivots = array(lib.tw_pinch_curve_negative_pivots, _abi.c_int32_p, np.int32)
        notes = c_char_p()
        lib.tw_pinch_curve_notes(handle.pointer, byref(notes))
        self.notes = (notes.value or b"").decode()
        self.vertex, self.partner = info.vertex, info.partner
        self.axis = np.array(info.axis[:])
        self.linear_stiffness = info.linear_stiffness
        self.critical = _KINDS.get(info.critical_kind)
        self.critical_force = info.critical_force if self.critical else None
        self.critical_deflection = info.critical_deflection if self.critical else None
        half = info.half_stiffness_deflection
        self.half_stiffness_deflection = half if half >= 0 else None
        self.half_stiffness_force = info.half_stiffness_force if half >= 0 else None
        self.completed = bool(info.completed)
        self.cutbacks, self.factorizations = info.cutbacks, info.factorizations

    @classmethod
    def _copy_of(cls, borrowed: c_void_p) -> "PinchCurve":
        """A copy of a borrowed curve handle (e.g. of a grasp set), which it does not keep."""
        curve = cls(Handle(borrowed))
        curve._handle = None
        return curve

    @classmethod
    def compute(cls, model, vertex, partner=None, force_max=10.0, steps=20, follower=False,
                progress=False, threads=0, max_deflection=None) -> "PinchCurve":
        """The curve at ``vertex`` of a :class:`thinwall.Model` (see Model.pinch_curve)."""
        options = _abi.options(_abi.PinchCurveOptions, lib.tw_pinch_curve_options_default)
        options.partner = -2 if partner is None else int(partner)
        options.force_max = float(force_max)
        options.steps = int(steps)
        options.follower = 1 if follower else 0
        options.threads = int(threads)
        options.max_deflection = 0.0 if max_deflection is None else float(max_deflection)
        out = c_void_p()
        with Progress(progress) as callback:
            lib.tw_model_pinch_curve(model.handle, int(vertex), byref(options), callback.fn, None,
                                     byref(out))
        return cls(Handle(out, lib.tw_pinch_curve_release))

    def deflection_at(self, force):
        """|u_x| at a force on the curve's first rising branch (linear interpolation), None
        beyond its reach."""
        rising = len(self.force)
        for i in range(1, len(self.force)):
            if self.force[i] < self.force[i - 1]:
                rising = i
                break
        f, d = self.force[:rising], self.deflection[:rising]
        return float(np.interp(force, f, d)) if force <= f[-1] else None

    def force_at(self, deflection):
        """The force at a deflection |u_x| (first crossing, linear interpolation), None beyond."""
        for i in range(1, len(self.deflection)):
            if self.deflection[i] >= deflection:
                d0, d1 = self.deflection[i - 1], self.deflection[i]
                t = (deflection - d0) / (d1 - d0) if d1 > d0 else 0.0
                return float(self.force[i - 1] + t * (self.force[i] - self.force[i - 1]))
        return None

    def __repr__(self):
        crit = f", {self.critical} at {self.critical_force:.4g} N" if self.critical else ""
        return (f"PinchCurve(vertex {self.vertex}, {len(self.force)} points to "
                f"{self.force[-1] if len(self.force) else 0:.4g} N{crit})")
