"""The grasp score through the ABI (issue 4): score maps, the point-contact ranking and its Grasp
objects, the CLI, and the paper's orderings on the built-in bottle and cups (Fig. 1 b, d)."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

import thinwall
from thinwall import shapes
from thinwall.cli import main as cli
from thinwall.ply import read_ply_header


def paper_S_d(s, force=10.0, w_d=5.0, delta_max=0.005):
    return -0.5 * np.tanh(w_d * (force / s / delta_max - 1.0)) + 0.5


@pytest.fixture(scope="module")
def synthetic():
    """A cylinder map from arrays: soft middle, stiff ends, real antipodes."""
    mesh, _ = shapes.cylinder(radius=0.03, height=0.1, resolution=48)
    z = np.asarray(mesh.vertices)[:, 2]
    stiffness = 800.0 + 4e4 * ((z - 0.05) / 0.05) ** 2
    partner = mesh.antipodes().partner
    return thinwall.StiffnessMap.from_arrays(mesh, stiffness, partner=partner, force=10.0)


# ---- score maps ---------------------------------------------------------------------------------

def test_default_options_are_the_papers():
    o = thinwall.scores.score_options()
    assert (o.force, o.w_d, o.w_n, o.w_c, o.w_h) == (10.0, 5.0, 1.0, 5.0, 0.5)
    assert (o.delta_max, o.radius, o.curvature_unit) == (0.005, 0.01, 1e-3)
    assert list(o.up) == [0.0, 0.0, 1.0]
    r = thinwall.scores.rank_options()
    assert (r.max_width, r.top, r.scores.w_c) == (0.085, 20, 5.0)


def test_score_maps_follow_the_formulas(synthetic):
    maps = thinwall.score_maps(synthetic)
    assert set(maps) == {"S_d", "S_n", "S_c", "S_h", "S_G"}
    for values in maps.values():
        assert values.shape == (len(synthetic.stiffness),)
        assert np.all((values >= 0) & (values <= 1))
    np.testing.assert_allclose(maps["S_G"], maps["S_d"] * maps["S_n"] * maps["S_c"] * maps["S_h"],
                               rtol=1e-12)
    np.testing.assert_allclose(maps["S_d"], paper_S_d(np.asarray(synthetic.stiffness)), atol=1e-12)
    z = np.asarray(synthetic.mesh.vertices)[:, 2]
    np.testing.assert_allclose(maps["S_h"], 0.5 + 0.5 * (z - z.min()) / np.ptp(z), atol=1e-12)
    # The body of a 3 cm cylinder: S_c = 1 - 5 / (2 * 30 mm) within the fit's few per cent.
    body = (z > 0.03) & (z < 0.07)
    assert np.median(maps["S_c"][body]) == pytest.approx(1 - 5 / 60, abs=0.01)


def test_weights_and_force_are_applied(synthetic):
    base = thinwall.score_maps(synthetic)
    double = thinwall.score_maps(synthetic, force="20N", w_h=0.0, w_c=0.0)
    np.testing.assert_allclose(double["S_d"], paper_S_d(np.asarray(synthetic.stiffness), force=20.0),
                               atol=1e-12)
    assert np.all(double["S_h"] == 1.0) and np.all(double["S_c"] == 1.0)
    assert np.all(double["S_d"] <= base["S_d"] + 1e-15)
    wide = thinwall.score_maps(synthetic, radius="2cm", neighbourhood="ball")
    assert not np.allclose(wide["S_c"], base["S_c"])


def test_bad_options_are_refused_by_name(synthetic):
    with pytest.raises(thinwall.InvalidArgumentError, match="radius"):
        thinwall.score_maps(synthetic, radius=-0.01)
    with pytest.raises(thinwall.InvalidArgumentError, match="up"):
        thinwall.score_maps(synthetic, up=(0, 0, 0))
    with pytest.raises(TypeError, match="w_x"):
        thinwall.score_maps(synthetic, w_x=1.0)
    with pytest.raises(ValueError, match="neighbourhood"):
        thinwall.score_maps(synthetic, neighbourhood="sphere")
    with pytest.raises(TypeError, match="StiffnessMap"):
        thinwall.score_maps(object())
    with pytest.raises(thinwall.InvalidArgumentError, match="max_width"):
        thinwall.rank_point_contacts(synthetic, max_width=0)


# ---- two-contact ranking ----------------------------------------------------------------------

def test_ranked_grasps_are_consistent(synthetic):
    grasps = thinwall.rank_point_contacts(synthetic, top=12)
    assert 0 < len(grasps) <= 12
    assert all(isinstance(g, thinwall.Grasp) for g in grasps)
    scores = [g.S_G for g in grasps]
    assert scores == sorted(scores, reverse=True)
    for g in grasps:
        assert g.width == pytest.approx(np.linalg.norm(g.contacts[1] - g.contacts[0]), abs=1e-12)
        assert g.width <= 0.085
        np.testing.assert_allclose(g.centre, g.contacts.mean(axis=0), atol=1e-12)
        np.testing.assert_allclose(g.axis, (g.contacts[1] - g.contacts[0]) / g.width, atol=1e-12)
        rotation = g.pose[:3, :3]
        np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-12)
        assert np.linalg.det(rotation) == pytest.approx(1.0)
        np.testing.assert_allclose(g.pose[:3, 0], g.axis, atol=1e-12)
        np.testing.assert_allclose(g.pose[:3, 3], g.centre, atol=1e-12)
        assert abs(g.approach @ g.axis) < 1e-12
        assert g.S_G == pytest.approx(g.S_d * g.S_n * g.S_c * g.S_h, rel=1e-12)
        assert g.S_n == pytest.approx(g.S_n_contact.prod(), rel=1e-12)
        assert g.feasible and g.force_min <= g.force_max
        assert g.force_max == pytest.approx(10.0 * 0.005 / g.deformation, rel=1e-9)
        s = np.asarray(synthetic.stiffness)[g.vertices]
        assert g.deformation == pytest.approx(10.0 / s.min(), rel=1e-9)  # the larger |u| of the pair
        assert g.joints == {}
    assert grasps.provenance["contact_model"] == "point_tip"
    assert grasps.provenance["candidates"] >= grasps.provenance["feasible"] >= len(grasps)
    text = json.dumps(grasps.to_dict(), allow_nan=False)
    assert json.loads(text)["grasps"][0]["scores"]["S_G"] == pytest.approx(grasps[0].S_G)


def test_point_contacts_grasp_frame_is_their_pose(synthetic):
    """Ideal point tips have no root link: tw_grasp.grasp_frame equals pose exactly."""
    grasps = thinwall.rank_point_contacts(synthetic, top=5)
    assert len(grasps) > 0
    for g in grasps:
        assert np.array_equal(g.grasp_frame, g.pose)
        np.testing.assert_allclose(g.grasp_frame[:3, 3], g.centre, atol=1e-12)


def test_ranking_options_shape_the_list(synthetic):
    everything = thinwall.rank_point_contacts(synthetic, top=0, nms_distance=0, feasible_only=False)
    assert len(everything) == everything.provenance["candidates"]
    pairs = {tuple(sorted(g.vertices)) for g in everything}
    assert len(pairs) == len(everything)  # one grasp per unordered pair
    narrow = thinwall.rank_point_contacts(synthetic, max_width="5cm", top=0)
    assert len(narrow) == 0  # the 6 cm cylinder does not fit
    heavy = thinwall.rank_point_contacts(synthetic, mass=50.0, top=0, feasible_only=False)
    assert all(not g.feasible for g in heavy)
    assert len(thinwall.rank_point_contacts(synthetic, mass=50.0)) == 0
    slippery = thinwall.rank_point_contacts(synthetic, friction=0.0, top=1, feasible_only=False)
    assert math.isinf(slippery[0].force_min)
    assert slippery[0].to_dict()["force_window"][0] is None


# ---- the paper's orderings (Fig. 1 b and d) -------------------------------------------------------

@pytest.fixture(scope="module")
def bottle():
    mesh, thickness = shapes.bottle(resolution=48)
    return thinwall.Model(mesh, material="pet", thickness=thickness).stiffness_map(force=10.0)


def test_bottle_is_best_grasped_near_shoulder_and_cap(bottle):
    height = 0.2
    # The body is 0 .. 0.625 H; the shoulder starts there, the neck and cap above 0.825 H.
    for force in (10.0, 20.0):
        grasps = thinwall.rank_point_contacts(bottle, force=force, top=10)
        assert grasps, f"no feasible grasp on the bottle at {force} N"
        for g in grasps[:3]:
            assert g.centre[2] > 0.6 * height, (force, g.centre)


def test_bottle_mid_body_scores_low_at_the_papers_20_newtons(bottle):
    # PET 0.35 mm deflects about 2.4 mm mid-body at 10 N (below delta_max = 5 mm: S_d ~ 1 there);
    # at the 20 N of the paper's bottle experiment the body passes delta_max and scores low.
    height, z = 0.2, np.asarray(bottle.mesh.vertices)[:, 2]
    maps = thinwall.score_maps(bottle, force=20.0)
    grasps = thinwall.rank_point_contacts(bottle, force=20.0, top=0, nms_distance=0)
    mid_body = (z > 0.2 * height) & (z < 0.4 * height)
    shoulder = (z > 0.6 * height) & (z < 0.7 * height)
    assert maps["S_d"][mid_body].mean() < 0.85 < 0.95 < maps["S_d"][shoulder].mean()
    best_mid = max(g.S_G for g in grasps if 0.2 * height < g.centre[2] < 0.4 * height)
    assert best_mid < 0.75 * grasps[0].S_G, (best_mid, grasps[0].S_G)


def _cup(rim):
    mesh, thickness = shapes.cup(rim=rim, resolution=64)
    smap = thinwall.Model(mesh, material="pet", thickness=thickness).stiffness_map(force=10.0)
    every = thinwall.rank_point_contacts(smap, top=0, nms_distance=0, feasible_only=False)
    return smap, thinwall.score_maps(smap), every


@pytest.fixture(scope="module")
def cups():
    return {rim: _cup(rim) for rim in ("band", "none")}


def test_cup_with_band_is_grasped_at_the_rim_and_beats_the_plain_cup(cups):
    height = 0.1
    band = thinwall.rank_point_contacts(cups["band"][0], top=5)
    assert band and all(g.centre[2] > height - 0.02 for g in band[:3]), [g.centre for g in band]
    rim = {}
    for name, (smap, scores, _) in cups.items():
        z = np.asarray(smap.mesh.vertices)[:, 2]
        rim[name] = scores["S_G"][z > height - 0.01].mean()
    assert rim["band"] > 2.0 * rim["none"] + 0.05, rim  # measured about 0.9 against 0.05
    best_at_rim = {name: max(g.S_G for g in every if g.centre[2] > height - 0.01)
                   for name, (_, _, every) in cups.items()}
    assert best_at_rim["band"] > 2.0 * best_at_rim["none"], best_at_rim
    # Without the band the best grasp moves down the wall, away from the soft rim.
    assert cups["none"][2][0].centre[2] < height - 0.02


# ---- CLI ------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def map_file(synthetic, tmp_path_factory):
    path = tmp_path_factory.mktemp("scores") / "cylinder.twmap"
    synthetic.save(path)
    return path


def test_cli_scores(map_file, tmp_path, capsys):
    png, ply = tmp_path / "fig.png", tmp_path / "scores.ply"
    assert cli(["scores", str(map_file), "--force", "10N", "--png", str(png), "--ply", str(ply),
                "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["vertices"] > 0 and 0 <= summary["scores"]["S_G"]["max"] <= 1
    assert png.stat().st_size > 10_000
    header = read_ply_header(ply)
    for name in ("stiffness", "S_d", "S_n", "S_c", "S_h", "S_G", "red"):
        assert any(line.endswith(f" {name}") for line in header), name
    assert cli(["scores", str(map_file), "--w-c", "2", "--delta-max", "3mm"]) == 0
    assert "S_G" in capsys.readouterr().out


def test_cli_rank(map_file, tmp_path, capsys):
    out, png = tmp_path / "grasps.json", tmp_path / "rank.png"
    assert cli(["rank", str(map_file), "--contacts", "point", "--top", "5", "--json", str(out),
                "--png", str(png)]) == 0
    text = capsys.readouterr().out
    assert "S_G" in text and "candidates" in text
    data = json.loads(out.read_text())
    assert 0 < len(data["grasps"]) <= 5 and "provenance" in data
    assert png.stat().st_size > 10_000


def test_cli_errors_exit_non_zero(map_file, tmp_path, capsys):
    assert cli(["scores", str(tmp_path / "missing.twmap")]) == 1
    assert cli(["scores", str(map_file), "--force", "ten"]) == 1
    assert cli(["rank", str(map_file), "--max-width=-1mm"]) == 1
    assert "error" in capsys.readouterr().err
