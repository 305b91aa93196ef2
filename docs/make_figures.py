"""Regenerates the score figures of docs/scores.md in docs/figures/ (the paper's Fig. 1 for the
built-in bottle and the two cups, and the cup comparison of Fig. 1 d) and the solid-walled YCB
scans of docs/model.md (cup 065-d and the bowl 024, modelled on their mid-surface, pinches across
the object; skipped when ../shared/assets, or THINWALL_ASSETS, is absent):

    THINWALL_LIBRARY=build/lib/libthinwall.so .venv/bin/python docs/make_figures.py [--ycb-only]
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

import numpy as np

import thinwall
from thinwall import plot, shapes

FIGURES = Path(__file__).resolve().parent / "figures"
RESOLUTION = 96
ASSETS = Path(os.environ.get("THINWALL_ASSETS", Path(__file__).resolve().parents[1].parent / "shared" / "assets"))
# The scans: remeshed at 3 mm, PP with a 0.5 mm physical wall (the scan's is about 1.8 mm), the
# base clamp 2 mm above the lowest mid-surface point (a scanned foot is not flat to 0.1 mm), and
# the widest pinch a gripper opening of 150 mm allows (the bowl is 160 mm across).
YCB = {"ycb_065-d_cups": ("YCB cup 065-d", 0.085), "ycb_024_bowl": ("YCB bowl 024", 0.15)}


def ycb_figures():
    """The Fig. 1-style figures of the solid-walled YCB scans, when the assets are present."""
    for name, (label, max_width) in YCB.items():
        path = ASSETS / "objects" / name / "nontextured.stl"
        if not path.is_file():
            print(f"{path} is absent: {name} skipped")
            continue
        mesh = thinwall.Mesh.load(path, target_edge=0.003)
        model = thinwall.Model(mesh, material="pp", thickness=5e-4, base_tolerance=0.002)
        smap = model.stiffness_map(force=10.0)
        maps = thinwall.score_maps(smap, force=10.0)
        grasps = thinwall.rank_point_contacts(smap, force=10.0, top=20, max_width=max_width)
        info = model.info
        report(name, smap, maps, grasps, 10.0)
        plot.score_figure(smap, maps, grasps, path=FIGURES / f"{name}.png",
                          title=f"{label}: mid-surface model (scan wall {1e3 * info['wall_median']:.1f} mm, "
                                f"PP 0.5 mm), inner face not a contact; $F_G$ = 10 N")


def analyse(mesh, thickness, force):
    """Stiffness map (PET), score maps and the best point-contact grasps at ``force``."""
    smap = thinwall.Model(mesh, material="pet", thickness=thickness).stiffness_map(force=10.0)
    return smap, thinwall.score_maps(smap, force=force), thinwall.rank_point_contacts(
        smap, force=force, top=20)


def report(name, smap, maps, grasps, force):
    s = np.asarray(smap.stiffness)
    print(f"{name}: {len(s)} vertices, s {s.min():.3g} .. {s[np.isfinite(s)].max():.3g} N/m, "
          f"F_G {force:g} N, mean S_G {maps['S_G'].mean():.3f}")
    print(grasps.table(5))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ycb-only", action="store_true", help="only the YCB scan figures")
    args = parser.parse_args()
    FIGURES.mkdir(parents=True, exist_ok=True)
    ycb_figures()
    if args.ycb_only:
        return 0
    # The bottle at the paper's 20 N (its bottle experiment): at 10 N a 0.35 mm PET body deflects
    # about 2.4 mm, under delta_max, and S_d would not tell the body from the shoulder.
    mesh, thickness = shapes.bottle(resolution=RESOLUTION, wall=3.5e-4, cap_thickness=1.5e-3)
    smap, maps, grasps = analyse(mesh, thickness, 20.0)
    report("bottle", smap, maps, grasps, 20.0)
    plot.score_figure(smap, maps, grasps, path=FIGURES / "bottle.png",
                      title="PET bottle, wall 0.35 mm, cap region 1.5 mm; $F_G$ = 20 N")
    cups = {}
    for rim, label in (("band", "with a 1 cm reinforcement band (3x wall)"),
                       ("none", "without reinforcement")):
        mesh, thickness = shapes.cup(rim=rim, resolution=RESOLUTION)
        cups[rim] = analyse(mesh, thickness, 10.0)
        report(f"cup {rim}", *cups[rim], 10.0)
        plot.score_figure(*cups[rim], path=FIGURES / f"cup_{rim}.png",
                          title=f"PET cup {label}, wall 0.35 mm; $F_G$ = 10 N")
    panels = [plot.Panel(np.asarray(s.mesh.vertices), np.asarray(s.mesh.faces), m["S_G"],
                         f"$S_G$, {'with' if rim == 'band' else 'without'} band", "score", list(g))
              for rim, (s, m, g) in cups.items()]
    plot.render(panels, path=FIGURES / "cups_compare.png",
                title="Fig. 1 d: cup with and without reinforcement ring, $F_G$ = 10 N")
    for path in sorted(FIGURES.glob("*.png")):
        print(f"{path.relative_to(FIGURES.parent.parent)}: {path.stat().st_size / 1024:.0f} kB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
