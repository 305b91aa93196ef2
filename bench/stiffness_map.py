"""Times the stiffness map on thinwall.shapes.bottle meshes of about 2k, 12k and 50k vertices
(issue 3 targets on the 2-core machine: 50k map < 20 s with peak RSS < 6 GiB, 12k map < 3 s,
selected inversion >= 30x faster than blocked solves at 50k). Run from the checkout:

    THINWALL_LIBRARY=build/lib/libthinwall.so .venv/bin/python bench/stiffness_map.py [--sizes 2000 12000 50000]

Each size runs in a fresh subprocess, so its peak RSS (VmHWM) is its own; the peak is read
after the selected-inversion map, before the reference path runs. The reference (blocked
multi-RHS solves, 32 right-hand sides per block, both cores) runs in full when it fits in
--reference-budget seconds; otherwise it is cancelled through the progress callback after the
budget and its total time is extrapolated from the fraction of blocks done (marked "~").
--repeat N runs each size N times (each in a fresh process, the reference path in the first
only) and prints the run with the median model+map time, with the spread of all N: the shared
host moves the 50k time by about a second from run to run.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time


def peak_rss_bytes() -> int:
    """VmHWM of this process (peak resident set) in bytes."""
    with open("/proc/self/status", encoding="ascii") as status:
        for line in status:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    raise RuntimeError("no VmHWM in /proc/self/status")


def measure(vertices: int, budget: float) -> dict:
    """One size: model stages, the map, peak RSS, then the (possibly sampled) reference path."""
    from thinwall import CancelledError, shapes
    from thinwall.model import Model
    from thinwall.stiffness_map import StiffnessMap

    mesh, thickness = shapes.bottle_with_vertices(vertices)
    start = time.perf_counter()
    model = Model(mesh, material="pet", thickness=thickness)
    model_seconds = time.perf_counter() - start
    start = time.perf_counter()
    smap = StiffnessMap.compute(model, method="selected_inversion")
    map_seconds = time.perf_counter() - start
    rss = peak_rss_bytes()
    info = model.info

    measured = {"vertices": mesh.vertex_count, "dofs": info["dofs"], "model_seconds": model_seconds,
                "assembly": info["assembly_seconds"], "symbolic": info["symbolic_seconds"],
                "numeric": info["numeric_seconds"], "map": map_seconds, "nnz_factor": info["nnz_factor"],
                "peak_rss": rss}
    if budget <= 0:
        return measured
    done = {"fraction": 0.0}
    start = time.perf_counter()

    def stop_after_budget(fraction, stage):
        if stage.endswith("blocked solves"):
            done["fraction"] = fraction / 0.95  # the solves fill [0, 0.95] of the progress
        return time.perf_counter() - start > budget and done["fraction"] > 0

    try:
        reference = StiffnessMap.compute(model, method="blocked_solves", block_size=32,
                                         progress=stop_after_budget)
        blocked_seconds, sampled = time.perf_counter() - start, False
        free = smap.flags != 4
        worst = float(abs(reference.stiffness[free] - smap.stiffness[free]).max() /
                      abs(reference.stiffness[free]).max())
    except CancelledError:
        blocked_seconds, sampled = (time.perf_counter() - start) / done["fraction"], True
        worst = None
    return {**measured, "blocked": blocked_seconds, "blocked_sampled": sampled,
            "blocked_fraction_timed": done["fraction"] if sampled else 1.0, "agreement": worst}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[2000, 12000, 50000])
    parser.add_argument("--reference-budget", type=float, default=60.0,
                        help="seconds of blocked solves per size before extrapolating (default 60)")
    parser.add_argument("--repeat", type=int, default=1,
                        help="runs per size; the median one is printed, with the spread (default 1)")
    parser.add_argument("--child", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(measure(args.child, args.reference_budget)))
        return 0

    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    rows, spreads = [], []
    for n in args.sizes:
        runs = []
        for k in range(args.repeat):
            budget = args.reference_budget if k == 0 else 0.0
            out = subprocess.run([sys.executable, __file__, "--child", str(n), "--reference-budget",
                                  str(budget)], check=True, capture_output=True, text=True)
            runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
        totals = sorted(r["model_seconds"] + r["map"] for r in runs)
        median = sorted(runs, key=lambda r: r["model_seconds"] + r["map"])[len(runs) // 2]
        reference = {key: runs[0][key] for key in runs[0] if key.startswith(("blocked", "agreement"))}
        rows.append({**median, **reference})
        spreads.append(totals)
        print(f"measured {rows[-1]['vertices']} vertices", file=sys.stderr, flush=True)

    print("| vertices | dofs | assembly s | symbolic s | numeric s | map s | model+map s | nnz(L) "
          "| peak RSS GiB | blocked solves s | speed-up |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        blocked = f"{'~' if r['blocked_sampled'] else ''}{r['blocked']:.1f}"
        print(f"| {r['vertices']} | {r['dofs']} | {r['assembly']:.2f} | {r['symbolic']:.2f} | "
              f"{r['numeric']:.2f} | {r['map']:.2f} | {r['model_seconds'] + r['map']:.2f} | "
              f"{r['nnz_factor'] / 1e6:.1f}M | {r['peak_rss'] / 2**30:.2f} | {blocked} | "
              f"{r['blocked'] / r['map']:.0f}x |")
    if args.repeat > 1:
        for r, totals in zip(rows, spreads):
            print(f"{r['vertices']} vertices: model+map over {len(totals)} runs: min {totals[0]:.2f} s, "
                  f"median {totals[len(totals) // 2]:.2f} s, max {totals[-1]:.2f} s.")
    for r in rows:
        if r["blocked_sampled"]:
            print(f"{r['vertices']} vertices: blocked solves timed on "
                  f"{100 * r['blocked_fraction_timed']:.1f}% of the blocks and extrapolated (~).")
        else:
            print(f"{r['vertices']} vertices: blocked solves run in full; max relative stiffness "
                  f"difference to selected inversion {r['agreement']:.1e}.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
