"""``thinwall scores MAP.twmap``: the paper's per-vertex score maps of a stiffness map, as a
summary (text or --json), a Fig. 1-style picture (--png) and a coloured PLY (--ply)."""
from __future__ import annotations


import numpy as np

from .._files import json_text
from ..units import parse_quantity

SCORE_FLAGS = {  # option keyword: (flag, unit kind, help)
    "w_d": ("--w-d", "number", "deformation weight (default 5)"),
    "w_n": ("--w-n", "number", "contact weight (default 1)"),
    "w_c": ("--w-c", "number", "curvature weight per 1/curvature-unit (default 5)"),
    "w_h": ("--w-h", "number", "height-bias weight (default 0.5)"),
    "delta_max": ("--delta-max", "length", "acceptable deformation at the grasp force (default 5mm)"),
    "radius": ("--radius", "length", "neighbourhood radius d (default 1cm)"),
    "curvature_unit": ("--curvature-unit", "length", "length unit of the curvature fit (default 1mm)"),
}


def add_score_arguments(parser) -> None:
    """The score options shared by ``scores`` and ``rank``: --force and every weight."""
    parser.add_argument("--force", default="10N", help="grasp force F_G (default 10N)")
    for name, (flag, _kind, text) in SCORE_FLAGS.items():
        parser.add_argument(flag, dest=name, metavar="VALUE", help=text)
    parser.add_argument("--up", nargs=3, type=float, metavar=("X", "Y", "Z"),
                        help="up axis of the height bias (default 0 0 1)")
    parser.add_argument("--neighbourhood", choices=("patch", "ball"),
                        help="N_d(x): connected patch within d (default) or the whole ball")


def score_keywords(args) -> dict:
    """Keyword arguments of thinwall.score_maps / rank_point_contacts from parsed arguments."""
    keywords = {"force": parse_quantity(args.force, "force")}
    for name, (_flag, kind, _text) in SCORE_FLAGS.items():
        value = getattr(args, name)
        if value is not None:
            keywords[name] = parse_quantity(value, kind)
    if args.up is not None:
        keywords["up"] = args.up
    if args.neighbourhood is not None:
        keywords["neighbourhood"] = args.neighbourhood
    return keywords


SUMMARY = "per-vertex grasp score maps S_d S_n S_c S_h S_G of a stiffness map"
DESCRIPTION = ("Compute the paper's score maps of a .twmap stiffness map and summarise "
               "them; optionally draw the Fig. 1-style picture and write a coloured PLY.")
MAP_FILE = True  # the first argument is a .twmap stiffness map


def add_arguments(parser) -> None:
    """The arguments of ``thinwall scores``."""
    add_score_arguments(parser)
    parser.add_argument("--png", metavar="FIG.png", help="write the three-panel figure")
    parser.add_argument("--ply", metavar="SCORES.ply",
                        help="write the mesh coloured by S_G with every map as a vertex property")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead")


def statistics(values) -> dict:
    """min / mean / max of a map (finite values only)."""
    finite = np.asarray(values)[np.isfinite(values)]
    if finite.size == 0:
        return {"min": None, "mean": None, "max": None}
    return {"min": float(finite.min()), "mean": float(finite.mean()), "max": float(finite.max())}


def write_scores_ply(path, smap, maps) -> None:
    """The map's mesh coloured by S_G, with stiffness and every score as vertex properties."""
    from ..ply import colours_for, write_ply
    from ..plot import SCORE_CMAP
    properties = {"stiffness": np.asarray(smap.stiffness), **maps}
    write_ply(path, smap.mesh.vertices, smap.mesh.faces,
              colours_for(maps["S_G"], SCORE_CMAP, vmin=0.0, vmax=1.0), properties)


def run(args) -> int:
    from .. import StiffnessMap, score_maps
    smap = StiffnessMap.load(args.map)
    keywords = score_keywords(args)
    maps = score_maps(smap, **keywords)
    if args.png:
        from ..plot import score_figure
        score_figure(smap, maps, path=args.png, title=args.map, up=keywords.get("up", (0, 0, 1)))
    if args.ply:
        write_scores_ply(args.ply, smap, maps)
    summary = {"map": args.map, "vertices": len(smap.stiffness), "options": keywords,
               "stiffness": statistics(smap.stiffness),
               "scores": {name: statistics(values) for name, values in maps.items()},
               "png": args.png, "ply": args.ply}
    if args.json:
        print(json_text(summary, indent=2))
        return 0
    print(f"{args.map}: {summary['vertices']} vertices, grasp force {keywords['force']:g} N")
    s = summary["stiffness"]
    if s["min"] is not None:
        print(f"  stiffness  {s['min']:10.4g} .. {s['max']:10.4g} N/m")
    for name, st in summary["scores"].items():
        print(f"  {name:<4} min {st['min']:.3f}  mean {st['mean']:.3f}  max {st['max']:.3f}")
    for kind in ("png", "ply"):
        if summary[kind]:
            print(f"  wrote {summary[kind]}")
    return 0
