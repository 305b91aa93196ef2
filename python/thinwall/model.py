"""The thin-shell finite element model of a mesh (DKT + ANDES membrane, one factorization).

``Model(mesh, material="pet", thickness=3.5e-4, ...)`` assembles and factors the stiffness once;
``coupling`` and ``solve`` reuse that factorization, and ``stiffness_map`` computes the paper's
s(x) for every vertex from it. Numbers accept SI unit strings ('0.35mm', '2.7GPa').
"""
from __future__ import annotations

import warnings
from ctypes import byref, c_double, c_void_p

import numpy as np

from . import _abi
from ._abi import lib
from ._progress import Progress
from ._handle import Handle, OnMesh
from .mesh import PINCH, Mesh
from .units import parse_quantity

__all__ = ["Model", "materials"]

_FIXTURES = {"base": 0, "free": 1}
_SURFACES = {"auto": 0, "as_is": 1, "midsurface": 2}
_SURFACE_NAMES = {1: "as_is", 2: "midsurface"}
# An as-is model whose pairs lie within the wall on more than this share warns (never silent).
SELF_PINCH_WARNING_SHARE = 0.05
_INFO_FIELDS = tuple(name for name, _ in _abi.ModelInfo._fields_ if name != "struct_size")


def materials() -> dict:
    """The material presets: ``{name: {"youngs_modulus": Pa, "poisson_ratio": -, "density": kg/m^3}}``."""
    out = {}
    for name in lib.tw_material_names().decode().split(","):
        e, nu, rho = c_double(), c_double(), c_double()
        lib.tw_material_preset(name.encode(), byref(e), byref(nu), byref(rho))
        out[name] = {"youngs_modulus": e.value, "poisson_ratio": nu.value, "density": rho.value}
    return out


def _quantity(value, kind, name):
    if isinstance(value, str):
        return parse_quantity(value, kind)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number or a string with a unit, got {value!r}") from None


class Model(OnMesh):
    """A factored shell model of ``mesh`` (a :class:`thinwall.Mesh`).

    thickness: metres (float, '0.35mm', or a per-vertex array); E (Pa or '2.7GPa') and nu
    override the material preset (material=None with E: a custom material); fixture 'base' clamps the vertices within base_tolerance
    (default 1e-3 of the height) of the lowest point along ``up``, 'free' removes rigid-body
    modes by inertia relief; pinch ('auto', 'normal', 'horizontal') chooses how each vertex's
    load partner is found; max_pinch_width (metres or '150mm', default 0.15; math.inf for no
    limit): a partner farther than that is not a pinch (the horizontal rule is tried, else the
    vertex is single); progress: True for a bar on stderr, or ``f(fraction, stage)``.

    surface ('auto', 'as_is', 'midsurface'; docs/model.md): a solid-walled mesh (a scanned cup:
    two faces 2 mm apart) is modelled on the mid-surface of its wall under 'auto'; the stiffness
    map stays on ``mesh`` (outer-face vertices carry the mid-surface point beneath them, inner
    faces are flagged INNER), while :attr:`mesh` is then the mid-surface the model lives on.
    thickness='measured' takes the scan's own wall as the thickness of the mid-surface model;
    walls: settings of the wall analysis (e.g. ``{"max_wall": "6mm"}``).
    """

    def __init__(self, mesh, material="pet", thickness=3.5e-4, E=None, nu=None, fixture="base",
                 up=(0.0, 0.0, 1.0), pinch="auto", base_tolerance=None, progress=False, threads=0,
                 max_pinch_width=0.15, surface="auto", walls=None):
        if not isinstance(mesh, Mesh):
            raise TypeError(f"mesh must be a thinwall.Mesh, got {type(mesh).__name__}")
        o = _abi.options(_abi.ModelOptions, lib.tw_model_options_default)
        if material is None and E is None:
            raise ValueError("material=None means a custom material: give E (and nu)")
        material_name = None if material is None else str(material).encode()
        o.material = material_name
        if E is not None:
            o.youngs_modulus = _quantity(E, "pressure", "E")
            if not o.youngs_modulus > 0:
                raise ValueError(f"E must be positive, got {E!r}")
        if nu is not None:
            if E is None:
                raise ValueError("nu overrides the preset only together with E")
            o.poisson_ratio = float(nu)
            if not 0 <= o.poisson_ratio < 0.5:
                raise ValueError(f"nu must lie in [0, 0.5), got {nu!r}")
        field = None
        if isinstance(thickness, str) and thickness == "measured":
            o.measured_thickness = 1
        elif np.ndim(thickness) == 0:
            o.thickness = _quantity(thickness, "length", "thickness")
        else:
            field = np.ascontiguousarray(thickness, dtype=np.float64)
            if field.shape != (mesh.vertex_count,):
                raise ValueError(f"a thickness field needs one value per vertex ({mesh.vertex_count}), "
                                 f"got shape {field.shape}")
            o.thickness_field = field.ctypes.data_as(_abi.c_double_p)
        if fixture not in _FIXTURES:
            raise ValueError(f"fixture must be 'base' or 'free', got {fixture!r}")
        o.fixture = _FIXTURES[fixture]
        up = [float(u) for u in up]
        if len(up) != 3:
            raise ValueError(f"up must have three components, got {up!r}")
        o.up = (c_double * 3)(*up)
        if pinch not in PINCH:
            raise ValueError(f"pinch must be one of {', '.join(PINCH)}, got {pinch!r}")
        o.antipodes.pinch = PINCH[pinch]
        o.antipodes.up = (c_double * 3)(*up)
        o.antipodes.max_pinch_width = _quantity(max_pinch_width, "length", "max_pinch_width")
        if base_tolerance is not None:
            o.base_tolerance = _quantity(base_tolerance, "length", "base_tolerance")
        o.threads = int(threads)
        if surface not in _SURFACES:
            raise ValueError(f"surface must be one of {', '.join(_SURFACES)}, got {surface!r}")
        o.surface = _SURFACES[surface]
        from .walls import wall_options
        o.walls = wall_options(**(walls or {}))
        out = c_void_p()
        with Progress(progress) as callback:
            lib.tw_model_create(mesh.handle, byref(o), callback.fn, None, byref(out))
        self._handle = Handle(out, lib.tw_model_release)
        self.material = str(material).lower() if E is None else "custom"
        self.fixture = fixture
        borrowed = c_void_p()
        lib.tw_model_mesh(self._handle.pointer, byref(borrowed))
        self._mesh = Mesh._from_handle(borrowed, owned=False, owner=self._handle, source=mesh._source)
        info = self.info
        if info["surface"] == "as_is" and info["self_pinch_share"] > SELF_PINCH_WARNING_SHARE:
            warnings.warn(f"{mesh._source}: modelled as given (surface='as_is'): the partners of "
                          f"{100 * info['self_pinch_share']:.0f} % of the paired vertices lie within the "
                          f"wall (a pinch of the wall against itself); surface='midsurface' models a solid wall",
                          stacklevel=2)

    @property
    def info(self) -> dict:
        """Sizes and timings: vertices, dofs, clamped_vertices, nnz_stiffness, nnz_factor,
        assembly/symbolic/numeric_seconds, youngs_modulus, poisson_ratio, min/max_thickness;
        surface ('as_is' or 'midsurface'), inner_vertices, wall_median (m), wall_share,
        self_pinch_share."""
        info = _abi.out_struct(_abi.ModelInfo)
        lib.tw_model_get_info(self._handle.pointer, byref(info))
        out = {name: getattr(info, name) for name in _INFO_FIELDS}
        out["surface"] = _SURFACE_NAMES.get(out["surface"], "as_is")
        return out

    def time_reference(self) -> dict:
        """The benchmark unit: one CHOLMOD analyse + factor of this model's stiffness without the
        pinch pairs, timed now (analyse_seconds, factor_seconds, nnz_factor, flops)."""
        out = _abi.out_struct(_abi.ReferenceFactorization)
        lib.tw_model_time_reference(self._handle.pointer, byref(out))
        return {name: getattr(out, name) for name, _ in out._fields_ if name != "struct_size"}

    def _ids(self, ids) -> np.ndarray:
        ids = np.ascontiguousarray(np.atleast_1d(ids))
        if ids.ndim != 1 or (ids.size and not np.issubdtype(ids.dtype, np.integer)):
            raise ValueError(f"ids must be a 1-D array of vertex indices, got {ids!r}")
        return np.ascontiguousarray(ids, dtype=np.int32)

    def _vectors(self, values, k, name) -> np.ndarray:
        values = np.ascontiguousarray(values, dtype=np.float64).reshape(-1, 3) if np.size(values) else \
            np.zeros((0, 3))
        if values.shape != (k, 3):
            raise ValueError(f"{name} must be a ({k}, 3) array, got shape {values.shape}")
        return values

    def solve(self, ids, forces) -> np.ndarray:
        """Displacements (nv, 3) in metres under point forces (k, 3) in newtons at vertices ids."""
        ids = self._ids(ids)
        forces = self._vectors(forces, len(ids), "forces")
        out = np.empty((self.mesh.vertex_count, 3))
        lib.tw_model_solve_contacts(self._handle.pointer, len(ids), ids.ctypes.data_as(_abi.c_int32_p),
                                    forces.ctypes.data_as(_abi.c_double_p),
                                    out.ctypes.data_as(_abi.c_double_p))
        return out

    def coupling(self, ids, directions=None, block=False):
        """Coupling matrix of contacts at vertices ids: C_ij = d_i^T G_ij d_j (k, k) in m/N;
        directions (k, 3) default to the inward normals. block=True also returns the (3k, 3k)
        translational compliance, as ``(C, G)``."""
        ids = self._ids(ids)
        k = len(ids)
        if directions is None:
            directions = -np.asarray(self.mesh.normals)[ids]
        directions = self._vectors(directions, k, "directions")
        normal = np.empty((k, k))
        full = np.empty((3 * k, 3 * k)) if block else None
        lib.tw_model_coupling(self._handle.pointer, k, ids.ctypes.data_as(_abi.c_int32_p),
                              directions.ctypes.data_as(_abi.c_double_p),
                              normal.ctypes.data_as(_abi.c_double_p),
                              full.ctypes.data_as(_abi.c_double_p) if block else None)
        return (normal, full) if block else normal

    def stiffness_map(self, force=10.0, progress=False, method="auto"):
        """The stiffness map s(x) = F / |u_x| of every vertex (a :class:`thinwall.StiffnessMap`)."""
        from .stiffness_map import StiffnessMap
        return StiffnessMap.compute(self, force=force, progress=progress, method=method)

    def pinch_curve(self, vertex, partner=None, force_max=10.0, steps=20, follower=False,
                    progress=False, threads=0, max_deflection=None):
        """Geometrically nonlinear force-deflection curve of the paired pinch at ``vertex`` (a
        :class:`thinwall.PinchCurve`): partner None = the model's antipode, -1 = single-point
        load, else a vertex; force_max in newtons; limit points are passed and reported;
        max_deflection (m): stop once |u_x| exceeds it (None: no limit)."""
        from .pinch_curve import PinchCurve
        return PinchCurve.compute(self, vertex, partner=partner, force_max=force_max, steps=steps,
                                  follower=follower, progress=progress, threads=threads,
                                  max_deflection=max_deflection)

    def __repr__(self):
        i = self.info
        return (f"Model({i['vertices']} vertices, {i['dofs']} dofs, {self.material}, "
                f"E {i['youngs_modulus']:.4g} Pa, nu {i['poisson_ratio']:.3g}, "
                f"t {i['min_thickness']:.4g}-{i['max_thickness']:.4g} m, {self.fixture} fixture, "
                f"{i['clamped_vertices']} clamped)")
