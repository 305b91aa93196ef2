"""Cost of one nonlinear pinch curve (tw_model_pinch_curve, 20 steps to 10 N at mid-body) on the
~12k-vertex thinwall.shapes.bottle, in units of the model's own factorization (the numeric
Cholesky of build_model, timed in the same run; issue 14 target: at most 30). Run from the checkout:

    THINWALL_LIBRARY=build/lib/libthinwall.so .venv/bin/python bench/pinch_curve.py [--vertices 12000]
"""
from __future__ import annotations

import argparse
import time

import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=12000)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--force", type=float, default=10.0)
    args = parser.parse_args()
    from thinwall import shapes
    from thinwall.model import Model

    mesh, thickness = shapes.bottle_with_vertices(args.vertices)
    model = Model(mesh, material="pet", thickness=thickness)
    info = model.info
    v = np.asarray(model.mesh.vertices)
    n = np.asarray(model.mesh.normals)
    wall = np.where(np.abs(n[:, 2]) < 0.2)[0]
    x = int(wall[np.argmin(np.abs(v[wall, 2] - 0.07))])
    start = time.perf_counter()
    curve = model.pinch_curve(x, force_max=args.force, steps=args.steps)
    seconds = time.perf_counter() - start
    unit = info["numeric_seconds"]
    print(f"bottle {info['vertices']} vertices, {info['dofs']} dofs; model factorization "
          f"{unit:.3f} s (assembly {info['assembly_seconds']:.3f} s)")
    print(f"pinch curve at vertex {x}: {len(curve.force)} points to {curve.force[-1]:.3g} N, "
          f"{curve.factorizations} LDL^T factorizations, {curve.cutbacks} cut-backs, "
          f"{seconds:.2f} s = {seconds / unit:.1f} model factorizations (target <= 30)")
    print(f"  critical: {curve.critical} at {curve.critical_force} N; half tangent at "
          f"{curve.half_stiffness_force} N")


if __name__ == "__main__":
    main()
