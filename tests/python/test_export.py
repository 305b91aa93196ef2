"""thinwall.export: each format read back gives the same poses (1e-9) and scores, and for the
ACRONYM HDF5 and the graspnetAPI arrays an independent rebuild of the two fingers from the
exported pose and width (with each project's own frame written out here, not taken from
thinwall) lands on the grasp's contacts within 1 mm."""
import json
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

import thinwall
from thinwall import export, shapes

ROOT = Path(__file__).resolve().parents[2]
TWO_TIP = ROOT / "grippers" / "two_tip" / "two_tip.urdf"
FORMATS = sorted(export.FORMATS)
# The Panda frame of ACRONYM / Contact-GraspNet: fingers close along x, approach z, contact
# midpoint 0.1034 m ahead of the frame origin (contact_graspnet.build_6d_grasp gripper_depth).
PANDA_DEPTH = 0.1034


@pytest.fixture(scope="module")
def smap():
    mesh, field = shapes.cylinder(resolution=32)
    return thinwall.Model(mesh, thickness=field).stiffness_map(force=10.0)


@pytest.fixture(scope="module", params=["point", "two_tip"])
def document(request, smap):
    """A grasps document of point contacts or of the two_tip gripper on a cylinder."""
    if request.param == "point":
        grasps = thinwall.rank_point_contacts(smap, force=10.0, top=8)
        return export.grasps_document(grasps, mesh_file="cylinder.ply")
    gripper = thinwall.Gripper.from_urdf(TWO_TIP)
    grasps = thinwall.plan(smap, gripper, force=10.0, top=8)
    return export.grasps_document(grasps, gripper, mesh_file="cylinder.ply")


def test_document_frames_follow_design_section_7(document):
    a = export.arrays(document)
    assert len(a["frames"]) > 0
    midpoint = a["contacts"].mean(axis=1)
    closing = a["contacts"][:, 1] - a["contacts"][:, 0]
    closing /= np.linalg.norm(closing, axis=1, keepdims=True)
    np.testing.assert_allclose(a["frames"][:, :3, 3], midpoint, atol=1e-6)
    np.testing.assert_allclose(a["frames"][:, :3, 0], closing, atol=1e-6)
    rotations = a["frames"][:, :3, :3]
    np.testing.assert_allclose(rotations @ rotations.transpose(0, 2, 1), np.tile(np.eye(3), (len(a["frames"]), 1, 1)),
                               atol=1e-12)


@pytest.mark.parametrize("format", FORMATS)
def test_round_trip_gives_the_same_poses_and_scores(document, format, tmp_path):
    path = export.export(document, format, tmp_path / f"grasps{export.FORMATS[format][1]}")
    back = export.read(format, path)
    a = export.arrays(document)
    if format == "moveit":  # grasp_pose is the gripper's root link
        np.testing.assert_allclose(back["poses"], a["poses"], atol=1e-9, rtol=0)
        high = np.where(np.isfinite(a["force_window"][:, 1]), a["force_window"][:, 1], 0.0)
        np.testing.assert_array_equal(back["max_contact_force"], high)
        assert back["joints"] == [g["joints"] for g in document["grasps"]]
    else:
        np.testing.assert_allclose(back["frames"], a["frames"], atol=1e-9, rtol=0)
    np.testing.assert_array_equal(back["S_G"], a["S_G"])


def fingers_near_contacts(fingers, contacts, tolerance=1e-3):
    """Largest distance from each rebuilt finger (N,2,3) to its contact (N,2,3)."""
    distance = np.linalg.norm(fingers - contacts, axis=2).max()
    assert distance < tolerance, f"fingers {distance * 1e3:.3f} mm from the contacts"


def test_acronym_layout_and_fingers_on_the_contacts(document, tmp_path):
    path = export.export(document, "acronym", tmp_path / "g.h5")
    a = export.arrays(document)
    with h5py.File(path, "r") as f:
        transforms = np.array(f["grasps/transforms"])
        width = np.array(f["grasps/width"])
        assert transforms.shape == (len(a["S_G"]), 4, 4)
        assert f["object/file"][()].decode() == "cylinder.ply" and f["object/scale"][()] == 1.0
        assert set(f["grasps/qualities/thinwall"]) == {"S_G", "S_d", "S_n", "S_c", "S_h"}
        assert f["grasps/force_window"].shape == (len(width), 2)
    # ACRONYM's Panda: fingers at x = -w/2 (finger 1) and +w/2 (finger 2), z = 0.1034.
    local = np.stack([np.stack([-width / 2, np.zeros_like(width), np.full_like(width, PANDA_DEPTH)], 1),
                      np.stack([width / 2, np.zeros_like(width), np.full_like(width, PANDA_DEPTH)], 1)], 1)
    fingers = np.einsum("nij,nkj->nki", transforms[:, :3, :3], local) + transforms[:, None, :3, 3]
    fingers_near_contacts(fingers, a["contacts"])
    with h5py.File(export.export(document, "acronym", tmp_path / "s.h5", success_from_feasible=True)) as f:
        success = np.array(f["grasps/qualities/flex/object_in_gripper"])  # acronym_tools.load_grasps reads it
        assert "not a FleX simulation" in f["grasps/qualities/flex/object_in_gripper"].attrs["source"]
    np.testing.assert_array_equal(success, [g["feasible"] for g in document["grasps"]])


def test_graspnet_rows_and_fingers_on_the_contacts(document, tmp_path):
    path = export.export(document, "graspnet", tmp_path / "g.npy", object_id=7)
    rows = np.load(path)
    a = export.arrays(document)
    assert rows.shape == (len(a["S_G"]), 17) and rows.dtype == np.float64
    np.testing.assert_array_equal(rows[:, 0], a["S_G"])
    assert (rows[:, 16] == 7).all()
    # graspnetAPI: rotation rows 4:13 (row-major), translation 13:16; its y axis joins the
    # left finger (-y, width/2) to the right one (+y); x is the approach.
    rotation, translation, width = rows[:, 4:13].reshape(-1, 3, 3), rows[:, 13:16], rows[:, 1]
    y = rotation[:, :, 1]
    fingers = np.stack([translation - width[:, None] / 2 * y, translation + width[:, None] / 2 * y], 1)
    fingers_near_contacts(fingers, a["contacts"])
    approach = np.array([g["approach"] for g in document["grasps"]]) if document["gripper"] is None \
        else a["frames"][:, :3, 2]
    np.testing.assert_allclose(rotation[:, :, 0], approach, atol=1e-9)


def test_contact_graspnet_poses_rebuild_from_contacts(document, tmp_path):
    path = export.export(document, "contact_graspnet", tmp_path / "g.npz")
    with np.load(path) as data:
        assert set(data.files) >= {"pred_grasps_cam", "scores", "contact_pts"}
        poses, contacts, widths = data["pred_grasps_cam"], data["contact_pts"], data["gripper_openings"]
    # build_6d_grasp: t = contact + width/2 * base_dir - 0.1034 * approach_dir
    expected = contacts + widths[:, None] / 2 * poses[:, :3, 0] - PANDA_DEPTH * poses[:, :3, 2]
    np.testing.assert_allclose(poses[:, :3, 3], expected, atol=1e-9)


def test_moveit_messages_have_the_grasp_fields(document, tmp_path):
    path = export.export(document, "moveit", tmp_path / "g.yaml")
    message = export.read("moveit", path)["messages"][0]
    assert set(message) >= {"grasp_pose", "grasp_posture", "pre_grasp_posture", "pre_grasp_approach",
                            "post_grasp_retreat", "grasp_quality", "max_contact_force"}
    assert message["grasp_pose"]["header"]["frame_id"] == "object"
    q = message["grasp_pose"]["pose"]["orientation"]
    assert abs(np.linalg.norm([q["x"], q["y"], q["z"], q["w"]]) - 1) < 1e-12
    if document["gripper"]:
        names = message["grasp_posture"]["joint_names"]
        assert names and names == message["pre_grasp_posture"]["joint_names"]
        assert message["pre_grasp_approach"]["direction"]["header"]["frame_id"] == document["gripper"]["root_link"]


def test_cli_rank_json_then_export(smap, tmp_path):
    twmap = tmp_path / "c.twmap"
    smap.save(twmap)
    grasps_json = tmp_path / "c.json"
    cli = [sys.executable, "-m", "thinwall"]
    subprocess.run(cli + ["rank", str(twmap), "--top", "4", "--json", str(grasps_json)], check=True,
                   capture_output=True)
    document = json.loads(grasps_json.read_text())
    assert (document["format"], document["version"]) == ("thinwall.grasps", 1)
    for format in FORMATS:
        done = subprocess.run(cli + ["export", str(grasps_json), "--format", format],
                              capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        assert Path(export.default_path(grasps_json, format)).is_file()
    bad = tmp_path / "bad.json"
    bad.write_text('{"grasps": []}')
    done = subprocess.run(cli + ["export", str(bad), "--format", "acronym"], capture_output=True, text=True)
    assert done.returncode == 1 and "not a thinwall grasps document" in done.stderr
