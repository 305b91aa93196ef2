"""Hand planner benchmark: closed-and-scored hand poses per second on one core, the Barrett hand
on the YCB bleach bottle (remeshed at 6 mm, HDPE 1 mm wall; without ../shared/assets the built-in
bottle), with the parallel-jaw planner (Franka hand) on the same map timed in the same run as the
reference (these figures are noisy on a shared machine: the ratio is what counts).

A hand pose counts once it has been moved in to its first touch, backed off, closed finger by
finger (conservative advancement on distance-field bounds, exact distances with Newton steps near
contact: thinwall's own for box and convex mesh links, FCL for other shapes; closing stops at the first finger that shows the pose fails: the palm or a closed finger
below the ground, too few fingers left to touch), collision- and ground-checked and, when every
finger touches, scored (S_n, S_c, S_h, S_d from the contacts' own compliance blocks); the
shortlist's full-coupling solves (batched forward solves, the compliance Y^T Y) and epsilon (qhull) are inside the timed plan too. Target >= 500
poses/s. With threads=1 the plan runs on the calling thread, so its thread CPU time is printed too: on a
shared machine the wall time mostly measures the other jobs. It then plans again twice (its object set-up
cached), with the default shortlist and with a shortlist of one, and prints the difference (the
shortlist's coupling and epsilon; one run each, so noisy) and epsilon's time per call.

    python bench/hands.py [--approaches 48] [--rolls 6] [--threads 1]
"""
from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

import thinwall
from thinwall.hand import ferrari_canny

ROOT = Path(__file__).resolve().parents[1]
ASSETS = Path(os.environ.get("THINWALL_ASSETS", ROOT.parent / "shared" / "assets"))  # env: a worktree elsewhere


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--object", default=str(ASSETS / "objects/ycb_021_bleach_cleanser/nontextured.stl"))
    parser.add_argument("--hand", default=str(ASSETS / "grippers/barrett_hand/bhand_model.urdf"))
    parser.add_argument("--config", default=str(ROOT / "grippers/barrett_hand/bhand_model.gripper.json"))
    parser.add_argument("--reference", default=str(ASSETS / "grippers/franka_panda_hand/panda_hand.urdf"))
    parser.add_argument("--approaches", type=int, default=48)
    parser.add_argument("--rolls", type=int, default=6)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    if not Path(args.hand).is_file():
        print(f"{args.hand} is absent: the Barrett hand comes with ../shared/assets")
        return 0

    if Path(args.object).is_file():
        mesh = thinwall.Mesh.load(args.object, target_edge=0.006)
    else:
        from thinwall import shapes
        mesh, _ = shapes.bottle(resolution=64)
        args.object = "thinwall.shapes.bottle(resolution=64)"
    model = thinwall.Model(mesh, material="hdpe", thickness=1.0e-3)
    smap = model.stiffness_map(force=10.0)
    hand = thinwall.Hand.from_urdf(args.hand, config=args.config)

    start, cpu = time.perf_counter(), time.thread_time()
    grasps = thinwall.plan(smap, hand, top=10, approaches=args.approaches, rolls=args.rolls,
                           threads=args.threads)
    wall, hand_cpu = time.perf_counter() - start, time.thread_time() - cpu
    p = grasps.provenance
    hand_rate = p["poses"] / wall
    print(f"object    {args.object}: {mesh.face_count} faces, {mesh.vertex_count} vertices")
    print(f"hand      {args.hand} ({hand.name}, {len(hand.fingers)} fingers), {args.threads} thread(s)")
    print(f"poses     {p['poses']} closed ({p['rejected_start']} not free before closing, "
          f"{p['rejected_contacts']} without every finger touching, {p['rejected_ground']} below ground, "
          f"{p['rejected_collision']} colliding), {p['scored']} scored, {p['coupled']} through the coupling")
    print(f"hand plan {wall:.3f} s: {hand_rate:,.0f} closed-and-scored hand poses per second (target >= 500); "
          f"{hand_cpu:.3f} s of this thread's CPU = {p['poses'] / hand_cpu:,.0f} per CPU second")
    if grasps:
        best = grasps[0]
        print(f"best      S_G {best.S_G:.3f}, epsilon {best.epsilon:.4f}, {len(best.contacts)} contacts, "
              f"max |u| {best.deformation * 1e3:.3f} mm")
        # Where the plan's serial tail goes: the plan again (its object set-up now cached) against the
        # same plan with a shortlist of one, and epsilon alone.
        def replan_cpu(**shortlist):
            cpu = time.thread_time()
            thinwall.plan(smap, hand, top=10, approaches=args.approaches, rolls=args.rolls,
                          threads=args.threads, **shortlist)
            return time.thread_time() - cpu
        again_cpu, lean_cpu = replan_cpu(), replan_cpu(shortlist=1)
        vertices, areas = np.asarray(mesh.vertices), np.asarray(mesh.areas)
        centroid = areas @ vertices / areas.sum()
        points, normals = [c["point"] for c in best.contacts], [c["normal"] for c in best.contacts]
        cpu, calls = time.thread_time(), 200
        for _ in range(calls):
            ferrari_canny(points, normals, centre=centroid,
                          torque_scale=float(np.linalg.norm(vertices - centroid, axis=1).max()))
        epsilon_ms = (time.thread_time() - cpu) / calls * 1e3
        print(f"shortlist {p['coupled']} through the coupling and epsilon: {again_cpu - lean_cpu:.3f} s of the "
              f"plan's CPU (set-up cached: {again_cpu:.3f} s; a shortlist of 1: {lean_cpu:.3f} s); "
              f"epsilon {epsilon_ms:.2f} ms per call")

    if Path(args.reference).is_file():
        jaw = thinwall.Gripper.from_urdf(args.reference)
        start, cpu = time.perf_counter(), time.thread_time()
        reference = thinwall.plan(smap, jaw, top=10, threads=args.threads)
        jaw_wall, jaw_cpu = time.perf_counter() - start, time.thread_time() - cpu
        jaw_poses = reference.provenance["poses_checked"]
        jaw_rate, per_cpu = jaw_poses / jaw_wall, (p["poses"] / hand_cpu) / (jaw_poses / jaw_cpu)
        print(f"reference parallel-jaw planner ({jaw.name}) on the same map: {jaw_poses} poses in "
              f"{jaw_wall:.3f} s = {jaw_rate:,.0f} poses per second\nratio     hand / parallel-jaw poses "
              f"per second = {hand_rate / jaw_rate:.4f} (per CPU second {per_cpu:.4f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
