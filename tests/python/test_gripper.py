"""Grippers and the planner (issue 5) with the three real URDFs of ../shared/assets: width ranges
from the pad geometry, pads and axes found without an override file, and `thinwall rank
--gripper` on the bleach bottle and a cup returning collision-free grasps whose pads touch."""
import json
from pathlib import Path

import numpy as np
import pytest

import thinwall
from thinwall.cli import main

ROOT = Path(__file__).resolve().parents[2]
ASSETS = ROOT.parent / "shared" / "assets"
needs_assets = pytest.mark.skipif(not (ASSETS / "MANIFEST.md").is_file(),
                                  reason=f"{ASSETS} is absent (third-party assets are not shipped)")
GRIPPERS = {  # urdf, expected width range (m) from the pad geometry (assets/MANIFEST.md)
    "franka": ("grippers/franka_panda_hand/panda_hand.urdf", (0.0, 0.080)),
    "robotiq": ("grippers/robotiq_2f_85/robotiq_2f_85.urdf", (0.0015, 0.086)),
    "wsg50": ("grippers/schunk_wsg50/wsg_50.urdf", (0.0, 0.104)),
}
OBJECTS = {  # mesh, remeshing edge (m), wall thickness (m)
    "bleach": ("objects/ycb_021_bleach_cleanser/nontextured.stl", 0.006, 1.0e-3),
    "cup": ("objects/ycb_065-d_cups/nontextured.stl", 0.004, 5.0e-4),
}


@needs_assets
@pytest.mark.parametrize("name", sorted(GRIPPERS))
def test_real_gripper_width_range_and_pads_without_override(name):
    urdf, (lo, hi) = GRIPPERS[name]
    g = thinwall.Gripper.from_urdf(ASSETS / urdf)
    assert g.width_range[0] == pytest.approx(lo, abs=0.002)
    assert g.width_range[1] == pytest.approx(hi, abs=0.002)
    assert g.derivation["config"] is None and g.derivation["pads"] == "derived"
    # The pads face each other along the closing axis.
    poses = g.pose_at(0.5 * (lo + hi))
    n0 = poses["pad:0"][:3, 2]
    n1 = poses["pad:1"][:3, 2]
    assert n0 @ g.closing_axis == pytest.approx(1.0, abs=1e-6)
    assert n1 @ g.closing_axis == pytest.approx(-1.0, abs=1e-6)
    gap = (poses["pad:1"][:3, 3] - poses["pad:0"][:3, 3]) @ g.closing_axis
    assert gap == pytest.approx(0.5 * (lo + hi), abs=1e-6)
    assert all(p.width > 0.015 and p.height > 0.015 for p in g.pads)


@needs_assets
def test_franka_ignores_its_self_collision_capsules():
    g = thinwall.Gripper.from_urdf(ASSETS / GRIPPERS["franka"][0])
    assert g.ignored_links == ["panda_hand_sc"]
    assert {p.link for p in g.pads} == {"panda_leftfinger", "panda_rightfinger"}
    # The rubber tips' inner faces sit 0.02 mm past the joint axis (box at 7.58 mm, half 7.6 mm):
    # width = 2 q - 0.04 mm, so 60 mm needs q = 30.02 mm on both (mimic) joints.
    assert g.joint_values(0.06) == pytest.approx(
        {"panda_finger_joint1": 0.03002, "panda_finger_joint2": 0.03002, "panda_hand_sc_joint": 0.0,
         "panda_hand_tcp_joint": 0.0}, abs=1e-9)


def test_cli_gripper_prints_the_parallel_jaw(capsys):
    assert main(["gripper", str(ROOT / "grippers" / "parallel_pad" / "parallel_pad.urdf")]) == 0
    out = capsys.readouterr().out
    assert "width 0.0 .. 100.0 mm" in out and "20.0 x 20.0 mm" in out and "finger_joint" in out


def test_cli_plugins_lists_the_shipped_ones(capsys):
    assert main(["plugins"]) == 0
    out = capsys.readouterr().out
    for name in ("point_tip", "flat_pad", "soft_pad"):
        assert name in out


def test_malformed_urdf_and_missing_mesh_errors(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'>")
    with pytest.raises(thinwall.ParseError, match="bad.urdf"):
        thinwall.Gripper.from_urdf(bad)
    missing = tmp_path / "missing.urdf"
    missing.write_text("<robot name='x'><link name='a'><visual><geometry>"
                       "<mesh filename='gone.stl'/></geometry></visual></link></robot>")
    with pytest.raises(thinwall.ThinwallIOError, match="gone.stl"):
        thinwall.Gripper.from_urdf(missing)


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    """Stiffness maps (HDPE) of the remeshed bleach bottle and cup, saved as .twmap."""
    if not (ASSETS / "MANIFEST.md").is_file():
        pytest.skip(f"{ASSETS} is absent")
    folder = tmp_path_factory.mktemp("maps")
    out = {}
    for name, (mesh, edge, wall) in OBJECTS.items():
        m = thinwall.Mesh.load(ASSETS / mesh, target_edge=edge)
        smap = thinwall.Model(m, material="hdpe", thickness=wall).stiffness_map(force=10.0)
        path = folder / f"{name}.twmap"
        smap.save(path)
        out[name] = (path, smap)
    return out


@needs_assets
@pytest.mark.parametrize("gripper", sorted(GRIPPERS))
@pytest.mark.parametrize("obj", sorted(OBJECTS))
def test_rank_with_real_gripper_gives_touching_collision_free_grasps(maps, tmp_path, gripper, obj):
    path, smap = maps[obj]
    urdf = ASSETS / GRIPPERS[gripper][0]
    out = tmp_path / "grasps.json"
    assert main(["rank", str(path), "--gripper", str(urdf), "--top", "5", "--json", str(out)]) == 0
    grasps = json.loads(out.read_text())["grasps"]
    assert grasps, f"no grasp for {gripper} on {obj}"
    g = thinwall.Gripper.from_urdf(urdf)
    mesh = smap.mesh
    for grasp in grasps:
        pose, width = np.array(grasp["pose"]), grasp["width"]
        assert g.width_range[0] - 1e-9 <= width <= g.width_range[1] + 1e-9
        opened = min(width + 1e-3, g.width_range[1])
        assert not g.collides(mesh, pose, opened), "collides 0.5 mm off the surface"
        for pad in g.pads:
            assert g.distance(mesh, pose, opened, link=pad.link) < 1e-3, f"{pad.link} does not touch"
        assert set(grasp["joints"]) == {j.name for j in g.joints}


@needs_assets
def test_palm_inside_the_bottle_is_rejected(maps):
    _, smap = maps["bleach"]
    g = thinwall.Gripper.from_urdf(ASSETS / GRIPPERS["franka"][0])
    v = np.asarray(smap.mesh.vertices)
    centre = 0.5 * (v.min(axis=0) + v.max(axis=0))
    pose = np.eye(4)
    pose[:3, 3] = centre - [0, 0, 0.05]  # palm and fingers wholly inside the body
    assert g.distance(smap.mesh, pose, 0.0) == 0.0
    assert g.collides(smap.mesh, pose, 0.0)
    pose[:3, 3] = centre + [0, 0, 0.5]
    assert not g.collides(smap.mesh, pose, 0.0)


@needs_assets
def test_grasp_frame_is_the_tcp_frame_of_the_root_pose(maps):
    """tw_grasp.grasp_frame (ABI 0.2) is DESIGN.md §7's frame: pose (the root) @ tcp(width), with
    its origin at the grasp centre; to 1e-9 m."""
    _, smap = maps["bleach"]
    g = thinwall.Gripper.from_urdf(ASSETS / GRIPPERS["wsg50"][0])
    grasps = thinwall.plan(smap, g, top=3, seed=3, max_pairs=100)
    assert len(grasps) > 0
    for x in grasps:
        np.testing.assert_allclose(x.grasp_frame, x.pose @ g.tcp(x.width), atol=1e-9)
        np.testing.assert_allclose(x.grasp_frame[:3, 3], x.centre, atol=1e-9)
        assert x.to_dict()["grasp_frame"] == x.grasp_frame.tolist()


@needs_assets
def test_same_seed_same_ranking(maps):
    _, smap = maps["bleach"]
    g = thinwall.Gripper.from_urdf(ASSETS / GRIPPERS["wsg50"][0])
    a = thinwall.plan(smap, g, top=8, seed=3, max_pairs=400)
    b = thinwall.plan(smap, g, top=8, seed=3, max_pairs=400, threads=1)
    assert len(a) == 8
    assert [x.vertices.tolist() for x in a] == [x.vertices.tolist() for x in b]
    assert all(np.array_equal(x.pose, y.pose) for x, y in zip(a, b))
    assert a.provenance["seed"] == 3 and a.provenance["contact_model"]["name"] == "flat_pad"


@needs_assets
def test_planner_warns_when_the_gripper_opens_wider_than_the_maps_max_pinch_width(tmp_path):
    """Issue 9: a map built with max_pinch_width 0.05 m leaves wider pinches unpaired; the WSG 50
    opens to 0.104 m, so the plan warns (provenance "warnings" and a RuntimeWarning), also after
    a .twmap round trip; the default 0.15 m map plans without a warning."""
    import warnings

    from thinwall import shapes
    mesh, thickness = shapes.bottle(resolution=32)
    g = thinwall.Gripper.from_urdf(ASSETS / GRIPPERS["wsg50"][0])
    narrow = thinwall.Model(mesh, thickness=thickness, max_pinch_width=0.05).stiffness_map()
    narrow.save(tmp_path / "narrow.twmap")
    for smap in (narrow, thinwall.StiffnessMap.load(tmp_path / "narrow.twmap")):
        with pytest.warns(RuntimeWarning, match="wider than the map's max_pinch_width 0.05 m"):
            grasps = thinwall.plan(smap, g, top=2, max_pairs=50)
        assert len(grasps.provenance["warnings"]) == 1
    default = thinwall.Model(mesh, thickness=thickness).stiffness_map()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert thinwall.plan(default, g, top=2, max_pairs=50).provenance["warnings"] == []


def test_plan_reports_progress_and_a_true_return_cancels():
    from thinwall import shapes
    mesh, thickness = shapes.cylinder(resolution=32)
    smap = thinwall.Model(mesh, thickness=thickness).stiffness_map(force=10.0)
    g = thinwall.Gripper.from_urdf(ROOT / "grippers" / "parallel_pad" / "parallel_pad.urdf")
    seen = []
    thinwall.plan(smap, g, top=3, max_pairs=40, progress=lambda f, stage: seen.append((f, stage)) and False)
    assert seen and seen[0][0] == 0.0 and seen[-1][0] == 1.0
    assert all(a[0] <= b[0] for a, b in zip(seen, seen[1:]))
    with pytest.raises(thinwall.CancelledError):
        thinwall.plan(smap, g, top=3, max_pairs=40, progress=lambda f, stage: True)
