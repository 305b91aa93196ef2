"""How much a pinch's partner moves the pinched point (issue 9): for every paired vertex x of a
thinwall.shapes.bottle_with_vertices bottle with partner y, the ratio |C_xy| / C_xx of the
coupling matrix (inward normal directions, tw_model_coupling), grouped by how much higher one
end is than the other along up. A pair can be left out of the factor's pattern only where
G_xy is negligible for the map; this prints whether it is. Run from the checkout:

    .venv/bin/python bench/pair_coupling.py [--vertices 4000]
"""
from __future__ import annotations

import argparse

import numpy as np

import thinwall
from thinwall import shapes

PAIRED = 1
RISE_BANDS_MM = [(0, 2), (2, 10), (10, 30), (30, 60), (60, 1000)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=4000, help="about this many vertices (default 4000)")
    args = parser.parse_args()
    mesh, thickness = shapes.bottle_with_vertices(args.vertices)
    model = thinwall.Model(mesh, thickness=thickness)
    smap = model.stiffness_map()
    x = np.flatnonzero((smap.flags & PAIRED) != 0)
    y = smap.antipode[x]
    ids, index = np.unique(np.concatenate([x, y]), return_inverse=True)
    coupling = model.coupling(ids)
    ix, iy = index[: len(x)], index[len(x):]
    ratio = np.abs(coupling[ix, iy]) / coupling[ix, ix]
    heights = np.asarray(mesh.vertices)[:, 2]  # the bottle stands on z
    rise_mm = np.abs(heights[x] - heights[y]) * 1e3
    print(f"{len(np.asarray(mesh.vertices))} vertices, {len(x)} paired")
    print("| rise of the pair, mm | pairs | median |C_xy|/C_xx | smallest | largest |")
    print("|---|---:|---:|---:|---:|")
    for low, high in RISE_BANDS_MM:
        band = (rise_mm >= low) & (rise_mm < high)
        if band.any():
            print(f"| {low}-{high} | {band.sum()} | {np.median(ratio[band]):.3f} | {ratio[band].min():.3f} | "
                  f"{ratio[band].max():.3f} |")


if __name__ == "__main__":
    main()
