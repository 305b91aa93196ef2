"""The stiffness map s(x) = F / |u(x)| of every vertex under its paired pinch load.

A :class:`StiffnessMap` holds a ``tw_stiffness_map``: computed from a :class:`thinwall.Model`
(one factorization, selected inversion), built from caller values (e.g. an external FEM result),
or loaded from a ``.twmap`` cache file. Array properties are read-only numpy views of the
library's memory (no copies), valid as long as any of them or the map lives.
"""
from __future__ import annotations

import json
import os
from ctypes import byref, c_char_p, c_double, c_void_p

import numpy as np

from . import _abi
from ._abi import lib
from ._progress import Progress
from .mesh import Mesh, _address, _Handle, _view
from .units import parse_quantity

PAIRED, SINGLE, CLAMPED, INNER, SOLID = 1, 2, 4, 8, 16  # TW_MAP_* flags
_METHODS = {"auto": 0, "selected_inversion": 1, "blocked_solves": 2}


def _force(value) -> float:
    return parse_quantity(value, "force") if isinstance(value, str) else float(value)


class StiffnessMap:
    """Per-vertex stiffness (N/m), displacements, partners and compliance blocks on a mesh."""

    def __init__(self, handle: _Handle):
        """Wraps an owned tw_stiffness_map handle (use compute, from_arrays or load)."""
        self._handle = handle
        mesh = c_void_p()
        lib.tw_stiffness_map_mesh(handle.pointer, byref(mesh))
        self._mesh = Mesh._from_handle(mesh, owned=False, owner=handle, source="<stiffness map>")
        self._nv = self._mesh.vertex_count

    @classmethod
    def compute(cls, model, force=10.0, progress=False, method="auto", block_size=32,
                threads=0) -> "StiffnessMap":
        """The map of a :class:`thinwall.Model` from its one factorization.

        force: F in newtons (or '10N'); method: 'auto' (the fastest: selected inversion),
        'selected_inversion' or 'blocked_solves' (the reference path, block_size right-hand
        sides per solve); progress: False, True (a bar on stderr) or f(fraction, stage) that
        returns True to cancel (CancelledError).
        """
        if method not in _METHODS:
            raise ValueError(f"method must be one of {', '.join(_METHODS)}, got {method!r}")
        options = _abi.options(_abi.StiffnessOptions, lib.tw_stiffness_options_default)
        options.force = _force(force)
        options.method = _METHODS[method]
        options.block_size = int(block_size)
        options.threads = int(threads)
        out = c_void_p()
        handle = model._handle
        with Progress(progress) as callback:
            lib.tw_stiffness_map_compute(getattr(handle, "pointer", handle), byref(options),
                                         callback.fn, None, byref(out))
        return cls(_Handle(out, lib.tw_stiffness_map_release))

    @classmethod
    def from_arrays(cls, mesh: Mesh, stiffness, partner=None, force=10.0) -> "StiffnessMap":
        """A map from per-vertex stiffness values (N/m, +inf = clamped) on ``mesh``; the
        displacements are -(F / s) n and the compliance (1 / s) n n^T."""
        s = np.ascontiguousarray(stiffness, dtype=np.float64)
        if s.shape != (mesh.vertex_count,):
            raise ValueError(f"stiffness must have one value per vertex ({mesh.vertex_count}), "
                             f"got shape {s.shape}")
        p_pointer = None
        if partner is not None:
            p = np.ascontiguousarray(partner, dtype=np.int32)
            if p.shape != s.shape:
                raise ValueError(f"partner must have one id per vertex ({mesh.vertex_count}), "
                                 f"got shape {p.shape}")
            p_pointer = p.ctypes.data_as(_abi.c_int32_p)
        out = c_void_p()
        lib.tw_stiffness_map_from_arrays(mesh.handle, s.ctypes.data_as(_abi.c_double_p),
                                         p_pointer, _force(force), byref(out))
        return cls(_Handle(out, lib.tw_stiffness_map_release))

    @classmethod
    def load(cls, path) -> "StiffnessMap":
        """Read a .twmap file (ParseError if damaged or foreign, MismatchError if inconsistent)."""
        out = c_void_p()
        lib.tw_stiffness_map_load(os.fsencode(path), byref(out))
        return cls(_Handle(out, lib.tw_stiffness_map_release))

    def save(self, path) -> None:
        """Write a .twmap file (through a temporary file and a rename: never a half file)."""
        lib.tw_stiffness_map_save(self._handle.pointer, os.fsencode(path))

    @property
    def handle(self) -> c_void_p:
        """The C tw_stiffness_map handle (valid while this object lives)."""
        return self._handle.pointer

    @property
    def mesh(self) -> Mesh:
        """The mesh the map lives on (after the model's cleaning and remeshing)."""
        return self._mesh

    def _doubles(self, function, shape):
        pointer = _abi.c_double_p()
        function(self._handle.pointer, byref(pointer))
        return _view(_address(pointer), shape, np.float64, self._handle)

    def _ints(self, function):
        pointer = _abi.c_int32_p()
        function(self._handle.pointer, byref(pointer))
        return _view(_address(pointer), (self._nv,), np.int32, self._handle)

    @property
    def force(self) -> float:
        """The grasp force F (N) of the paired loads."""
        value = c_double()
        lib.tw_stiffness_map_force(self._handle.pointer, byref(value))
        return value.value

    @property
    def stiffness(self) -> np.ndarray:
        """(nv,) s(x) = F / |u_x| in N/m; +inf on clamped vertices."""
        return self._doubles(lib.tw_stiffness_map_stiffness, (self._nv,))

    @property
    def displacement(self) -> np.ndarray:
        """(nv, 3) displacement u_x of each vertex under its own load case (m)."""
        return self._doubles(lib.tw_stiffness_map_displacement, (self._nv, 3))

    @property
    def partner_displacement(self) -> np.ndarray:
        """(nv, 3) displacement u_y of each vertex's antipode in the same load case (m)."""
        return self._doubles(lib.tw_stiffness_map_partner_displacement, (self._nv, 3))

    @property
    def compliance(self) -> np.ndarray:
        """(nv, 3, 3) translational compliance block G_xx of each vertex (m/N)."""
        return self._doubles(lib.tw_stiffness_map_compliance, (self._nv, 3, 3))

    @property
    def antipode(self) -> np.ndarray:
        """(nv,) partner vertex of each vertex's load case, -1 where there is none."""
        return self._ints(lib.tw_stiffness_map_partner)

    @property
    def rule(self) -> np.ndarray:
        """(nv,) which rule found the partner: 0 none, 1 along -n, 2 horizontal pinch."""
        return self._ints(lib.tw_stiffness_map_rule)

    @property
    def flags(self) -> np.ndarray:
        """(nv,) TW_MAP_* bits: PAIRED (1), SINGLE (2, no antipode), CLAMPED (4)."""
        return self._ints(lib.tw_stiffness_map_flags)

    @property
    def provenance(self) -> dict:
        """Where the map comes from: mesh hash, material, thickness, fixture, options, version."""
        text = c_char_p()
        lib.tw_stiffness_map_provenance(self._handle.pointer, byref(text))
        return json.loads(text.value.decode())

    def to_ply(self, path, log=True, cmap="viridis") -> None:
        """Write the mesh coloured by stiffness (log10 scale by default; clamped vertices take
        the stiffest colour) with the raw per-vertex values as extra PLY properties."""
        from .ply import colours_for, write_ply
        stiffness = self.stiffness
        write_ply(path, self.mesh.vertices, self.mesh.faces, colours_for(stiffness, cmap, log),
                  {"stiffness": stiffness,
                   "displacement": np.linalg.norm(self.displacement, axis=1),
                   "antipode": self.antipode, "flags": self.flags})

    def summary(self) -> dict:
        """Counts and stiffness statistics (finite values) for reports."""
        s = self.stiffness
        flags = self.flags
        finite = s[np.isfinite(s)]
        stats = ({"min": float(finite.min()), "median": float(np.median(finite)),
                  "max": float(finite.max())} if finite.size else {})
        return {"vertices": int(self._nv), "force": self.force,
                "paired": int(np.count_nonzero(flags & PAIRED)),
                "single": int(np.count_nonzero(flags & SINGLE)),
                "clamped": int(np.count_nonzero(flags & CLAMPED)),
                "inner": int(np.count_nonzero(flags & INNER)), "stiffness": stats}

    def __len__(self):
        return self._nv

    def __repr__(self):
        s = self.summary()
        text = ", ".join(f"{k} {v:.4g} N/m" for k, v in s["stiffness"].items())
        return (f"StiffnessMap({s['vertices']} vertices, F = {s['force']:g} N, {s['paired']} paired, "
                f"{s['single']} single, {s['clamped']} clamped, {s['inner']} inner; {text})")


__all__ = ["StiffnessMap", "PAIRED", "SINGLE", "CLAMPED", "INNER", "SOLID"]
