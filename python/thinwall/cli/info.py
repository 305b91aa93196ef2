"""``thinwall info MESH``: counts, extents, watertightness, cleaning report, triangle quality, walls."""
from __future__ import annotations

import json
import math

from ..units import parse_quantity

BUILTIN_PREFIX = "builtin:"
BUILTINS = ("bottle", "cup", "cylinder")


def register(subparsers) -> None:
    """Add the ``info`` subcommand."""
    parser = subparsers.add_parser(
        "info", help="load and clean a mesh, print what cleaning did and the triangle quality",
        description="Load a mesh file (STL, OBJ, PLY, OFF, DAE, GLB/GLTF) or a built-in shape "
                    f"({', '.join(BUILTIN_PREFIX + b for b in BUILTINS)}), clean it and report.")
    parser.add_argument("mesh", metavar="MESH", help="mesh file or builtin:NAME")
    parser.add_argument("--scale", type=float, default=1.0,
                        help="multiply coordinates by this (0.001 for a file in millimetres)")
    parser.add_argument("--target-edge", metavar="LENGTH",
                        help="remesh isotropically to this edge length, e.g. 3mm")
    parser.add_argument("--no-clean", action="store_true", help="skip every cleaning step")
    parser.add_argument("--all-components", action="store_true",
                        help="keep every connected component (default: the largest only)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead")
    parser.set_defaults(run=run)


def load(spec: str, scale: float = 1.0, target_edge=None, **options):
    """The Mesh named by a file path or ``builtin:NAME`` (built-ins come from thinwall.shapes)."""
    from ..mesh import Mesh
    if not spec.startswith(BUILTIN_PREFIX):
        return Mesh.load(spec, scale=scale, target_edge=target_edge, **options)
    name = spec[len(BUILTIN_PREFIX):]
    if name not in BUILTINS:
        raise ValueError(f"unknown built-in shape '{name}' (known: {', '.join(BUILTINS)})")
    if scale != 1.0:
        raise ValueError("--scale does not apply to built-in shapes (they are in metres)")
    try:
        from .. import shapes
    except ImportError as exc:
        raise ValueError(f"built-in shapes are not available: {exc}") from exc
    mesh, _thickness = getattr(shapes, name)()
    return mesh.remesh(target_edge) if target_edge is not None else mesh


def _finite(value):
    """JSON has no infinity: non-finite numbers become null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def summary(spec: str, mesh) -> dict:
    """Everything ``info`` prints, as plain data."""
    report = mesh.report
    return {"mesh": spec, "vertices": mesh.vertex_count, "faces": mesh.face_count,
            "extent": list(report["extent"]), "watertight": report["watertight"],
            "hash": mesh.hash, "report": report}


def _quality_line(q: dict) -> str:
    return (f"min angle {q['min_angle_deg']:.1f} deg, mean min angle {q['mean_min_angle_deg']:.1f} "
            f"deg, {100 * q['fraction_above_20deg']:.1f} % of triangles >= 20 deg, aspect ratio "
            f"max {q['max_aspect_ratio']:.3g} mean {q['mean_aspect_ratio']:.3g}, "
            f"mean edge {1000 * q['mean_edge']:.3g} mm")


def format_text(info: dict) -> str:
    """The human-readable report of ``info``."""
    r = info["report"]
    x, y, z = info["extent"]
    lines = [
        f"mesh        {info['mesh']}",
        f"size        {info['vertices']} vertices, {info['faces']} faces",
        f"extent      {1000 * x:.4g} x {1000 * y:.4g} x {1000 * z:.4g} mm",
        "watertight  " + ("yes" if r["watertight"] else "no") +
        f" ({r['boundary_edges']} boundary edges in {r['boundary_loops']} loops, "
        f"{r['nonmanifold_edges']} non-manifold edges, {r['nonmanifold_vertices']} "
        "non-manifold vertices)",
        f"input       {r['input_vertices']} vertices, {r['input_faces']} faces",
        f"cleaning    welded {r['welded_vertices']} vertices, removed "
        f"{r['degenerate_faces_removed']} degenerate and {r['duplicate_faces_removed']} duplicate "
        f"faces, flipped {r['faces_flipped']} faces",
        f"components  {r['components']} found, {r['components_removed']} removed "
        f"({r['faces_in_removed_components']} faces)",
        "quality     " + _quality_line(r["quality_before"]),
    ]
    if r["remeshed"]:
        lines.append(f"remeshed    to {1000 * r['target_edge']:.3g} mm: " +
                     _quality_line(r["quality_after"]))
    lines.append(f"walls       {r['walls']}")
    lines.append(f"hash        {info['hash']}")
    return "\n".join(lines)


def run(args) -> int:
    """Load, clean (and remesh) the mesh, print the report; 0 on success."""
    options = {"clean": not args.no_clean, "keep_largest_component": not args.all_components}
    target = parse_quantity(args.target_edge, "length") if args.target_edge else None
    if args.mesh.startswith(BUILTIN_PREFIX):
        mesh = load(args.mesh, args.scale, target)
    else:
        mesh = load(args.mesh, args.scale, target, **options)
    info = summary(args.mesh, mesh)
    print(json.dumps(_finite(info), indent=2) if args.json else format_text(info))
    return 0
