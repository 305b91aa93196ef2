"""The paper's grasp score (docs/scores.md): per-vertex maps and the two-contact ranking with
ideal point tips, over a :class:`thinwall.StiffnessMap`.

Every weight is a keyword with the paper's default: ``w_d=5, w_n=1, w_c=5, w_h=0.5,
delta_max=5mm, radius (d)=1cm``; lengths and forces accept unit strings ('5mm', '10N').
"""
from __future__ import annotations

import ctypes
from ctypes import byref, c_void_p

import numpy as np

from . import _abi
from ._abi import lib
from .grasp import Grasps, grasps_from_set
from .stiffness_map import map_handle
from .units import parse_quantity

MAP_NAMES = ("S_d", "S_n", "S_c", "S_h", "S_G")
_NEIGHBOURHOOD = {"patch": 0, "ball": 1}
_SCORE_KINDS = {"force": "force", "w_d": "number", "w_n": "number", "w_c": "number",
                "w_h": "number", "delta_max": "length", "radius": "length",
                "curvature_unit": "length", "threads": "number"}
_RANK_KINDS = {"max_width": "length", "top": "number", "nms_distance": "length",
               "nms_angle_deg": "angle", "mass": "number", "friction": "number",
               "feasible_only": "number"}


def _set(struct, name, value, kind):
    if isinstance(value, str):
        value = parse_quantity(value, kind)
    field_type = dict(struct._fields_)[name]
    setattr(struct, name, int(value) if field_type in (ctypes.c_int, ctypes.c_int32) else float(value))


def _fill_scores(struct: _abi.ScoreOptions, force, options: dict) -> None:
    """Score options from keywords (popped from ``options``), over the library defaults."""
    _set(struct, "force", force, "force")
    if "d" in options:
        options["radius"] = options.pop("d")
    if "up" in options:
        up = np.asarray(options.pop("up"), dtype=float).reshape(3)
        struct.up = (ctypes.c_double * 3)(*up)
    if "neighbourhood" in options:
        value = options.pop("neighbourhood")
        if value not in _NEIGHBOURHOOD:
            raise ValueError(f"neighbourhood '{value}' is not one of {', '.join(_NEIGHBOURHOOD)}")
        struct.neighbourhood = _NEIGHBOURHOOD[value]
    for name in [n for n in options if n in _SCORE_KINDS]:
        _set(struct, name, options.pop(name), _SCORE_KINDS[name])


def _unknown(options: dict, valid) -> None:
    if options:
        raise TypeError(f"unknown option(s) {', '.join(sorted(options))} "
                        f"(valid: {', '.join(sorted(valid))})")


def score_options(force=10.0, **weights) -> _abi.ScoreOptions:
    """The C score options for these keywords (see the module docstring)."""
    struct = _abi.options(_abi.ScoreOptions, lib.tw_score_options_default)
    weights = dict(weights)
    _fill_scores(struct, force, weights)
    _unknown(weights, list(_SCORE_KINDS) + ["d", "up", "neighbourhood"])
    return struct


def rank_options(force=10.0, max_width=0.085, top=20, **options) -> _abi.RankOptions:
    """The C rank options: score keywords plus nms_distance, nms_angle_deg, mass, friction,
    feasible_only."""
    struct = _abi.options(_abi.RankOptions, lib.tw_rank_options_default)
    options = dict(options, max_width=max_width, top=top)
    _fill_scores(struct.scores, force, options)
    for name in [n for n in options if n in _RANK_KINDS]:
        value = options.pop(name)
        _set(struct, name, bool(value) if name == "feasible_only" else value, _RANK_KINDS[name])
    _unknown(options, list(_SCORE_KINDS) + list(_RANK_KINDS) + ["d", "up", "neighbourhood"])
    return struct


def score_maps(smap, force=10.0, **weights) -> dict:
    """Per-vertex score maps ``{"S_d", "S_n", "S_c", "S_h", "S_G"}`` (numpy arrays, each in
    [0, 1]) of a stiffness map at grasp force ``force`` (N)."""
    pointer = map_handle(smap)
    struct = score_options(force, **weights)
    maps = {name: np.empty(len(smap.stiffness)) for name in MAP_NAMES}
    pointers = [m.ctypes.data_as(_abi.c_double_p) for m in maps.values()]
    lib.tw_score_maps(pointer, byref(struct), *pointers)
    return maps


def rank_point_contacts(smap, force=10.0, max_width=0.085, top=20, model=None, nonlinear_top=10,
                        order=1, **options) -> Grasps:
    """Two-contact grasps with ideal point tips, best S_G first: one per antipodal vertex pair
    within ``max_width`` (m), non-maximum suppressed (``nms_distance``, ``nms_angle_deg``), the
    ``top`` best kept (<= 0 keeps all); infeasible force windows dropped unless
    ``feasible_only=False`` (``mass`` kg, ``friction`` mu). With the map's ``model`` the first
    ``nonlinear_top`` grasps get the nonlinear force window (order 2: also S_d) and their curve."""
    struct = rank_options(force, max_width, top, **options)
    out = c_void_p()
    lib.tw_rank_point_contacts(map_handle(smap), byref(struct), byref(out))
    return grasps_from_set(out, model=model, scores=struct.scores, nonlinear_top=nonlinear_top,
                           order=order)
