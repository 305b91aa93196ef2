"""``thinwall curve MAP.twmap --vertex i`` (or ``--grasp k``): the geometrically nonlinear pinch
curve at a vertex of a stiffness map, printed and drawn (--png): linear and nonlinear, delta_max,
the first limit point and F_G. The shell model is rebuilt from the map's mesh and provenance."""
from __future__ import annotations

import numpy as np

from .._files import json_text
from ..units import parse_quantity
from ._common import mesh_and_thickness


SUMMARY = "nonlinear pinch curve (force against deflection) at a vertex or a grasp"
DESCRIPTION = ("Follow the geometrically nonlinear pinch at a vertex of a .twmap map (its "
               "mesh, material, fixture and thickness) and print and plot the curve.")
MAP_FILE = True  # the first argument is a .twmap stiffness map


def add_arguments(parser) -> None:
    """The arguments of ``thinwall curve``."""
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--vertex", type=int, help="the pinched vertex (its map partner closes on it)")
    where.add_argument("--grasp", type=int, metavar="K",
                       help="the K-th (0-based) grasp of `thinwall rank --contacts point`")
    parser.add_argument("--force", default="10N", help="grip force F_G (default 10N)")
    parser.add_argument("--force-max", default=None, help="end of the curve (default 2 F_G)")
    parser.add_argument("--steps", type=int, default=20, help="first step force_max / steps (default 20)")
    parser.add_argument("--delta-max", default="5mm", help="acceptable deformation (default 5mm)")
    parser.add_argument("--follower", action="store_true", help="forces turn with the surface")
    parser.add_argument("--thickness", help="wall thickness, when the map's varies (e.g. 0.35mm)")
    parser.add_argument("--mesh", metavar="SPEC",
                        help="the mesh the map was made from (a built-in 'builtin:NAME' gives its "
                             "thickness field)")
    parser.add_argument("--png", metavar="FIG.png", help="write the figure")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead")


def model_of_map(smap, thickness=None, mesh_spec=None):
    """The shell model a map was computed on: its mesh, material, fixture and antipode rule from
    the provenance; the thickness from the map when uniform, else from --thickness or --mesh."""
    from ..model import Model
    p = smap.provenance
    if p.get("surface", {}).get("model", "as_is") != "as_is":
        raise ValueError("the map lives on the mid-surface of a solid wall; the pinch curve needs an "
                         "as-is surface model (thinwall stiffness --surface as_is)")
    mesh = smap.mesh
    if thickness is None and mesh_spec is not None:
        built, thickness = mesh_and_thickness(mesh_spec)
        if built.vertex_count != mesh.vertex_count:
            raise ValueError(f"--mesh {mesh_spec} has {built.vertex_count} vertices, the map "
                             f"{mesh.vertex_count}: not the map's mesh")
    if thickness is None:
        if not np.isclose(p["thickness_min"], p["thickness_max"], rtol=1e-12, atol=0):
            raise ValueError(f"the map's thickness varies ({p['thickness_min']:.4g}-"
                             f"{p['thickness_max']:.4g} m): give --thickness or --mesh SPEC")
        thickness = p["thickness_min"]
    antipodes = p.get("antipodes", {})
    return Model(mesh, material=None, E=p["youngs_modulus"], nu=p["poisson_ratio"],
                 thickness=thickness, fixture=p["fixture"], up=p["up"],
                 base_tolerance=p["base_tolerance"], pinch=antipodes.get("pinch", "auto"),
                 max_pinch_width=antipodes.get("max_pinch_width", 0.15))


def run(args) -> int:
    from .. import StiffnessMap
    smap = StiffnessMap.load(args.map)
    grip = parse_quantity(args.force, "force")
    delta_max = parse_quantity(args.delta_max, "length")
    force_max = 2 * grip if args.force_max is None else parse_quantity(args.force_max, "force")
    if not (grip > 0 and force_max > 0 and delta_max > 0):
        raise ValueError("--force, --force-max and --delta-max must be positive")
    nv = len(smap.stiffness)
    partner = None
    if args.grasp is not None:
        from ..scores import rank_point_contacts
        if args.grasp < 0:
            raise ValueError(f"--grasp {args.grasp} must be >= 0")
        grasps = rank_point_contacts(smap, force=grip, top=args.grasp + 1)
        if args.grasp >= len(grasps):
            raise ValueError(f"--grasp {args.grasp}: the map has only {len(grasps)} feasible point grasps")
        vertex, partner = (int(v) for v in grasps[args.grasp].vertices[:2])
    else:
        vertex = args.vertex
        if not 0 <= vertex < nv:
            raise ValueError(f"--vertex {vertex} is not a vertex of the {nv}-vertex map")
    thickness = parse_quantity(args.thickness, "length") if args.thickness else None
    model = model_of_map(smap, thickness, args.mesh)
    curve = model.pinch_curve(vertex, partner=partner, force_max=force_max, steps=args.steps,
                              follower=args.follower, max_deflection=4 * delta_max)
    at_delta, at_grip = curve.force_at(delta_max), curve.deflection_at(grip)
    summary = {"map": args.map, "vertex": curve.vertex, "partner": curve.partner,
               "linear_stiffness": curve.linear_stiffness, "force_at_delta_max": at_delta,
               "linear_force_at_delta_max": curve.linear_stiffness * delta_max,
               "deflection_at_grip_force": at_grip, "grip_force": grip,
               "critical": curve.critical, "critical_force": curve.critical_force,
               "critical_deflection": curve.critical_deflection,
               "half_stiffness_force": curve.half_stiffness_force, "completed": curve.completed,
               "factorizations": curve.factorizations, "png": args.png,
               "force": curve.force.tolist(), "deflection": curve.deflection.tolist()}
    if args.png:
        from ..curve_plot import curve_figure
        curve_figure(curve, path=args.png, delta_max=delta_max, grip_force=grip,
                     title=f"{args.map}: vertex {curve.vertex}")
    if args.json:
        print(json_text(summary, indent=2))
        return 0

    def show(value, scale, unit):
        return "beyond the curve" if value is None else f"{scale * value:.3g} {unit}"
    print(f"{args.map}: pinch curve at vertex {curve.vertex} (partner {curve.partner}), "
          f"{len(curve.force)} points to {curve.force[-1]:.3g} N, {curve.factorizations} factorizations")
    print(f"  linear s(x) {curve.linear_stiffness:.4g} N/m; delta_max {1e3 * delta_max:g} mm at "
          f"{show(at_delta, 1, 'N')} (linear {curve.linear_stiffness * delta_max:.3g} N)")
    print(f"  at F_G {grip:g} N: {show(at_grip, 1e3, 'mm')} (linear {1e3 * grip / curve.linear_stiffness:.3g} mm)")
    critical = (f"{curve.critical} point at {curve.critical_force:.3g} N, {1e3 * curve.critical_deflection:.3g} mm"
                if curve.critical else "no limit point")
    print(f"  {critical}; tangent halved {show(curve.half_stiffness_force, 1, 'N') if curve.half_stiffness_force else 'never'}")
    if args.png:
        print(f"  wrote {args.png}")
    return 0
