"""``thinwall stiffness MESH -o out.twmap``: the shell model of a mesh and its stiffness map."""
from __future__ import annotations

import json
import math
import time

from ..units import parse_quantity
from .info import BUILTIN_PREFIX, BUILTINS, _finite
from .info import load as load_mesh

# Widest radius of each built-in shape at its defaults: a target edge becomes a resolution
# (segments around the widest ring, edge = 2 pi r / resolution) so the thickness field stays valid.
_BUILTIN_RADIUS = {"bottle": 0.035, "cup": 0.04, "cylinder": 0.03}


def register(subparsers) -> None:
    """Add the ``stiffness`` subcommand."""
    parser = subparsers.add_parser(
        "stiffness", help="shell model of a mesh and its stiffness map (.twmap, PLY, JSON)",
        description="Assemble the thin-shell model of MESH (a file, or "
                    f"{', '.join(BUILTIN_PREFIX + b for b in BUILTINS)} with its own thickness "
                    "field), factor it once and compute s(x) = F / |u(x)| for every vertex under "
                    "its paired pinch load. Numbers take SI unit suffixes (0.35mm, 2.7GPa, 10N).")
    parser.add_argument("mesh", metavar="MESH", help="mesh file or builtin:NAME")
    parser.add_argument("-o", "--output", required=True, metavar="OUT.twmap", help="map file to write")
    parser.add_argument("--thickness", metavar="LENGTH",
                        help="wall thickness (default: 0.35mm, or the built-in shape's own field)")
    parser.add_argument("--material", default="pet", help="material preset (default pet)")
    parser.add_argument("--E", metavar="PRESSURE", help="Young's modulus overriding the preset")
    parser.add_argument("--nu", type=float, help="Poisson's ratio (with --E)")
    parser.add_argument("--fixture", choices=("base", "free"), default="base",
                        help="clamp the base (default) or leave the object free")
    parser.add_argument("--pinch", choices=("auto", "normal", "horizontal"), default="auto",
                        help="how each vertex's load partner is found (default auto)")
    parser.add_argument("--surface", choices=("auto", "as_is", "midsurface"), default="auto",
                        help="surface the shell lives on (default auto: the mid-surface of a "
                             "solid wall, e.g. a scanned cup; docs/model.md)")
    parser.add_argument("--target-edge", metavar="LENGTH", help="remesh to this edge length, e.g. 3mm")
    parser.add_argument("--scale", type=float, default=1.0,
                        help="multiply file coordinates by this (0.001 for millimetres)")
    parser.add_argument("--force", default="10N", metavar="FORCE", help="grasp force F (default 10N)")
    parser.add_argument("--method", choices=("auto", "selected_inversion", "blocked_solves"),
                        default="auto", help="how the map is computed (default auto)")
    parser.add_argument("--ply", metavar="COLOURED.ply", help="also write the mesh coloured by stiffness")
    parser.add_argument("--json", metavar="SUMMARY.json", help="also write a JSON summary")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(run=run)


def _mesh_and_thickness(args):
    """The mesh and its thickness (metres: a float or a per-vertex array)."""
    thickness = parse_quantity(args.thickness, "length") if args.thickness else None
    target = parse_quantity(args.target_edge, "length") if args.target_edge else None
    if not args.mesh.startswith(BUILTIN_PREFIX):
        mesh = load_mesh(args.mesh, scale=args.scale, target_edge=target)
        return mesh, 3.5e-4 if thickness is None else thickness
    name = args.mesh[len(BUILTIN_PREFIX):]
    if name not in BUILTINS:
        raise ValueError(f"unknown built-in shape '{name}' (known: {', '.join(BUILTINS)})")
    if args.scale != 1.0:
        raise ValueError("--scale does not apply to built-in shapes (they are in metres)")
    from .. import shapes
    options = {}
    if target is not None:
        if not target > 0:
            raise ValueError(f"--target-edge must be positive, got {args.target_edge}")
        options["resolution"] = int(round(2 * math.pi * _BUILTIN_RADIUS[name] / target))
    mesh, field = getattr(shapes, name)(**options)
    return mesh, field if thickness is None else thickness


def run(args) -> int:
    from ..model import Model
    from ..stiffness_map import StiffnessMap

    clock = time.perf_counter()
    mesh, thickness = _mesh_and_thickness(args)
    model = Model(mesh, material=args.material, thickness=thickness, E=args.E, nu=args.nu,
                  fixture=args.fixture, pinch=args.pinch, progress=not args.quiet,
                  surface=args.surface)
    model_seconds = time.perf_counter() - clock
    smap = StiffnessMap.compute(model, force=parse_quantity(args.force, "force"),
                                progress=not args.quiet, method=args.method)
    map_seconds = time.perf_counter() - clock - model_seconds
    smap.save(args.output)
    if args.ply:
        smap.to_ply(args.ply)
    summary = smap.summary()
    s = summary["stiffness"]
    print(f"{args.output}: {summary['vertices']} vertices ({summary['paired']} paired, "
          f"{summary['single']} single, {summary['clamped']} clamped), F = {summary['force']:g} N, "
          f"stiffness {s.get('min', math.nan):.4g} / {s.get('median', math.nan):.4g} / "
          f"{s.get('max', math.nan):.4g} N/m (min / median / max); model {model_seconds:.2f} s, "
          f"map {map_seconds:.2f} s")
    info = model.info
    if info["surface"] == "midsurface":
        print(f"surface: mid-surface of a solid wall ({100 * info['wall_share']:.0f} % of the surface, "
              f"median {1e3 * info['wall_median']:.2g} mm); {info['inner_vertices']} inner-face and lip "
              f"vertices are never contacts")
    if args.json:
        document = dict(summary, mesh=args.mesh, output=args.output, ply=args.ply,
                        model=model.info, provenance=smap.provenance,
                        seconds={"model": model_seconds, "map": map_seconds})
        with open(args.json, "w", encoding="utf-8") as out:
            json.dump(_finite(document), out, indent=2)
            out.write("\n")
    return 0
