"""``thinwall stiffness MESH -o out.twmap``: the shell model of a mesh and its stiffness map."""
from __future__ import annotations

import math
import time

from ..units import parse_quantity
from .._files import write_json
from ._common import BUILTIN_PREFIX, BUILTINS, mesh_and_thickness


SUMMARY = "shell model of a mesh and its stiffness map (.twmap, PLY, JSON)"
DESCRIPTION = ("Assemble the thin-shell model of MESH (a file, or "
               f"{', '.join(BUILTIN_PREFIX + b for b in BUILTINS)} with its own thickness "
               "field), factor it once and compute s(x) = F / |u(x)| for every vertex under "
               "its paired pinch load. Numbers take SI unit suffixes (0.35mm, 2.7GPa, 10N).")


def add_arguments(parser) -> None:
    """The arguments of ``thinwall stiffness``."""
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
    parser.add_argument("--max-pinch-width", default="150mm", metavar="LENGTH",
                        help="widest pinch paired (default 150mm; 'inf' for no limit): a partner "
                             "farther away is replaced by the horizontal one, else none")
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


def _max_pinch_width(text: str) -> float:
    """--max-pinch-width in metres: a length with its unit, or inf."""
    if text.strip().lower() in ("inf", "infinity", "none"):
        return math.inf
    width = parse_quantity(text, "length")
    if not width > 0:
        raise ValueError(f"--max-pinch-width must be positive, got {text}")
    return width


def run(args) -> int:
    from ..model import Model
    from ..stiffness_map import StiffnessMap

    clock = time.perf_counter()
    mesh, thickness = mesh_and_thickness(
        args.mesh, args.scale, parse_quantity(args.target_edge, "length") if args.target_edge else None,
        parse_quantity(args.thickness, "length") if args.thickness else None)
    model = Model(mesh, material=args.material, thickness=thickness, E=args.E, nu=args.nu,
                  fixture=args.fixture, pinch=args.pinch, progress=not args.quiet,
                  max_pinch_width=_max_pinch_width(args.max_pinch_width), surface=args.surface)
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
        write_json(args.json, document, indent=2)
    return 0
