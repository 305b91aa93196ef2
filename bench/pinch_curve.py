"""Cost of one nonlinear pinch curve (tw_model_pinch_curve, 20 steps to 10 N at mid-body) and of
the top-10 nonlinear force window (rank_point_contacts with the model) on the ~12k-vertex
thinwall.shapes.bottle, in units of the model's own factorization: wall time divided by the
numeric Cholesky of build_model, timed in the same run (the median of three builds, before and
after the curve, as the shared machine's load varies; all three and the load average are
printed). Issue 14 target for the curve: at most 30. The flops of the tangent's pattern (the
stiffness's without the model's pinch pairs) are printed beside the model's. Run from the checkout:

    THINWALL_LIBRARY=build/lib/libthinwall.so .venv/bin/python bench/pinch_curve.py [--vertices 12000] [--no-window]
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=12000)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--force", type=float, default=10.0)
    parser.add_argument("--top", type=int, default=10, help="grasps of the nonlinear window")
    parser.add_argument("--no-window", action="store_true", help="time the single curve only")
    args = parser.parse_args()
    import thinwall
    from thinwall import shapes
    from thinwall.model import Model

    mesh, thickness = shapes.bottle_with_vertices(args.vertices)
    model = Model(mesh, material="pet", thickness=thickness)
    info = model.info
    units = [info["numeric_seconds"]]
    v = np.asarray(model.mesh.vertices)
    n = np.asarray(model.mesh.normals)
    wall = np.where(np.abs(n[:, 2]) < 0.2)[0]
    x = int(wall[np.argmin(np.abs(v[wall, 2] - 0.07))])
    start = time.perf_counter()
    curve = model.pinch_curve(x, force_max=args.force, steps=args.steps)
    seconds = time.perf_counter() - start
    for _ in range(2):  # the same factorization again (the analysis is reused), after the curve
        units.append(Model(mesh, material="pet", thickness=thickness).info["numeric_seconds"])
    unit = float(np.median(units))
    # The tangent has the stiffness's pattern without the model's pinch pairs: its flops
    # (CHOLMOD's count from tw_model_time_reference) against the model's.
    plain = model.time_reference()
    print(f"bottle {info['vertices']} vertices, {info['dofs']} dofs; model factorization {unit:.3f} s "
          f"(median of {', '.join(f'{u:.3f}' for u in units)} s; {info['factor_flops']:.3g} flops; assembly "
          f"{info['assembly_seconds']:.3f} s); the tangent's pattern (no pinch pairs) {plain['flops']:.3g} "
          f"flops; load average {os.getloadavg()[0]:.2f}")
    print(f"pinch curve at vertex {x}: {len(curve.force)} points to {curve.force[-1]:.3g} N, "
          f"{curve.factorizations} factorizations of the tangent, {curve.cutbacks} cut-backs, "
          f"{seconds:.2f} s = {seconds / unit:.1f} model factorizations (target <= 30)")
    print(f"  critical: {curve.critical} at {curve.critical_force} N; half tangent at "
          f"{curve.half_stiffness_force} N")
    if args.no_window:
        return
    smap = thinwall.StiffnessMap.compute(model, force=args.force)
    linear_start = time.perf_counter()
    thinwall.rank_point_contacts(smap, force=args.force, top=args.top)
    linear = time.perf_counter() - linear_start
    start = time.perf_counter()
    grasps = thinwall.rank_point_contacts(smap, force=args.force, top=args.top, model=model,
                                          nonlinear_top=args.top)
    window = time.perf_counter() - start - linear
    factorizations = sum(g.curve.factorizations for g in grasps if g.curve is not None)
    print(f"top-{args.top} nonlinear force window: {sum(g.nonlinear for g in grasps)} curves, "
          f"{factorizations} factorizations, {window:.2f} s = {window / unit:.1f} model factorizations "
          f"({window / unit / max(args.top, 1):.1f} per grasp)")


if __name__ == "__main__":
    main()
