"""Times mesh to stiffness map on thinwall.shapes.bottle_with_vertices meshes (default about 2k,
12k and 50k vertices) in units (issue 9): one unit is one CHOLMOD analyse + factor of the same
mesh's stiffness without the pinch pairs (tw_model_time_reference), timed in the same process,
under the same BLAS, right after the map. Run from the checkout:

    .venv/bin/python bench/stiffness_map.py [--sizes 2000 12000 50000] [--repeat N]

Per size (each in a fresh subprocess, so its peak RSS, VmHWM, is its own; read after the map,
before the unit and the reference path run): the phases (antipodes + assembly + analysis +
factorization = model, then the selected-inversion map), nnz(L), the flops of the factorization
and of the selected inversion, the unit, mesh to map (model + map) in units, and the blocked
solves of the reference path (32 right-hand sides per block, both cores), run in full when they
fit in --reference-budget seconds, else cancelled after it and extrapolated from the fraction of
blocks done ("~"). The header names the BLAS kernel, its threads, a one-second dgemm GFLOP/s and
the load average. --repeat N prints the run with the median units (reference path in the first
run only) and the spread.
"""
from __future__ import annotations

import argparse
import json
import os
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


def blocked_solves(model, smap, budget: float) -> dict:
    """The reference path, cancelled after budget seconds and extrapolated (blocked_sampled)."""
    from thinwall import CancelledError
    from thinwall.stiffness_map import StiffnessMap
    done = {"fraction": 0.0}
    start = time.perf_counter()

    def stop_after_budget(fraction, stage):
        if stage.endswith("blocked solves"):
            done["fraction"] = fraction / 0.95  # the solves fill [0, 0.95] of the progress
        return time.perf_counter() - start > budget and done["fraction"] > 0

    try:
        reference = StiffnessMap.compute(model, method="blocked_solves", block_size=32,
                                         progress=stop_after_budget)
    except CancelledError:
        return {"blocked": (time.perf_counter() - start) / done["fraction"], "blocked_sampled": True,
                "blocked_fraction_timed": done["fraction"], "agreement": None}
    free = smap.flags != 4
    worst = float(abs(reference.stiffness[free] - smap.stiffness[free]).max() /
                  abs(reference.stiffness[free]).max())
    return {"blocked": time.perf_counter() - start, "blocked_sampled": False, "blocked_fraction_timed": 1.0,
            "agreement": worst}


def measure(vertices: int, budget: float, max_pinch_width: float) -> dict:
    """One size: model phases, the map, peak RSS, the unit, then the (sampled) reference path."""
    from thinwall import shapes
    from thinwall.model import Model
    from thinwall.stiffness_map import StiffnessMap

    mesh, thickness = shapes.bottle_with_vertices(vertices)
    start = time.perf_counter()
    model = Model(mesh, material="pet", thickness=thickness, max_pinch_width=max_pinch_width)
    model_seconds = time.perf_counter() - start
    start = time.perf_counter()
    smap = StiffnessMap.compute(model, method="selected_inversion")
    map_seconds = time.perf_counter() - start
    rss = peak_rss_bytes()
    unit = model.time_reference()
    info = model.info
    measured = {"vertices": mesh.vertex_count, "dofs": info["dofs"], "paired": info["paired_vertices"],
                "model_seconds": model_seconds, "assembly": info["assembly_seconds"],
                "symbolic": info["symbolic_seconds"], "numeric": info["numeric_seconds"], "map": map_seconds,
                "nnz_factor": info["nnz_factor"], "factor_flops": info["factor_flops"],
                "inversion_flops": info["inversion_flops"], "peak_rss": rss,
                "unit": unit["analyse_seconds"] + unit["factor_seconds"], "unit_flops": unit["flops"],
                "unit_nnz": unit["nnz_factor"]}
    measured["units"] = (model_seconds + map_seconds) / measured["unit"]
    return {**measured, **(blocked_solves(model, smap, budget) if budget > 0 else {})}


def system() -> dict:
    """BLAS kernel, threads and one-second dgemm GFLOP/s of the library, and the load average."""
    import thinwall
    return {**thinwall.blas_info(dgemm_seconds=1.0), "load": os.getloadavg()}


def child(args) -> dict:
    """What one fresh process measures: the system first (dgemm while nothing else runs), then the size."""
    return {**measure(args.child, args.reference_budget, args.max_pinch_width), "system": system()}


def print_table(rows, spreads, repeat):
    """The Markdown table of the runs, then the notes on spread and the reference path."""
    print("| vertices | dofs | paired | model s | numeric s | map s | nnz(L) | factor flops | inversion flops "
          "| unit s | mesh to map s | units | peak RSS GiB | blocked solves s | speed-up |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        blocked = f"{'~' if r['blocked_sampled'] else ''}{r['blocked']:.1f}" if "blocked" in r else "-"
        speedup = f"{r['blocked'] / r['map']:.0f}x" if "blocked" in r else "-"
        print(f"| {r['vertices']} | {r['dofs']} | {r['paired']} | {r['model_seconds']:.2f} | {r['numeric']:.2f} | "
              f"{r['map']:.2f} | {r['nnz_factor'] / 1e6:.1f}M | {r['factor_flops']:.2e} | "
              f"{r['inversion_flops']:.2e} | {r['unit']:.2f} | {r['model_seconds'] + r['map']:.2f} | "
              f"{r['units']:.2f} | {r['peak_rss'] / 2**30:.2f} | {blocked} | {speedup} |")
    for r in rows:
        s = r["system"]
        print(f"{r['vertices']} vertices: unit = CHOLMOD analyse+factor of the pair-free matrix, {r['unit']:.2f} s "
              f"({r['unit_flops']:.2e} flops, nnz(L) {r['unit_nnz'] / 1e6:.1f}M); assembly {r['assembly']:.2f} s, "
              f"symbolic {r['symbolic']:.2f} s; BLAS {s['core']} ({s['threads']} threads, dgemm "
              f"{s['dgemm_gflops']:.1f} GFLOP/s), load average {s['load'][0]:.1f}.")
    if repeat > 1:
        for r, units in zip(rows, spreads):
            print(f"{r['vertices']} vertices: mesh to map over {len(units)} runs: {units[0]:.2f} / "
                  f"{units[len(units) // 2]:.2f} / {units[-1]:.2f} units (min / median / max).")
    for r in rows:
        if r.get("blocked_sampled"):
            print(f"{r['vertices']} vertices: blocked solves timed on {100 * r['blocked_fraction_timed']:.1f}% "
                  "of the blocks and extrapolated (~).")
        elif "blocked" in r:
            print(f"{r['vertices']} vertices: blocked solves run in full; max relative stiffness difference to "
                  f"selected inversion {r['agreement']:.1e}.")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[2000, 12000, 50000])
    parser.add_argument("--reference-budget", type=float, default=60.0,
                        help="seconds of blocked solves per size before extrapolating (default 60; 0 skips them)")
    parser.add_argument("--max-pinch-width", type=float, default=0.15,
                        help="the model's max_pinch_width in metres (default 0.15; inf for no limit)")
    parser.add_argument("--repeat", type=int, default=1,
                        help="runs per size; the median one is printed, with the spread (default 1)")
    parser.add_argument("--child", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(child(args)))
        return 0
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    rows, spreads = [], []
    for n in args.sizes:
        runs = []
        for k in range(args.repeat):
            budget = args.reference_budget if k == 0 else 0.0
            out = subprocess.run([sys.executable, __file__, "--child", str(n), "--reference-budget", str(budget),
                                  "--max-pinch-width", str(args.max_pinch_width)],
                                 check=True, capture_output=True, text=True)
            runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
        median = sorted(runs, key=lambda r: r["units"])[len(runs) // 2]
        reference = {key: runs[0][key] for key in runs[0] if key.startswith(("blocked", "agreement"))}
        rows.append({**median, **reference})
        spreads.append(sorted(r["units"] for r in runs))
        print(f"measured {rows[-1]['vertices']} vertices", file=sys.stderr, flush=True)
    print_table(rows, spreads, args.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())
