"""Hands (issue 12): the Barrett hand of ../shared/assets planned on a single-surface cup from
thinwall.shapes and on the YCB bleach bottle (three finger contacts, touching links within 1 mm,
no other link inside, joints inside their limits, same seed -> same ranking), the CLI, and the
Ferrari-Canny epsilon against a hull computed here with scipy.spatial.ConvexHull."""
import json
import os
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import ConvexHull

import thinwall
from thinwall import shapes
from thinwall.cli import main
from thinwall.hand import Hand, contact_deformation, deformation_under, ferrari_canny, least_forces

ROOT = Path(__file__).resolve().parents[2]
ASSETS = Path(os.environ.get("THINWALL_ASSETS", ROOT.parent / "shared" / "assets"))  # env: a worktree elsewhere
BARRETT = ASSETS / "grippers" / "barrett_hand" / "bhand_model.urdf"
CONFIG = ROOT / "grippers" / "barrett_hand" / "bhand_model.gripper.json"
needs_assets = pytest.mark.skipif(not (ASSETS / "MANIFEST.md").is_file(),
                                  reason=f"{ASSETS} is absent (third-party assets are not shipped)")


def wrenches(points, normals, mu, edges, centre, scale):
    """The primitive wrenches as docs/scores.md defines them, written independently here."""
    out = []
    for p, n in zip(np.asarray(points, float), np.asarray(normals, float)):
        inward = -n / np.linalg.norm(n)
        arm = p - centre
        t1 = arm - arm.dot(inward) * inward
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(inward, t1)
        for e in range(edges):
            a = 2 * np.pi * e / edges
            f = inward + mu * (np.cos(a) * t1 + np.sin(a) * t2)
            out.append(np.concatenate([f, np.cross(arm, f) / scale]))
    return np.array(out)


def test_epsilon_matches_an_independent_scipy_hull_to_1e9():
    rng = np.random.default_rng(4)
    angles = 2 * np.pi * np.arange(4) / 4 + rng.uniform(-0.3, 0.3, 4)
    points = np.column_stack([0.03 * np.cos(angles), 0.03 * np.sin(angles), rng.uniform(-0.02, 0.02, 4)])
    normals = np.column_stack([np.cos(angles), np.sin(angles), rng.uniform(-0.3, 0.3, 4)])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    centre, scale = np.array([0.001, -0.002, 0.003]), 0.05
    hull = ConvexHull(wrenches(points, normals, 0.6, 6, centre, scale), qhull_options="Qt")
    expected = float(np.min(-hull.equations[:, -1]))
    assert expected > 0
    got = ferrari_canny(points, normals, friction=0.6, cone_edges=6, centre=centre, torque_scale=scale)
    assert abs(got - expected) < 1e-9, (got, expected)


def test_epsilon_zero_without_friction_and_growing_with_it():
    a = 2 * np.pi * np.arange(3) / 3
    points = np.column_stack([0.03 * np.cos(a), 0.03 * np.sin(a), np.zeros(3)])
    normals = np.column_stack([np.cos(a), np.sin(a), np.zeros(3)])
    assert ferrari_canny(points, normals, friction=0.0, torque_scale=0.05) == 0.0
    values = [ferrari_canny(points, normals, friction=mu, torque_scale=0.05) for mu in (0.2, 0.5, 1.0)]
    assert 0 < values[0] < values[1] < values[2]
    with pytest.raises(thinwall.InvalidArgumentError, match="torque_scale"):
        ferrari_canny(points, normals, torque_scale=0.0)


@pytest.fixture(scope="module")
def barrett():
    if not BARRETT.is_file():
        pytest.skip(f"{BARRETT} is absent")
    return Hand.from_urdf(BARRETT, config=CONFIG)


@pytest.fixture(scope="module")
def cup_map():
    mesh, thickness = shapes.cup(resolution=48)
    return thinwall.Model(mesh, material="pp", thickness=thickness).stiffness_map(force=10.0)


@needs_assets
def test_barrett_is_refused_as_parallel_jaw_and_loads_as_a_hand(barrett):
    with pytest.raises(thinwall.ParseError, match="closing joint"):
        thinwall.Gripper.from_urdf(BARRETT)
    assert [len(f["closing_joints"]) for f in barrett.fingers] == [2, 2, 2]
    assert barrett.fingers[0]["closing_joints"]["finger_1_dist_joint"] == pytest.approx(-0.3333)
    assert sorted(barrett.description["spread_joints"]) == ["finger_1_prox_joint", "finger_2_prox_joint"]
    assert "finger_3" in barrett.describe()


def check_grasps(grasps, hand, mesh, count):
    assert len(grasps) >= count, f"only {len(grasps)} hand grasps"
    limits = {j["name"]: (j["lower"], j["upper"]) for j in hand.description["joints"]}
    for g in grasps[:count]:
        fingers = [c for c in g.contacts if c["finger"] != "palm"]
        assert len(fingers) == 3 and len({c["finger"] for c in fingers}) == 3
        assert set(g.joints) == set(hand.joints)
        for name, value in g.joints.items():
            lo, hi = limits[name]
            assert lo - 1e-12 <= value <= hi + 1e-12, f"{name} = {value} outside [{lo}, {hi}]"
        touching = {c["link"] for c in g.contacts}
        for link in touching:
            assert hand.distance(mesh, g.pose, g.joints, link=link) < 1e-3, f"{link} does not touch"
        for link in set(hand.links) - touching:
            v, f = hand.link_surface(link)
            if len(f):
                assert hand.distance(mesh, g.pose, g.joints, link=link) > 0, f"{link} inside or touching"
        assert g.deformation == pytest.approx(max(g.deflections))
        assert 0 <= g.S_G <= 1 and g.epsilon >= 0
        assert g.coupling.shape == (len(g.contacts), len(g.contacts))
        assert np.allclose(g.coupling, g.coupling.T, rtol=1e-8, atol=0)


@needs_assets
def test_barrett_on_a_cup_three_finger_contacts_and_same_seed_same_ranking(barrett, cup_map):
    sampling = dict(approaches=12, rolls=3, spreads=2, depths=1)
    a = thinwall.plan(cup_map, barrett, top=5, seed=2, forces="least", mass=0.1, **sampling)
    check_grasps(a, barrett, cup_map.mesh, 3)
    model = thinwall.hand.model_of(cup_map)
    held = [g for g in a if "forces" in g.least_forces]
    assert held and a.provenance["least_forces"]["mass"] == 0.1
    for g in held:  # the weight is held (LP to 1e-7 N) and u = G f under those forces
        f = np.array(g.least_forces["forces"])
        assert np.allclose(f.sum(axis=0), [0, 0, 0.1 * 9.80665], atol=1e-7)
        u = thinwall.hand.deformation_under(model, g, f)
        assert np.allclose(g.least_forces["deflections"], np.linalg.norm(u, axis=1), rtol=1e-12, atol=0)
    b = thinwall.plan(cup_map, barrett, top=5, seed=2, threads=1, **sampling)
    assert [g.S_G for g in a] == [g.S_G for g in b]
    assert all(np.array_equal(x.pose, y.pose) for x, y in zip(a, b))
    assert a.provenance["planner"] == "hand" and a.provenance["coupled"] > 0


@needs_assets
def test_force_closed_grasps_rank_first_unless_asked_otherwise(barrett, cup_map):
    """By default every force-closed grasp (epsilon > 0) comes before every open one, each group
    by S_G; with closure_first=False the order is by S_G alone (and here puts open grasps on top)."""
    sampling = dict(top=10)  # the default sampling
    closed_first = thinwall.plan(cup_map, barrett, **sampling)
    by_score = thinwall.plan(cup_map, barrett, closure_first=False, **sampling)
    print("closure first:", [(round(g.S_G, 3), round(g.epsilon, 4)) for g in closed_first])
    print("S_G alone:    ", [(round(g.S_G, 3), round(g.epsilon, 4)) for g in by_score])
    closed = [g.epsilon > 0 for g in closed_first]
    assert closed[0] and closed == sorted(closed, reverse=True)
    # Each grasp's epsilon against a hull of its wrenches computed here (an origin on the hull's
    # boundary, as open grasps often have, is 0, not qhull's roundoff of 1e-17).
    vertices, areas = np.asarray(cup_map.mesh.vertices), np.asarray(cup_map.mesh.areas)
    centroid = areas @ vertices / areas.sum()
    radius = np.linalg.norm(vertices - centroid, axis=1).max()
    for g in list(closed_first) + list(by_score):
        w = wrenches([c["point"] for c in g.contacts], [c["normal"] for c in g.contacts], 0.5, 8, centroid, radius)
        expected = 0.0
        if np.linalg.matrix_rank(w, tol=1e-9) == 6:
            expected = max(0.0, float(np.min(-ConvexHull(w, qhull_options="Qt").equations[:, -1])))
        assert g.epsilon == 0 or g.epsilon > 1e-12, g.epsilon
        assert abs(g.epsilon - expected) < 1e-9, (g.epsilon, expected)
    for group in (True, False):
        scores = [g.S_G for g in closed_first if (g.epsilon > 0) == group]
        assert scores == sorted(scores, reverse=True)
    assert [g.S_G for g in by_score] == sorted((g.S_G for g in by_score), reverse=True)
    assert by_score[0].epsilon == 0
    assert closed_first.provenance["options"]["closure_first"] and not by_score.provenance["options"]["closure_first"]


@needs_assets
def test_palm_contact_power_grasp_only_when_the_option_allows_it(barrett):
    """A thin rod (10 mm radius) approached side-on: at the first touch (the back-off the option
    adds) the open fingers straddle it and the palm lies on it; the closed grasp keeps three finger
    contacts and adds the palm's, within 1 mm of the surface. Without the option no palm contact."""
    mesh, thickness = shapes.cylinder(radius=0.01, height=0.12, resolution=32)
    smap = thinwall.Model(mesh, material="pp", thickness=thickness).stiffness_map(force=10.0)
    sampling = dict(approaches=1, rolls=6, spreads=1, depths=1, top=0, seed=2)
    power = thinwall.plan(smap, barrett, palm_contact=True, **sampling)
    with_palm = [g for g in power if any(c["finger"] == "palm" for c in g.contacts)]
    assert with_palm, "no grasp with the palm touching"
    check_grasps(with_palm, barrett, smap.mesh, len(with_palm))
    palm_links = set(barrett.description["palm_links"])
    for g in with_palm:
        palm = [c for c in g.contacts if c["finger"] == "palm"]
        assert len(palm) == 1 and palm[0]["link"] in palm_links
        assert barrett.distance(smap.mesh, g.pose, g.joints, link=palm[0]["link"]) < 1e-3
        assert len(g.deflections) == 4 and g.coupling.shape == (4, 4)
    assert power.provenance["options"]["palm_contact"] is True
    plain = thinwall.plan(smap, barrett, palm_contact=False, **sampling)
    assert not any(c["finger"] == "palm" for g in plain for c in g.contacts)


@needs_assets
def test_barrett_on_a_solid_wall_cup_modelled_as_its_mid_surface(barrett):
    """Issue 15's solid-wall scans: a 2 mm-wall closed cup is modelled on its mid-surface, and the
    hand plans on the cup's outer face (the map's mesh) with the coupling through the vertices
    beneath the contacts; no contact lies on an inner-face or lip vertex."""
    mesh, _ = shapes.cup(resolution=48, wall=0.002)
    model = thinwall.Model(mesh, material="pp", thickness=4e-4)
    assert model.info["surface"] == "midsurface"
    smap = model.stiffness_map(force=10.0)
    grasps = thinwall.plan(smap, barrett, top=5, seed=2, approaches=12, rolls=3, spreads=2, depths=1,
                           forces="least", mass=0.1)
    check_grasps(grasps, barrett, smap.mesh, 3)
    inner = smap.flags & thinwall.stiffness_map.INNER
    for g in grasps[:3]:
        for c in g.contacts:
            assert not any(inner[v] and w > 0 for v, w in zip(c["vertices"], c["weights"])), c
        assert 1e-4 < g.deformation < 2e-2
        # u = G f through the vertices beneath the contacts: under the planner's own equal normal
        # forces it gives the planner's coupled deflections (to 1e-10 relative).
        u = thinwall.hand.deformation_under(model, g, g.forces)
        assert np.allclose(np.linalg.norm(u, axis=1), g.deflections, rtol=1e-10, atol=0)
    held = [g for g in grasps if "forces" in g.least_forces]
    assert held, [g.least_forces for g in grasps]
    for g in held:  # forces="least" computes on a mid-surface model too: the weight held (LP to 1e-7 N)
        f = np.array(g.least_forces["forces"])
        assert np.allclose(f.sum(axis=0), [0, 0, 0.1 * 9.80665], atol=1e-7)
        u = thinwall.hand.deformation_under(model, g, f)
        assert np.allclose(g.least_forces["deflections"], np.linalg.norm(u, axis=1), rtol=1e-12, atol=0)
        assert g.least_forces["deformation"] == pytest.approx(max(g.least_forces["deflections"]))


@needs_assets
def test_barrett_on_the_bleach_bottle_through_the_cli(barrett, tmp_path):
    mesh = thinwall.Mesh.load(ASSETS / "objects/ycb_021_bleach_cleanser/nontextured.stl", target_edge=0.006)
    smap = thinwall.Model(mesh, material="hdpe", thickness=1.0e-3).stiffness_map(force=10.0)
    path = tmp_path / "bleach.twmap"
    smap.save(path)
    out, png = tmp_path / "grasps.json", tmp_path / "hand.png"
    assert main(["rank", str(path), "--gripper", str(BARRETT), "--gripper-config", str(CONFIG), "--top", "5",
                 "--approaches", "6", "--forces", "least",
                 "--json", str(out), "--png", str(png)]) == 0
    data = json.loads(out.read_text())
    assert data["provenance"]["least_forces"]["mass"] == 0.2
    assert all("least_forces" in r for r in data["grasps"])
    assert png.stat().st_size > 10000
    grasps = [thinwall.hand._grasp(r) for r in data["grasps"]]
    check_grasps(grasps, barrett, smap.mesh, 3)
    assert data["provenance"]["options"]["closure_first"] is True
    assert main(["rank", str(path), "--gripper", str(BARRETT), "--gripper-config", str(CONFIG), "--top", "3",
                 "--approaches", "6", "--any-closure", "--json", str(out)]) == 0
    assert json.loads(out.read_text())["provenance"]["options"]["closure_first"] is False


def test_contact_deformation_is_linear_in_the_forces(cup_map):
    model = thinwall.hand.model_of(cup_map)
    vertices = np.array([[10, 10, 10], [200, 201, 202]])
    weights = np.array([[1.0, 0, 0], [0.2, 0.3, 0.5]])
    forces = np.array([[1.0, 0, 0], [0, 2.0, -1.0]])
    u = contact_deformation(model, vertices, weights, forces)
    assert np.allclose(contact_deformation(model, vertices, weights, 2 * forces), 2 * u, rtol=1e-12, atol=0)
    grasp = thinwall.hand._grasp({"pose": np.eye(4).tolist(), "joints": {}, "coupling": [], "deformation": 0,
                                  "S_d": 0, "S_n": 0, "S_c": 0, "S_h": 0, "S_G": 0, "epsilon": 0, "spread": 0,
                                  "contacts": [{"vertices": v.tolist(), "weights": w.tolist()}
                                               for v, w in zip(vertices, weights)]})
    assert np.array_equal(deformation_under(model, grasp, forces), u)
    with pytest.raises(thinwall.InvalidArgumentError, match="vertex id"):
        contact_deformation(model, [[10**7, 0, 0]], [[1, 0, 0]], [[1, 0, 0]])


def test_least_forces_hold_the_weight_with_the_analytic_total_m_g_over_mu_to_1e9():
    a = 2 * np.pi * np.arange(3) / 3
    normals = np.column_stack([np.cos(a), np.sin(a), np.zeros(3)])
    points = 0.03 * normals + [0, 0, 0.01]  # 1 cm above the centre of mass
    mass, mu = 0.2, 0.5
    f = least_forces(points, normals, centre=(0, 0, 0), mass=mass, friction=mu)
    assert np.allclose(f.sum(axis=0), [0, 0, mass * 9.80665], atol=1e-9)
    assert np.allclose(np.cross(points, f).sum(axis=0), 0, atol=1e-9)
    normal_parts = -(f * normals).sum(axis=1)
    tangential = np.linalg.norm(f + normal_parts[:, None] * normals, axis=1)
    assert np.all(tangential <= mu * normal_parts + 1e-9)
    assert normal_parts.sum() == pytest.approx(mass * 9.80665 / mu, rel=1e-9)
    with pytest.raises(ValueError, match="friction cones"):
        least_forces(points, normals, centre=(0, 0, 0), mass=mass, friction=0.0)
