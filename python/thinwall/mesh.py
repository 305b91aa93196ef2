"""Triangle meshes: loading, cleaning, remeshing, per-vertex data, neighbourhoods and antipodes.

Array properties are read-only numpy views of the library's own memory (no copies); each view
keeps the mesh handle alive, so it stays valid after the :class:`Mesh` object is gone.
"""
from __future__ import annotations

import ctypes
import os
from ctypes import byref, c_char, c_double, c_int32, c_int64, c_void_p
from dataclasses import dataclass

import numpy as np

from . import _abi
from ._abi import lib
from ._handle import Handle, address, view
from .units import parse_quantity

# Pinch rules of tw_antipode_options.pinch by name (also used by Model).
PINCH = {"normal": 0, "horizontal": 1, "auto": 2}
_RULE_NAMES = ("none", "normal", "horizontal")
# Option fields that hold a length or an angle accept strings with units ('3mm', '45deg').
_KINDS = {"weld_tolerance": "length", "min_extent": "length", "max_extent": "length",
          "target_edge": "length", "feature_angle_deg": "angle", "scale": "number"}
_OPTION_NAMES = tuple(name for name, _ in _abi.MeshOptions._fields_ if name != "struct_size")


def _mesh_options(options: dict) -> _abi.MeshOptions:
    """Mesh option struct: library defaults overridden by keyword values (see MeshOptions)."""
    struct = _abi.options(_abi.MeshOptions, lib.tw_mesh_options_default)
    options = dict(options)
    target_edge = options.pop("target_edge", None)
    if target_edge is not None:
        options["remesh"] = True
        options["target_edge"] = target_edge
    for name, value in options.items():
        if name not in _OPTION_NAMES:
            raise TypeError(f"unknown mesh option '{name}' (valid: {', '.join(_OPTION_NAMES)})")
        if isinstance(value, str):
            value = parse_quantity(value, _KINDS.get(name, "number"))
        is_int = dict(_abi.MeshOptions._fields_)[name] is ctypes.c_int
        setattr(struct, name, int(value) if is_int else float(value))
    return struct


@dataclass(frozen=True)
class Antipodes:
    """Partner of every vertex: ``partner`` vertex id (-1 none), hit ``point`` (nv x 3),
    ``distance`` (m) and ``rule`` (0 none, 1 along -n, 2 horizontal pinch)."""
    partner: np.ndarray
    point: np.ndarray
    distance: np.ndarray
    rule: np.ndarray

    def rule_names(self):
        """The rule of each vertex as 'none' | 'normal' | 'horizontal'."""
        return [_RULE_NAMES[r] for r in self.rule]


class Neighbours:
    """Vertices within a radius of each vertex (itself first), as a CSR table of views."""

    def __init__(self, handle: Handle, vertex_count: int):
        offsets = ctypes.POINTER(c_int64)()
        ids = ctypes.POINTER(c_int32)()
        lib.tw_neighbours_view(handle.pointer, byref(offsets), byref(ids))
        self.offsets = view(address(offsets), (vertex_count + 1,), np.int64, handle)
        self.ids = view(address(ids), (int(self.offsets[-1]),), np.int32, handle)

    def __len__(self):
        return len(self.offsets) - 1

    def __getitem__(self, vertex: int) -> np.ndarray:
        """Ids of the neighbours of one vertex, nearest first."""
        if not -len(self) <= vertex < len(self):
            raise IndexError(f"vertex {vertex} out of range for {len(self)} vertices")
        vertex %= len(self)
        return self.ids[self.offsets[vertex]:self.offsets[vertex + 1]]

    def counts(self) -> np.ndarray:
        """Number of neighbours of every vertex."""
        return np.diff(self.offsets)


class Mesh:
    """A cleaned triangle mesh held by libthinwall (immutable).

    ``Mesh(vertices, faces, **options)`` builds one from an (n, 3) float array and an (m, 3)
    integer array; ``Mesh.load(path, ...)`` reads a file. Options are the fields of
    ``tw_mesh_options`` (scale, clean, weld, weld_tolerance, drop_degenerate,
    drop_duplicate_faces, orient, keep_largest_component, check_units, min_extent, max_extent,
    remesh, target_edge, remesh_iterations, feature_angle_deg); lengths may be strings such as
    '3mm'; giving target_edge turns remeshing on.
    """

    def __init__(self, vertices, faces, **options):
        v = np.ascontiguousarray(vertices, dtype=np.float64)
        f = np.asarray(faces)
        if v.ndim != 2 or v.shape[1] != 3:
            raise ValueError(f"vertices must be an (n, 3) array, got shape {v.shape}")
        if f.ndim != 2 or f.shape[1] != 3:
            raise ValueError(f"faces must be an (m, 3) array, got shape {f.shape}")
        if f.size and not np.issubdtype(f.dtype, np.integer):
            raise ValueError(f"faces must be integers, got {f.dtype}")
        if f.size and (f.min() < np.iinfo(np.int32).min or f.max() > np.iinfo(np.int32).max):
            raise ValueError("face indices do not fit in 32 bits")
        f = np.ascontiguousarray(f, dtype=np.int32)
        struct = _mesh_options(options)
        out = c_void_p()
        lib.tw_mesh_create(v.ctypes.data_as(_abi.c_double_p), len(v),
                           f.ctypes.data_as(_abi.c_int32_p), len(f), byref(struct), byref(out))
        self._adopt(Handle(out, lib.tw_mesh_release), "<arrays>")

    @classmethod
    def load(cls, path, scale=1.0, clean=True, target_edge=None, **options) -> "Mesh":
        """Read and clean a mesh file (STL, OBJ, PLY, OFF, DAE, GLB/GLTF, ...: the format the
        extension names; an extension no reader claims is refused)."""
        struct = _mesh_options(dict(options, scale=scale, clean=clean, target_edge=target_edge))
        out = c_void_p()
        lib.tw_mesh_load(os.fsencode(path), byref(struct), byref(out))
        mesh = cls.__new__(cls)
        mesh._adopt(Handle(out, lib.tw_mesh_release), os.fspath(path))
        return mesh

    @classmethod
    def _from_handle(cls, handle, owned: bool, owner=None, source: str = "<handle>") -> "Mesh":
        """Wrap a C tw_mesh: owned handles are released with this object; a borrowed one keeps
        ``owner`` (the Python object owning the handle's owner) alive instead."""
        mesh = cls.__new__(cls)
        mesh._adopt(Handle(handle, lib.tw_mesh_release if owned else None, owner), source)
        return mesh

    def _adopt(self, handle: Handle, source: str):
        self._handle = handle
        self._source = source
        nv, nf = c_int32(), c_int32()
        lib.tw_mesh_size(handle.pointer, byref(nv), byref(nf))
        self._counts = (nv.value, nf.value)

    @property
    def handle(self) -> c_void_p:
        """The C tw_mesh handle (valid while this object lives)."""
        return self._handle.pointer

    @property
    def vertex_count(self) -> int:
        return self._counts[0]

    @property
    def face_count(self) -> int:
        return self._counts[1]

    def _double_view(self, function, shape):
        pointer = _abi.c_double_p()
        function(self._handle.pointer, byref(pointer))
        return view(address(pointer), shape, np.float64, self._handle)

    @property
    def vertices(self) -> np.ndarray:
        """(nv, 3) vertex coordinates in metres (read-only view)."""
        return self._double_view(lib.tw_mesh_vertices, (self.vertex_count, 3))

    @property
    def faces(self) -> np.ndarray:
        """(nf, 3) int32 vertex ids, counter-clockwise seen from outside (read-only view)."""
        pointer = _abi.c_int32_p()
        lib.tw_mesh_faces(self._handle.pointer, byref(pointer))
        return view(address(pointer), (self.face_count, 3), np.int32, self._handle)

    @property
    def normals(self) -> np.ndarray:
        """(nv, 3) outward unit vertex normals, angle-weighted (read-only view)."""
        return self._double_view(lib.tw_mesh_normals, (self.vertex_count, 3))

    @property
    def areas(self) -> np.ndarray:
        """(nv,) vertex areas in m^2, a third of each incident face (read-only view)."""
        return self._double_view(lib.tw_mesh_areas, (self.vertex_count,))

    @property
    def report(self) -> dict:
        """What loading, cleaning and remeshing did (tw_mesh_report as a dict)."""
        r = _abi.out_struct(_abi.MeshReport)
        lib.tw_mesh_get_report(self._handle.pointer, byref(r))
        result = {}
        for name, _ in _abi.MeshReport._fields_:
            value = getattr(r, name)
            if name == "struct_size":
                continue
            if name in ("quality_before", "quality_after"):
                value = {q: getattr(value, q) for q, _ in _abi.TriangleQuality._fields_}
            elif name == "extent":
                value = tuple(value)
            elif name in ("watertight", "remeshed"):
                value = bool(value)
            result[name] = value
        walls = self.walls()
        result["walls"] = walls.summary + (f"; warning: {walls.warning}" if walls.warning else "")
        return result

    @property
    def hash(self) -> str:
        """16 hex digits over the vertex and face arrays."""
        text = (c_char * 17)()
        lib.tw_mesh_hash(self._handle.pointer, text)
        return text.value.decode()

    def antipodes(self, pinch="auto", up=(0.0, 0.0, 1.0), min_distance=0.0,
                  max_angle_deg=90.0, max_pinch_width=0.15) -> Antipodes:
        """Antipode of every vertex by ray casts; pinch is 'normal', 'horizontal' or 'auto'; a
        partner farther than max_pinch_width (metres, math.inf = no limit) does not count."""
        struct = _abi.options(_abi.AntipodeOptions, lib.tw_antipode_options_default)
        if isinstance(pinch, str):
            if pinch not in PINCH:
                raise ValueError(f"pinch must be one of {', '.join(PINCH)}, got '{pinch}'")
            pinch = PINCH[pinch]
        struct.pinch = pinch
        struct.up = (c_double * 3)(*[float(u) for u in up])
        struct.min_distance = min_distance
        struct.max_angle_deg = max_angle_deg
        struct.max_pinch_width = _length(max_pinch_width)
        nv = self.vertex_count
        partner = np.empty(nv, np.int32)
        point = np.empty((nv, 3), np.float64)
        distance = np.empty(nv, np.float64)
        rule = np.empty(nv, np.int32)
        lib.tw_mesh_antipodes(self._handle.pointer, byref(struct),
                              partner.ctypes.data_as(_abi.c_int32_p),
                              point.ctypes.data_as(_abi.c_double_p),
                              distance.ctypes.data_as(_abi.c_double_p),
                              rule.ctypes.data_as(_abi.c_int32_p))
        for array in (partner, point, distance, rule):
            array.flags.writeable = False
        return Antipodes(partner, point, distance, rule)

    def walls(self, max_wall=None, **settings):
        """Wall analysis (a :class:`thinwall.walls.Walls`): per-vertex measured wall and class
        (outer, inner, lip, single, solid); max_wall (default 6 mm) bounds the wall searched.
        The default analysis is computed once per mesh."""
        from . import walls
        if max_wall is None and not settings:
            if getattr(self, "_walls", None) is None:
                self._walls = walls.analyse(self)
            return self._walls
        return walls.analyse(self, max_wall=max_wall, **settings)

    def midsurface(self, max_wall=None, target_edge=None, **settings):
        """The mid-surface of a solid-walled mesh (a :class:`thinwall.walls.MidSurface`), remeshed
        to target_edge (default: this mesh's mean edge); MeshError on a single surface."""
        from .walls import MidSurface
        return MidSurface(self, max_wall=max_wall, target_edge=target_edge, **settings)

    def neighbours(self, radius) -> Neighbours:
        """Vertices within radius (metres, or a string like '1cm') of every vertex."""
        out = c_void_p()
        lib.tw_mesh_neighbours(self._handle.pointer, _length(radius), byref(out))
        return Neighbours(Handle(out, lib.tw_neighbours_release), self.vertex_count)

    def remesh(self, edge=None, **options) -> "Mesh":
        """A new mesh remeshed isotropically to edges of about ``edge`` (default diagonal/60)."""
        struct = _mesh_options(options)
        out = c_void_p()
        lib.tw_mesh_remesh(self._handle.pointer, 0.0 if edge is None else _length(edge),
                           byref(struct), byref(out))
        return Mesh._from_handle(out, owned=True, source=self._source)

    def save(self, path) -> None:
        """Write the mesh; the format follows the extension (.stl .ply .obj .off)."""
        lib.tw_mesh_save(self._handle.pointer, os.fsencode(path))

    def __repr__(self):
        r = self.report
        extent = " x ".join(f"{e:.4g}" for e in r["extent"])
        state = "watertight" if r["watertight"] else f"open ({r['boundary_edges']} boundary edges)"
        return (f"Mesh({self.vertex_count} vertices, {self.face_count} faces, {state}, "
                f"extent {extent} m, source {self._source!r})")


def _length(value) -> float:
    return parse_quantity(value, "length") if isinstance(value, str) else float(value)
