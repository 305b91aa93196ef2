"""Deterministic test objects: thin-walled surfaces of revolution with a per-vertex thickness.

Every generator returns ``(mesh, thickness)``: a :class:`thinwall.Mesh` (metres, z up, base at
z = 0, faces counter-clockwise seen from outside, seam-welded so that cleaning changes nothing)
and a numpy array with the wall thickness of each vertex of that mesh, in metres.

The triangulation is structured: the meridian (the profile curve in the (r, z) half-plane) is
sampled at rows spaced sqrt(3)/2 of the target edge, each row is a ring of vertices spaced one
target edge apart (the ring's vertex count follows its circumference), consecutive rows are
staggered by half a segment, and rows are stitched in angular order (see _stitch). On a cylinder
this is the equilateral lattice; discs (base, cap) are concentric rings whose counts decrease
towards a five-triangle fan at the centre. The smallest angle is above 27 degrees on every shape
at every resolution >= 32 (above 32 degrees from resolution 40; the tests check > 27).

``resolution`` is the number of segments around the main ring (the cylinder, the cup's rim, the
bottle's body; at least 32); the target edge is 2 pi r / resolution. Vertex counts (exact for
the default dimensions, ``tests/python/test_shapes.py`` checks the growth):

==========  ==========  ===========  ==========  ==========  ========
resolution  cylinder    cylinder     cup "none"  cup "bead"  bottle
            (closed)    (open top)   or "band"
==========  ==========  ===========  ==========  ==========  ========
32          834         753          485         554         1,023
64          3,266       2,913        1,929       2,137       4,087
128         13,058      11,585       7,539       8,506       16,371
256         52,226      46,337       29,928      33,790      65,302
==========  ==========  ===========  ==========  ==========  ========

The count grows as resolution squared; :func:`bottle_with_vertices` picks the resolution for a
wanted size. For the stiffness-map benchmark: 2,000 -> resolution 45 (2,002 vertices),
12,000 -> 110 (12,074), 50,000 -> 224 (49,891).
"""
from __future__ import annotations

import math

import numpy as np

from .mesh import Mesh

__all__ = ["cylinder", "cup", "bottle", "bottle_with_vertices"]

_ROW_SPACING = math.sqrt(3.0) / 2.0  # row height of an equilateral lattice, in target edges


class _Meridian:
    """A profile curve in the (r, z) half-plane, built from pieces and sampled at one spacing."""

    def __init__(self, start):
        self._pieces = []
        self._end = (float(start[0]), float(start[1]))

    @property
    def end(self):
        return self._end

    def curve(self, function):
        """Appends a piece given as t -> (r, z) for t in [0, 1], starting at the current end."""
        self._pieces.append(function)
        r, z = function(np.array([1.0]))
        self._end = (float(r[0]), float(z[0]))
        return self

    def line(self, to):
        """Appends a straight piece to the point `to`."""
        (r0, z0), (r1, z1) = self._end, to
        return self.curve(lambda t: (r0 + t * (r1 - r0), z0 + t * (z1 - z0)))

    def arc(self, centre, radius, phi0, phi1):
        """Appends a circular arc around `centre` from angle phi0 to phi1 (radians, from +r)."""
        rc, zc = centre
        return self.curve(lambda t: (rc + radius * np.cos(phi0 + t * (phi1 - phi0)),
                                     zc + radius * np.sin(phi0 + t * (phi1 - phi0))))

    def sample(self, spacing):
        """Points along the curve, every piece split into equal arc lengths close to `spacing`;
        the ends of the pieces (the profile's corners) are always sample points."""
        r0, z0 = self._pieces[0](np.array([0.0]))
        rs, zs = [np.asarray(r0, dtype=float)], [np.asarray(z0, dtype=float)]
        for piece in self._pieces:
            t = np.linspace(0.0, 1.0, 2001)
            r, z = piece(t)
            arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(r), np.diff(z)))])
            count = max(1, int(round(arc[-1] / spacing)))
            t_samples = np.interp(np.linspace(0.0, arc[-1], count + 1)[1:], arc, t)
            r, z = piece(t_samples)
            rs.append(np.asarray(r, dtype=float))
            zs.append(np.asarray(z, dtype=float))
        return np.concatenate(rs), np.concatenate(zs)


def _revolve(r, z, edge):
    """Vertices and faces of the surface swept by the meridian samples (r, z) about the z axis.

    Points with r = 0 are poles (one vertex). The meridian must run bottom -> outward -> up ->
    inward for outward-facing triangles.
    """
    pole = 1e-9 * float(np.max(r))
    rings, blocks, count = [], [], 0
    for k, (rk, zk) in enumerate(zip(r, z)):
        if rk <= pole:
            blocks.append(np.array([[0.0, 0.0, zk]]))
            rings.append(count)  # a pole: one vertex index
        else:
            m = max(3, int(round(2.0 * math.pi * rk / edge)))
            angles = (k % 2) * math.pi / m + 2.0 * math.pi * np.arange(m) / m
            blocks.append(np.column_stack([rk * np.cos(angles), rk * np.sin(angles), np.full(m, zk)]))
            rings.append(np.arange(count, count + m))
        count += len(blocks[-1])
    vertices = np.vstack(blocks)
    faces = []
    for a, b in zip(rings[:-1], rings[1:]):
        if isinstance(a, int):
            faces.append(np.column_stack([np.full(len(b), a), np.roll(b, -1), b]))
        elif isinstance(b, int):
            faces.append(np.column_stack([a, np.roll(a, -1), np.full(len(a), b)]))
        else:
            faces.append(_stitch(vertices, a, b))
    return vertices, np.vstack(faces).astype(np.int32)


def _stitch(vertices, a, b):
    """Triangles between consecutive rings a (earlier on the meridian) and b: the strip walks
    around both rings together, always advancing on the ring whose next edge (its midpoint)
    comes first in angle. This merge of two sorted sequences gives the same triangles as the
    shortest-diagonal rule on these rings, vectorised."""
    turn = 2.0 * math.pi
    angle_a = np.arctan2(vertices[a, 1], vertices[a, 0])
    angle_b = np.arctan2(vertices[b, 1], vertices[b, 0])
    offset_b = np.angle(np.exp(1j * (angle_b - angle_a[0])))  # in (-pi, pi] from a[0]
    start = int(np.argmin(np.abs(offset_b)))
    b, angle_b = np.roll(b, -start), np.roll(angle_b, -start)
    na, nb = len(a), len(b)
    # Angles from a[0] along one turn of each ring, ending where the ring started (+ 2 pi).
    unrolled_a = np.append(np.mod(angle_a - angle_a[0], turn), turn)
    unrolled_b = offset_b[start] + np.append(np.mod(angle_b - angle_b[0], turn), turn)
    # Step k on a (k = 1..na) crosses edge a[k-1]a[k]; likewise on b; merge by edge midpoints.
    keys = np.concatenate([0.5 * (unrolled_a[1:] + unrolled_a[:-1]), 0.5 * (unrolled_b[1:] + unrolled_b[:-1])])
    on_a = np.concatenate([np.ones(na, bool), np.zeros(nb, bool)])
    order = np.lexsort((~on_a, keys))
    on_a = on_a[order]
    i = np.cumsum(on_a) - on_a  # a-steps taken before each step
    j = np.cumsum(~on_a) - ~on_a  # b-steps taken before each step
    first = a[i % na]
    second = np.where(on_a, a[(i + 1) % na], b[(j + 1) % nb])
    third = b[j % nb]
    return np.column_stack([first, second, third])


def _finish(meridian, edge, thickness_of):
    """Builds the Mesh of a meridian and evaluates the thickness on the mesh's own vertices."""
    vertices, faces = _revolve(*meridian.sample(_ROW_SPACING * edge), edge)
    mesh = Mesh(vertices, faces)
    v = mesh.vertices
    thickness = np.asarray(thickness_of(np.hypot(v[:, 0], v[:, 1]), v[:, 2]), dtype=float)
    return mesh, np.broadcast_to(thickness, (len(v),)).copy()


def _check_positive(**values):
    for name, value in values.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive number, got {value!r}")


def _check_resolution(resolution):
    if not isinstance(resolution, (int, np.integer)) or resolution < 32:
        raise ValueError(f"resolution must be an integer >= 32 (segments around the widest ring; "
                         f"coarser rings give triangles below 25 degrees), got {resolution!r}")


def cylinder(radius=0.03, height=0.1, resolution=64, thickness=3.5e-4, closed=True):
    """A cylinder standing on its base at z = 0 with constant wall thickness.

    closed=True: base and top discs (watertight); closed=False: open top (a can without lid).
    resolution 64 gives 3,266 vertices (closed).
    """
    _check_positive(radius=radius, height=height, thickness=thickness)
    _check_resolution(resolution)
    meridian = _Meridian((0.0, 0.0)).line((radius, 0.0)).line((radius, height))
    if closed:
        meridian.line((0.0, height))
    return _finish(meridian, 2 * math.pi * radius / resolution, lambda r, z: thickness)


def cup(rim="none", top_radius=0.04, height=0.1, flare_deg=5.7, resolution=64, thickness=3.5e-4,
        band_thickness=None, band_width=0.01, bead_radius=0.0025, wall=None):
    """A plastic cup: closed flat base, a wall flaring by flare_deg, open top.

    rim="none": plain wall; rim="band": the thickness field is band_thickness (default 3x the
    wall) over the top band_width of the wall; rim="bead": the geometry ends in a rolled rim, the
    wall curling outward into a 270-degree roll of radius bead_radius (top at height +
    bead_radius). resolution 64 gives 1,929 vertices ("none"/"band").

    wall (metres, rim "none" only): the closed solid a scanner or CAD model gives instead, the
    plain cup's surface offset by +-wall/2 (outer and inner face), joined by a half-round lip over
    the rim and a solid base disc from z = -wall/2 to wall/2; the thickness field is `thickness`.
    """
    if rim not in ("none", "band", "bead"):
        raise ValueError(f"rim must be 'none', 'band' or 'bead', got {rim!r}")
    if wall is not None:
        if rim != "none":
            raise ValueError(f"a solid wall is built on the plain cup (rim='none'), got rim={rim!r}")
        _check_positive(wall=wall)
        return _solid_cup(top_radius, height, flare_deg, resolution, thickness, wall)
    band_thickness = 3.0 * thickness if band_thickness is None else band_thickness
    _check_positive(top_radius=top_radius, height=height, thickness=thickness,
                    band_thickness=band_thickness, band_width=band_width, bead_radius=bead_radius)
    _check_resolution(resolution)
    if not 0 <= flare_deg < 45:
        raise ValueError(f"flare_deg must lie in [0, 45), got {flare_deg!r}")
    base_radius = top_radius - height * math.tan(math.radians(flare_deg))
    if base_radius <= 0:
        raise ValueError(f"the flare of {flare_deg} degrees over {height} m leaves no base "
                         f"(top_radius {top_radius} m)")
    meridian = _Meridian((0.0, 0.0)).line((base_radius, 0.0)).line((top_radius, height))
    if rim == "bead":
        meridian.arc((top_radius + bead_radius, height), bead_radius, math.pi, -0.5 * math.pi)
    edge = 2 * math.pi * top_radius / resolution
    if rim == "band":
        return _finish(meridian, edge, lambda r, z: np.where(z >= height - band_width - 1e-12,
                                                             band_thickness, thickness))
    return _finish(meridian, edge, lambda r, z: thickness)


def _solid_cup(top_radius, height, flare_deg, resolution, thickness, wall):
    """The closed solid of the plain cup's surface with a wall `wall` thick (see :func:`cup`)."""
    _check_positive(top_radius=top_radius, height=height, thickness=thickness)
    _check_resolution(resolution)
    base_radius = top_radius - height * math.tan(math.radians(flare_deg))
    if not 0 <= flare_deg < 45 or base_radius <= wall:
        raise ValueError(f"flare_deg {flare_deg!r} over height {height} leaves no base for a {wall} m wall")
    length = math.hypot(top_radius - base_radius, height)
    tangent = np.array([top_radius - base_radius, height]) / length
    normal = np.array([tangent[1], -tangent[0]])  # outward, in (r, z)
    half = 0.5 * wall

    def corner(side):  # where the offset wall meets the offset base plane z = -side * half
        start = np.array([base_radius, 0.0]) + side * half * normal
        s = (-side * half - start[1]) / tangent[1]
        return tuple(start + s * tangent)

    top_out = tuple(np.array([top_radius, height]) + half * normal)
    top_in = tuple(np.array([top_radius, height]) - half * normal)
    phi = math.atan2(normal[1], normal[0])
    meridian = (_Meridian((0.0, -half)).line(corner(1)).line(top_out)
                .arc((top_radius, height), half, phi, phi + math.pi)
                .line(corner(-1)).line((0.0, half)))
    return _finish(meridian, 2 * math.pi * top_radius / resolution, lambda r, z: thickness)


def bottle(height=0.2, radius=0.035, resolution=64, wall=3.5e-4, cap_thickness=1.5e-3,
           neck_radius=0.0125, cap_radius=0.015):
    """A PET-like bottle: flat base with a 5 mm fillet, cylindrical body up to 0.625 height, a
    smooth S-shaped shoulder to the neck at 0.825 height, the neck up to 0.875 height, then a
    closed cap (radius cap_radius) up to the top. The cap region (neck and cap) has thickness
    cap_thickness, the rest `wall`. Watertight; resolution 64 gives 4,087 vertices.
    """
    _check_positive(height=height, radius=radius, wall=wall, cap_thickness=cap_thickness,
                    neck_radius=neck_radius, cap_radius=cap_radius)
    _check_resolution(resolution)
    if not neck_radius < cap_radius < radius:
        raise ValueError(f"need neck_radius < cap_radius < radius, got {neck_radius}, "
                         f"{cap_radius}, {radius}")
    fillet = min(0.005, 0.5 * radius)
    z_shoulder, z_neck, z_cap = 0.625 * height, 0.825 * height, 0.875 * height
    meridian = (_Meridian((0.0, 0.0)).line((radius - fillet, 0.0))
                .arc((radius - fillet, fillet), fillet, -0.5 * math.pi, 0.0)
                .line((radius, z_shoulder))
                .curve(lambda t: (neck_radius + (radius - neck_radius) * 0.5 * (1 + np.cos(np.pi * t)),
                                  z_shoulder + t * (z_neck - z_shoulder)))
                .line((neck_radius, z_cap))
                .line((cap_radius, z_cap + (cap_radius - neck_radius)))  # the cap's 45-degree skirt
                .line((cap_radius, height))
                .line((0.0, height)))
    return _finish(meridian, 2 * math.pi * radius / resolution,
                   lambda r, z: np.where(z >= z_neck - 1e-12, cap_thickness, wall))


def bottle_with_vertices(n, **kwargs):
    """A :func:`bottle` with about n vertices (within a few per cent): the resolution is scaled
    from the count at resolution 64 (counts grow as resolution squared)."""
    if not isinstance(n, (int, np.integer)) or n < 500:
        raise ValueError(f"n must be an integer >= 500 vertices, got {n!r}")
    reference, _ = bottle(resolution=64, **kwargs)
    return bottle(resolution=max(8, int(round(64 * math.sqrt(n / reference.vertex_count)))), **kwargs)
