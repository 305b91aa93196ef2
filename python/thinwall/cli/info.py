"""``thinwall info MESH``: counts, extents, watertightness, cleaning report, triangle quality, walls;
``thinwall info --system``: the BLAS library, its kernel and threads, and a dgemm speed."""
from __future__ import annotations

from .._files import json_text
from ..units import parse_quantity
from ._common import BUILTIN_PREFIX, BUILTINS, load_mesh


SUMMARY = "load and clean a mesh, print what cleaning did and the triangle quality"
DESCRIPTION = ("Load a mesh file (STL, OBJ, PLY, OFF, DAE, GLB/GLTF) or a built-in shape "
               f"({', '.join(BUILTIN_PREFIX + b for b in BUILTINS)}), clean it and report.")


def add_arguments(parser) -> None:
    """The arguments of ``thinwall info``."""
    parser.add_argument("mesh", metavar="MESH", nargs="?", help="mesh file or builtin:NAME")
    parser.add_argument("--system", action="store_true",
                        help="print the BLAS library, its kernel, threads and a one-second dgemm GFLOP/s")
    parser.add_argument("--scale", type=float, default=1.0,
                        help="multiply coordinates by this (0.001 for a file in millimetres)")
    parser.add_argument("--target-edge", metavar="LENGTH",
                        help="remesh isotropically to this edge length, e.g. 3mm")
    parser.add_argument("--no-clean", action="store_true", help="skip every cleaning step")
    parser.add_argument("--all-components", action="store_true",
                        help="keep every connected component (default: the largest only)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead")
    parser.set_defaults(usage_error=parser.error)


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


def system_summary() -> dict:
    """The BLAS the library runs on, with a one-second dgemm measurement."""
    from ..system import blas_info
    return {"blas": blas_info(dgemm_seconds=1.0)}


def format_system(info: dict) -> str:
    """The human-readable report of ``info --system``."""
    b = info["blas"]
    kernel = b["core"] + (f" (GENERIC: set OPENBLAS_CORETYPE={b['recommended_core']})" if b["generic"] else "")
    return "\n".join([
        f"blas        {b['library']}",
        f"config      {b['config']}",
        f"kernel      {kernel}; the CPU's flags call for {b['recommended_core'] or 'no AVX2 kernel'}",
        f"coretype    OPENBLAS_CORETYPE={b['openblas_coretype'] or '(unset)'}",
        f"threads     {b['threads']}",
        f"dgemm       {b['dgemm_gflops']:.1f} GFLOP/s (n = 1024, one second)",
    ])


def run(args) -> int:
    """Load, clean (and remesh) the mesh, print the report; 0 on success."""
    if args.system:
        system = system_summary()
        print(json_text(system, indent=2) if args.json else format_system(system))
        if args.mesh is None:
            return 0
    elif args.mesh is None:
        args.usage_error("the following arguments are required: MESH (a file or builtin:NAME), or --system")
    options = {"clean": not args.no_clean, "keep_largest_component": not args.all_components}
    target = parse_quantity(args.target_edge, "length") if args.target_edge else None
    if args.mesh.startswith(BUILTIN_PREFIX):
        mesh = load_mesh(args.mesh, args.scale, target)
    else:
        mesh = load_mesh(args.mesh, args.scale, target, **options)
    info = summary(args.mesh, mesh)
    print(json_text(info, indent=2) if args.json else format_text(info))
    return 0
