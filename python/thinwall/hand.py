"""Hands with three or more fingers (issue 12).

:class:`Hand` wraps a ``tw_hand``: the URDF's fingers (serial chains from the palm), each closed
by one drive along its coupled joints, and the spread drive. :func:`plan_hand` closes sampled
pre-grasps GraspIt-style, scores them through the coupling matrix of the model (u = C f) and by
Ferrari-Canny epsilon, and returns :class:`HandGrasps`. :func:`ferrari_canny` and
:func:`contact_deformation` expose the two building blocks.
"""
from __future__ import annotations

import json
import os
from ctypes import byref, c_char_p, c_double, c_void_p
from dataclasses import dataclass

import numpy as np

from . import _abi
from ._abi import lib
from ._progress import Progress
from ._handle import Handle
from .scores import score_options
from .stiffness_map import map_handle
from .units import parse_quantity


def _doubles(values):
    array = np.ascontiguousarray(values, dtype=np.float64)
    return array, array.ctypes.data_as(_abi.c_double_p)


def _pose_array(pose):
    return (c_double * 16)(*np.ascontiguousarray(pose, dtype=float).reshape(16))


class Hand:
    """A URDF hand: fingers, their closing joints and rates, spread joints (immutable)."""

    def __init__(self, handle: Handle, path: str):
        self._handle = handle
        self.path = os.fspath(path)
        text = c_char_p()
        lib.tw_hand_describe(handle.pointer, byref(text))
        self.description = json.loads(text.value.decode())
        self.name = self.description["name"]
        self.fingers = self.description["fingers"]
        self.joints = [j["name"] for j in self.description["joints"]]
        self.links = [link["name"] for link in self.description["links"]]
        self.spread_range = (0.0, self.description["spread_max"])
        self.approach_axis = np.array(self.description["approach"])

    @classmethod
    def from_urdf(cls, path, config=None, package_path=None, ignore_self_collision=True) -> "Hand":
        """Load a URDF as a hand; ``config`` is the override JSON (default:
        ``<stem>.gripper.json`` beside the URDF when present; docs/grippers.md)."""
        from .gripper import gripper_options
        options = gripper_options(config, package_path, ignore_self_collision)
        out = c_void_p()
        lib.tw_hand_load(os.fsencode(path), byref(options), byref(out))
        return cls(Handle(out, lib.tw_hand_release), path)

    @property
    def handle(self) -> c_void_p:
        """The tw_hand handle (borrowed)."""
        return self._handle.pointer

    def joint_values(self, spread=0.0, drives=None) -> dict:
        """Every joint's value by name at a spread drive and one closing drive per finger
        (default all open)."""
        values = np.empty(len(self.joints))
        pointer = None
        if drives is not None:
            drives, pointer = _doubles(drives)
            if drives.shape != (len(self.fingers),):
                raise ValueError(f"drives must hold one value per finger ({len(self.fingers)})")
        lib.tw_hand_joint_values(self.handle, float(spread), pointer,
                                 values.ctypes.data_as(_abi.c_double_p))
        return dict(zip(self.joints, values.tolist()))

    def link_poses(self, joints: dict) -> dict:
        """Link poses (4x4, root frame) by name for joint values by name (missing: open)."""
        values = self.joint_values()
        unknown = set(joints) - set(values)
        if unknown:
            raise ValueError(f"unknown joints {sorted(unknown)}; the hand has {self.joints}")
        values.update(joints)
        array, pointer = _doubles([values[name] for name in self.joints])
        out = np.empty((len(self.links), 4, 4))
        lib.tw_hand_link_poses(self.handle, pointer, out.ctypes.data_as(_abi.c_double_p))
        return dict(zip(self.links, out))

    def link_surface(self, link) -> tuple:
        """(vertices n x 3, faces m x 3) of a link's collision surface in its own frame."""
        from .gripper import link_surface
        i = link if isinstance(link, int) else self.links.index(link)
        return link_surface(lib.tw_hand_link_surface, self.handle, i)

    def surface(self, pose=None, joints=None) -> tuple:
        """The whole collision surface (vertices, faces) with the root at ``pose`` (object
        frame) and joint values by name (default open)."""
        pose = np.eye(4) if pose is None else np.asarray(pose, dtype=float)
        poses = self.link_poses(joints or {})
        ignored = {link["name"] for link in self.description["links"] if link["ignored"]}
        all_v, all_f, offset = [], [], 0
        for name in self.links:
            v, f = self.link_surface(name)
            if name in ignored or not len(f):
                continue
            t = pose @ poses[name]
            all_v.append(v @ t[:3, :3].T + t[:3, 3])
            all_f.append(f + offset)
            offset += len(v)
        return np.vstack(all_v), np.vstack(all_f)

    def close(self, mesh, pose, spread=0.0, tolerance=5e-4) -> dict:
        """Close every finger onto ``mesh`` from the root at ``pose``: ``drives``, ``touching``
        (bool per finger), ``gaps`` (m per finger) and ``joints`` by name."""
        k = len(self.fingers)
        drives, touching, gaps = np.empty(k), np.empty(k, dtype=np.int32), np.empty(k)
        lib.tw_hand_close(self.handle, mesh.handle, _pose_array(pose), float(spread), float(tolerance),
                          drives.ctypes.data_as(_abi.c_double_p),
                          touching.ctypes.data_as(_abi.c_int32_p), gaps.ctypes.data_as(_abi.c_double_p))
        return {"drives": drives, "touching": touching.astype(bool), "gaps": gaps,
                "joints": self.joint_values(spread, drives)}

    def distance(self, mesh, pose, joints=None, link=None) -> float:
        """Smallest distance (m; 0 when touching or inside) between the mesh and ``link`` (name;
        default every link) of the hand at ``pose`` with joint values by name (default open)."""
        values = self.joint_values()
        values.update(joints or {})
        _, pointer = _doubles([values[name] for name in self.joints])
        out = c_double()
        lib.tw_hand_distance(self.handle, mesh.handle, _pose_array(pose), pointer,
                             -1 if link is None else self.links.index(link), byref(out))
        return out.value

    def describe(self) -> str:
        """A few lines: fingers with their closing joints and rates, spread, approach."""
        d = self.description
        lines = [f"{self.path}: hand '{self.name}', root link {d['root_link']}, {len(self.fingers)} fingers "
                 f"({d['derivation']})",
                 f"  approach axis {np.round(self.approach_axis, 4).tolist()}, palm centre "
                 f"{np.round(np.array(d['palm_centre']) * 1e3, 1).tolist()} mm; spread drive 0 .. "
                 f"{d['spread_max']:.4g} rad turns {d.get('spread_joints', {})}"]
        for f in self.fingers:
            closing = ", ".join(f"{name} x{rate:g}" for name, rate in f["closing_joints"].items())
            lines.append(f"  finger {f['name']}: closes {closing} (drive 0 .. {f['drive_max']:.4g}); "
                         f"spread joint {f['spread']}; links {', '.join(f['links'])}")
        return "\n".join(lines)


@dataclass(frozen=True)
class HandGrasp:
    """One hand grasp: root pose (4x4, object frame), joint values by URDF name, the contacts
    (finger, link, point, normal, force, displacement, deflection), the k x k coupling matrix,
    the largest deformation, each score and epsilon."""
    pose: np.ndarray
    joints: dict
    contacts: list
    coupling: np.ndarray
    deformation: float
    S_d: float
    S_n: float
    S_c: float
    S_h: float
    S_G: float
    epsilon: float
    spread: float
    record: dict

    @property
    def deflections(self) -> np.ndarray:
        """|u_i| of every contact (m)."""
        return np.array([c["deflection"] for c in self.contacts])

    @property
    def forces(self) -> np.ndarray:
        """(k, 3) contact forces (N)."""
        return np.array([c["force"] for c in self.contacts])

    @property
    def least_forces(self):
        """With ``forces="least"``: the least forces holding the weight (dict: mass, forces k x 3,
        displacements k x 3, deflections, deformation; or mass and ``infeasible``), else None."""
        return self.record.get("least_forces")


class HandGrasps(list):
    """Hand grasps best first, with ``provenance``."""

    def __init__(self, grasps, provenance):
        super().__init__(grasps)
        self.provenance = provenance

    def table(self) -> str:
        """One line per grasp: scores, epsilon, contacts and the largest deflection."""
        lines = ["  #    S_G    S_d    S_n    S_c    S_h  epsilon  contacts  max |u| mm  centre mm"]
        for i, g in enumerate(self):
            centre = np.round(np.array(g.record["centre"]) * 1e3, 1).tolist()
            lines.append(f"{i:3d} {g.S_G:6.3f} {g.S_d:6.3f} {g.S_n:6.3f} {g.S_c:6.3f} {g.S_h:6.3f} "
                         f"{g.epsilon:8.4f} {len(g.contacts):9d} {g.deformation * 1e3:11.3f}  {centre}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """JSON-ready: the library's records and the provenance."""
        return {"provenance": self.provenance, "grasps": [g.record for g in self]}


def _grasp(record) -> HandGrasp:
    return HandGrasp(pose=np.array(record["pose"]), joints=dict(record["joints"]),
                     contacts=list(record["contacts"]), coupling=np.array(record["coupling"]),
                     deformation=record["deformation"], S_d=record["S_d"], S_n=record["S_n"],
                     S_c=record["S_c"], S_h=record["S_h"], S_G=record["S_G"],
                     epsilon=record["epsilon"], spread=record["spread"], record=record)


def model_of(smap):
    """The :class:`thinwall.Model` a stiffness map was computed from: the one that computed it
    in this process, else rebuilt from the map's mesh and provenance (uniform thickness only)."""
    model = getattr(smap, "_model", None)
    if model is not None:
        return model
    from .model import Model
    p = smap.provenance
    if p.get("thickness_min") != p.get("thickness_max"):
        raise ValueError("the map was loaded from a file and has a thickness field: pass model= "
                         "(the thinwall.Model it was computed from)")
    return Model(smap.mesh, E=p["youngs_modulus"], nu=p["poisson_ratio"], thickness=p["thickness_min"],
                 fixture=p["fixture"], up=p["up"], base_tolerance=p["base_tolerance"] or None,
                 pinch=p["antipodes"]["pinch"])


_LENGTHS = ("clearance", "standoff", "tolerance", "nms_distance")
_COUNTS = ("approaches", "rolls", "spreads", "depths", "min_contacts", "cone_edges", "top",
           "shortlist", "threads")


def plan_hand(smap, hand: Hand, model=None, force=10.0, friction=0.5, epsilon_weight=0.0,
              palm_contact=False, seed=1, ground=True, nms_angle_deg=30.0, progress=False,
              forces="equal", mass=0.2, closure_first=True, **options) -> HandGrasps:
    """Hand grasps on a stiffness map, best first: sampled approaches x rolls x spreads x
    depths, each closed, collision-checked and scored (S_G with u = C f from ``model``'s
    coupling, default :func:`model_of` the map; Ferrari-Canny epsilon with ``friction``);
    with ``closure_first`` the force-closed grasps (epsilon > 0) come before the others.
    ``forces="least"`` adds to each grasp the least forces holding ``mass`` (kg) inside the
    friction cones and their deformation (:attr:`HandGrasp.least_forces`; the ranking stays on
    the equal normal forces F_G). Other keywords: approaches, rolls, spreads, depths, clearance,
    standoff, tolerance, min_contacts, cone_edges, top, shortlist, threads, nms_distance, and
    the score weights."""
    if forces not in ("equal", "least"):
        raise ValueError(f"forces = {forces!r} must be 'equal' or 'least'")
    model = model_of(smap) if model is None else model
    up = options.get("up", (0.0, 0.0, 1.0))
    struct = _abi.options(_abi.HandPlanOptions, lib.tw_hand_plan_options_default)
    score_keys = {k: options.pop(k) for k in list(options) if k not in _LENGTHS + _COUNTS}
    struct.scores = score_options(force, **score_keys)
    for name in _LENGTHS:
        if name in options:
            value = options.pop(name)
            setattr(struct, name, parse_quantity(value, "length") if isinstance(value, str) else float(value))
    for name in _COUNTS:
        if name in options:
            setattr(struct, name, int(options.pop(name)))
    struct.friction = float(friction)
    struct.epsilon_weight = float(epsilon_weight)
    struct.palm_contact = 1 if palm_contact else 0
    struct.seed = int(seed)
    struct.ground = 1 if ground else 0
    struct.closure_first = 1 if closure_first else 0
    struct.nms_angle_deg = float(nms_angle_deg)
    out = c_void_p()
    with Progress(progress) as callback:
        lib.tw_hand_plan(model.handle, map_handle(smap), hand.handle, byref(struct), callback.fn, None,
                         byref(out))
    handle = Handle(out, lib.tw_hand_grasp_set_release)
    text = c_char_p()
    lib.tw_hand_grasp_set_json(handle.pointer, byref(text))
    result = json.loads(text.value.decode())
    grasps = HandGrasps([_grasp(r) for r in result["grasps"]], result["provenance"])
    if forces == "least":
        _add_least_forces(smap.mesh, model, grasps, mass, friction, struct.cone_edges, up)
    return grasps


def _add_least_forces(mesh, model, grasps, mass, friction, cone_edges, up) -> None:
    """Each grasp's record gets the least forces holding mass (about the surface's area
    centroid, as epsilon) and u = G f under them; the provenance says so."""
    areas = np.asarray(mesh.areas)
    centroid = areas @ np.asarray(mesh.vertices) / areas.sum()
    for g in grasps:
        entry = {"mass": float(mass)}
        try:
            f = least_forces([c["point"] for c in g.contacts], [c["normal"] for c in g.contacts], centroid,
                             mass=mass, friction=friction, cone_edges=cone_edges, up=up)
        except ValueError as error:
            entry["infeasible"] = str(error)
        else:
            u = deformation_under(model, g, f)
            deflections = np.linalg.norm(u, axis=1)
            entry.update(forces=f.tolist(), displacements=u.tolist(), deflections=deflections.tolist(),
                         deformation=float(deflections.max()))
        g.record["least_forces"] = entry
    grasps.provenance["least_forces"] = {"mass": float(mass), "friction": float(friction),
                                         "centre": centroid.tolist(), "solver": "scipy.optimize.linprog (HiGHS)"}


def ferrari_canny(points, normals, friction=0.5, cone_edges=8, centre=(0.0, 0.0, 0.0),
                  torque_scale=1.0) -> float:
    """Ferrari-Canny epsilon of contacts at ``points`` with outward ``normals`` (k x 3): the
    largest wrench ball in the hull of the friction-cone wrenches (docs/scores.md)."""
    points, p = _doubles(np.reshape(points, (-1, 3)))
    normals, n = _doubles(np.reshape(normals, (-1, 3)))
    if points.shape != normals.shape:
        raise ValueError(f"points {points.shape} and normals {normals.shape} must match")
    _, c = _doubles(np.reshape(centre, 3))
    out = c_double()
    lib.tw_ferrari_canny(len(points), p, n, float(friction), int(cone_edges), c,
                         float(torque_scale), byref(out))
    return out.value


GRAVITY = 9.80665  # m/s^2


def least_forces(points, normals, centre, mass=0.2, friction=0.5, cone_edges=8,
                 up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """The least contact forces (k x 3, N) at ``points`` with outward ``normals`` (k x 3) that
    hold the weight of ``mass`` (kg, acting at ``centre`` against ``up``) inside the linearised
    friction cones of docs/scores.md: minimise the sum of the normal components subject to force
    and torque balance, an LP solved with scipy.optimize.linprog (HiGHS). ValueError when no
    forces inside the cones hold it (the grasp cannot carry its weight). For a grasp:
    ``least_forces([c["point"] for c in g.contacts], [c["normal"] for c in g.contacts], centroid)``."""
    from scipy.optimize import linprog
    centre = np.asarray(centre, float)
    points, normals = np.reshape(points, (-1, 3)), np.reshape(normals, (-1, 3))
    columns = []
    for p, n in zip(np.asarray(points, float), np.asarray(normals, float)):
        inward = -n / np.linalg.norm(n)
        arm = p - centre
        t1 = arm - arm.dot(inward) * inward
        t1 = t1 / np.linalg.norm(t1) if np.linalg.norm(t1) > 1e-12 else np.cross(inward, [1.0, 0, 0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(inward, t1)
        for e in range(cone_edges):
            a = 2 * np.pi * e / cone_edges
            f = inward + friction * (np.cos(a) * t1 + np.sin(a) * t2)
            columns.append(np.concatenate([f, np.cross(arm, f)]))
    a_eq = np.array(columns).T
    up = np.asarray(up, float) / np.linalg.norm(up)
    b_eq = np.concatenate([mass * GRAVITY * up, np.zeros(3)])
    result = linprog(np.ones(a_eq.shape[1]), A_eq=a_eq, b_eq=b_eq, bounds=(0, None), method="highs")
    if result.status != 0:
        raise ValueError(f"no contact forces inside the friction cones (mu {friction}) hold "
                         f"{mass} kg: {result.message}")
    edges = np.array(columns)[:, :3].reshape(len(points), cone_edges, 3)
    return np.einsum("ke,kec->kc", result.x.reshape(len(points), cone_edges), edges)


def deformation_under(model, grasp: HandGrasp, forces) -> np.ndarray:
    """Each contact's displacement (k x 3, m) under forces (k x 3, N): u = G f through the
    model's coupling, at the grasp's contact points (on a mid-surface model through the model
    vertices beneath them, as the planner's own deflections)."""
    vertices = [c["vertices"] for c in grasp.contacts]
    weights = [c["weights"] for c in grasp.contacts]
    return contact_deformation(model, vertices, weights, forces)


def contact_deformation(model, vertices, weights, forces) -> np.ndarray:
    """Displacements u = G f (k x 3, m) of k surface points (their face's vertex ids k x 3 and
    barycentric weights k x 3, on the mesh the model was made from: for a mid-surface model the
    user's) under forces (k x 3, N), through the model's coupling."""
    vertices = np.ascontiguousarray(np.reshape(vertices, (-1, 3)), dtype=np.int32)
    weights, w = _doubles(np.reshape(weights, (-1, 3)))
    forces, f = _doubles(np.reshape(forces, (-1, 3)))
    if not vertices.shape == weights.shape == forces.shape:
        raise ValueError("vertices, weights and forces must all be (k, 3)")
    out = np.empty(forces.shape)
    lib.tw_model_contact_deformation(model.handle, len(vertices), vertices.ctypes.data_as(_abi.c_int32_p),
                                     w, f, out.ctypes.data_as(_abi.c_double_p))
    return out
