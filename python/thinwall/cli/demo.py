"""``thinwall demo``: the whole chain on the built-in bottle (PET, 0.35 mm wall, 1.5 mm cap
region): stiffness map, score maps, the best two-contact grasps as a table, and the paper's
Fig. 1-style picture written to a file it names."""
from __future__ import annotations

import time
from pathlib import Path


SUMMARY = "stiffness map, scores and best grasps of the built-in bottle, with a figure"
DESCRIPTION = ("Run the whole chain on thinwall.shapes.bottle (PET, wall 0.35 mm, cap "
               "region 1.5 mm) and write the Fig. 1-style figure.")


def add_arguments(parser) -> None:
    """The arguments of ``thinwall demo``."""
    parser.add_argument("--resolution", type=int, default=64,
                        help="segments around the body (64: about 4k vertices)")
    parser.add_argument("--top", type=int, default=10, help="grasps printed (default 10)")
    parser.add_argument("--force", default="20N",
                        help="grasp force F_G (default 20N, the paper's bottle experiment: at "
                             "10N this PET body deflects ~2.4 mm, under delta_max = 5 mm)")
    parser.add_argument("--png", default="out/demo_bottle.png", help="figure path")


def run(args) -> int:
    from .. import Model, rank_point_contacts, score_maps, shapes
    from ..plot import score_figure
    from ..units import parse_quantity

    force = parse_quantity(args.force, "force")
    clock = time.perf_counter()

    def step(text):
        print(f"[{time.perf_counter() - clock:6.2f} s] {text}", flush=True)

    mesh, thickness = shapes.bottle(resolution=args.resolution, wall=3.5e-4, cap_thickness=1.5e-3)
    step(f"bottle: {mesh.vertex_count} vertices, wall 0.35 mm, cap region 1.5 mm, PET")
    model = Model(mesh, material="pet", thickness=thickness)
    step("shell model assembled and factored")
    smap = model.stiffness_map(force=10.0)
    stiffness = smap.stiffness
    step(f"stiffness map: {stiffness.min():.3g} .. {stiffness[stiffness < float('inf')].max():.3g} N/m")
    maps = score_maps(smap, force=force)
    step(f"score maps at F_G = {force:g} N: mean S_G {maps['S_G'].mean():.3f}, "
         f"max {maps['S_G'].max():.3f}")
    grasps = rank_point_contacts(smap, force=force, top=args.top)
    step(f"ranked {grasps.provenance.get('candidates')} point-contact pairs; best {len(grasps)}:")
    print(grasps.table())
    Path(args.png).parent.mkdir(parents=True, exist_ok=True)
    score_figure(smap, maps, grasps, path=args.png,
                 title=f"PET bottle, wall 0.35 mm, cap region 1.5 mm; $F_G$ = {force:g} N")
    step(f"figure written to {args.png}")
    run_grippers(args, smap, maps, force, step)
    return 0


def run_grippers(args, smap, maps, force, step) -> None:
    """The same map ranked with the shipped grippers: two_tip with its figure, then
    the best poses of parallel_pad (flat 20 x 20 mm pads)."""
    from ..gripper import Gripper
    from ..planner import plan
    from ..gripper_plot import gripper_figure
    grippers = Path(__file__).resolve().parents[3] / "grippers"
    if not (grippers / "two_tip" / "two_tip.urdf").is_file():
        step(f"{grippers} not found (not a source checkout): gripper ranking skipped")
        return

    def plan_with(name):
        gripper = Gripper.from_urdf(grippers / name / f"{name}.urdf")
        grasps = plan(smap, gripper, force=force, top=args.top)
        step(f"grippers/{name} ({grasps.provenance['contact_model']['name']}): "
             f"{grasps.provenance['poses_checked']} poses checked, best {len(grasps)}:")
        print(grasps.table())
        return gripper, grasps

    two_tip, tips = plan_with("two_tip")
    png = Path(args.png).with_name(Path(args.png).stem + "_two_tip.png")
    gripper_figure(smap, maps, tips, two_tip, path=png,
                   title=f"two_tip gripper at its best grasp; $F_G$ = {force:g} N")
    step(f"figure written to {png}")
    plan_with("parallel_pad")
    step("scanned containers (YCB cups, bowl, mug) are solid-walled: they are modelled on the "
         "mid-surface of their wall, with pinches across the object; docs/figures/ycb_065-d_cups.png "
         "and docs/figures/ycb_024_bowl.png show them (docs/model.md, 'Surface models')")
