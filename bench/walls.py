"""Times the wall analysis and the mid-surface (issue 15; target: under 2 s together on 2 cores)
on a raw 16k-face YCB scan, as a ratio to the mesh's load + clean time measured in the same run
(timings on a shared machine are noisy: the ratio is what counts). Prints a markdown table; run
from the checkout:

    .venv/bin/python bench/walls.py [--mesh PATH] [--repeat 3]

Default mesh: ../shared/assets/objects/ycb_065-d_cups/nontextured.stl (THINWALL_ASSETS overrides
the assets folder). The mid-surface is remeshed at 3 mm, as the tests load the scans.
"""
from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import thinwall

ASSETS = Path(os.environ.get("THINWALL_ASSETS", Path(__file__).resolve().parents[1].parent / "shared" / "assets"))


def best_of(repeat, function):
    """Median wall-clock seconds of repeat calls and the last result."""
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", default=str(ASSETS / "objects" / "ycb_065-d_cups" / "nontextured.stl"))
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    if not Path(args.mesh).is_file():
        print(f"{args.mesh} is absent (set THINWALL_ASSETS or --mesh)")
        return 1
    load, mesh = best_of(args.repeat, lambda: thinwall.Mesh.load(args.mesh))
    walls, result = best_of(args.repeat, lambda: mesh.walls(max_wall=0.006))
    mid, midsurface = best_of(args.repeat, lambda: mesh.midsurface(target_edge=0.003))
    total = mid  # the mid-surface call runs the wall analysis itself
    print(f"mesh: {args.mesh} ({mesh.face_count} faces, {mesh.vertex_count} vertices); "
          f"{result.summary}; mid-surface {midsurface.mesh.vertex_count} vertices; "
          f"median of {args.repeat} runs")
    print("\n| step | seconds | / load + clean |\n|---|---|---|")
    for name, seconds in (("load + clean (reference)", load), ("wall analysis", walls),
                          ("walls + mid-surface (one call: analysis, layer, 3 mm remesh, maps)", mid)):
        print(f"| {name} | {seconds:.3f} | {seconds / load:.2f} |")
    print(f"\ntarget: walls + mid-surface under 2 s: {'met' if total < 2 else 'NOT met'} ({total:.2f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
