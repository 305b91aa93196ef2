"""Solid walls: which parts of a closed mesh are the two faces of a wall a few millimetres thick
(``Mesh.walls``), and the single-layer mid-surface between them (``Mesh.midsurface``).
See docs/model.md, "Surface models".
"""
from __future__ import annotations

from ctypes import byref, c_void_p
from dataclasses import dataclass

import numpy as np

from . import _abi
from ._abi import lib
from .units import parse_quantity

WALL_CLASSES = ("single", "outer", "inner", "lip", "solid")  # tw_wall_class values 0..4
_LENGTHS = ("max_wall", "target_edge")


def wall_options(**settings) -> _abi.WallOptions:
    """A tw_wall_options from keyword settings (max_wall, max_angle_deg, escape_rays,
    min_wall_share, target_edge, remesh_iterations); None keeps the default, lengths may be
    strings such as '6mm'."""
    o = _abi.options(_abi.WallOptions, lib.tw_wall_options_default)
    names = {name for name, _ in _abi.WallOptions._fields_} - {"struct_size"}
    for name, value in settings.items():
        if name not in names:
            raise TypeError(f"unknown wall option {name!r} (known: {', '.join(sorted(names))})")
        if value is None:
            continue
        if name in _LENGTHS and isinstance(value, str):
            value = parse_quantity(value, "length")
        setattr(o, name, int(value) if name in ("escape_rays", "remesh_iterations") else float(value))
    return o


@dataclass(frozen=True)
class Walls:
    """Per-vertex measured wall (m, NaN where unpaired) and class, and the summary."""
    thickness: np.ndarray
    wall_class: np.ndarray
    solid_walled: bool
    shares: dict
    counts: dict
    wall_share: float
    median: float
    p10: float
    p90: float
    summary: str
    warning: str

    def mask(self, name: str) -> np.ndarray:
        """Boolean mask of the vertices of one class ('outer', 'inner', 'lip', 'solid', 'single')."""
        return self.wall_class == WALL_CLASSES.index(name)


def analyse(mesh, **settings) -> Walls:
    """The wall analysis of a :class:`thinwall.Mesh` (tw_mesh_walls)."""
    o = wall_options(**settings)
    nv = mesh.vertex_count
    thickness = np.empty(nv)
    wall_class = np.empty(nv, np.int32)
    r = _abi.out_struct(_abi.WallReport)
    lib.tw_mesh_walls(mesh.handle, byref(o), thickness.ctypes.data_as(_abi.c_double_p),
                      wall_class.ctypes.data_as(_abi.c_int32_p), byref(r))
    for array in (thickness, wall_class):
        array.flags.writeable = False
    return Walls(thickness, wall_class, bool(r.solid_walled),
                 {n: r.share[k] for k, n in enumerate(WALL_CLASSES)},
                 {n: r.count[k] for k, n in enumerate(WALL_CLASSES)}, r.wall_share,
                 r.median_wall, r.p10_wall, r.p90_wall, r.summary.decode(), r.warning.decode())


class MidSurface:
    """The mid-surface of a solid-walled mesh: ``mesh`` (a :class:`thinwall.Mesh`), the measured
    wall per mid-surface vertex (``thickness``), and per vertex of the original mesh the
    mid-surface ``triangle``, ``barycentric`` coordinates, ``point`` and final ``wall_class``."""

    def __init__(self, mesh, **settings):
        from .mesh import Mesh, _Handle, _address, _view
        o = wall_options(**settings)
        out = c_void_p()
        lib.tw_mesh_midsurface(mesh.handle, byref(o), byref(out))
        self._handle = _Handle(out, lib.tw_midsurface_release)
        borrowed = c_void_p()
        lib.tw_midsurface_mesh(self._handle.pointer, byref(borrowed))
        self.mesh = Mesh._from_handle(borrowed, owned=False, owner=self._handle,
                                      source=f"{mesh._source} (mid-surface)")
        thickness = _abi.c_double_p()
        lib.tw_midsurface_thickness(self._handle.pointer, byref(thickness))
        self.thickness = _view(_address(thickness), (self.mesh.vertex_count,), np.float64, self._handle)
        triangle, wall_class = _abi.c_int32_p(), _abi.c_int32_p()
        barycentric, point = _abi.c_double_p(), _abi.c_double_p()
        lib.tw_midsurface_map(self._handle.pointer, byref(triangle), byref(barycentric), byref(point),
                              byref(wall_class))
        nv = mesh.vertex_count
        self.triangle = _view(_address(triangle), (nv,), np.int32, self._handle)
        self.barycentric = _view(_address(barycentric), (nv, 3), np.float64, self._handle)
        self.point = _view(_address(point), (nv, 3), np.float64, self._handle)
        self.wall_class = _view(_address(wall_class), (nv,), np.int32, self._handle)

    def __repr__(self):
        return (f"MidSurface({self.mesh.vertex_count} vertices, measured wall "
                f"{1e3 * float(np.median(self.thickness)):.2f} mm median)")
