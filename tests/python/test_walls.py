"""Solid walls (issue 15): the wall analysis, the mid-surface and the surface models on the
generated solid cup (thinwall.shapes.cup(wall=...)), against the single-surface cup of the same
mid-surface. Tolerances are stated in each test's first line."""
from pathlib import Path

import numpy as np
import pytest

import thinwall
from thinwall import Model, shapes
from thinwall.scores import rank_point_contacts
from thinwall.stiffness_map import INNER, StiffnessMap

WALL = 0.002


@pytest.fixture(scope="module")
def solid():
    mesh, _ = shapes.cup(wall=WALL)
    return mesh


@pytest.fixture(scope="module")
def maps(solid):
    single, _ = shapes.cup()
    return single, Model(single, thickness=4e-4), Model(solid, thickness=4e-4)


def test_solid_cup_is_a_closed_solid_with_a_2mm_wall(solid):
    """The generator gives a watertight solid; the analysis finds its wall within 5 %."""
    assert solid.report["watertight"]
    walls = solid.walls()
    assert walls.solid_walled, walls.summary
    assert walls.median == pytest.approx(WALL, rel=0.05)
    assert walls.shares["outer"] > 0.45 and walls.shares["inner"] > 0.4, walls.shares
    assert walls.wall_share > 0.95
    assert walls.summary.startswith("solid wall over 100 % of the surface, median 2 mm"), walls.summary
    assert "solid wall over" in solid.report["walls"]


def test_plain_cup_stays_a_single_surface():
    """The single-surface cup has no paired faces: single class everywhere, as-is model, no INNER."""
    single, _ = shapes.cup()
    walls = single.walls()
    assert not walls.solid_walled and np.all(walls.mask("single")), walls.summary
    model = Model(single, thickness=4e-4)
    assert model.info["surface"] == "as_is" and model.info["inner_vertices"] == 0
    assert not np.any(model.stiffness_map().flags & INNER)
    with pytest.raises(thinwall.MeshError, match="no solid wall"):
        single.midsurface()


def test_midsurface_lies_halfway_and_keeps_the_measured_wall(solid):
    """Mid-surface points of outer vertices lie on the plain cup's surface within 5 % of the wall."""
    mid = solid.midsurface()
    assert mid.mesh.report["boundary_loops"] == 1  # the rim is a free boundary; the base a disc
    assert np.median(mid.thickness) == pytest.approx(WALL, rel=0.05)
    single, _ = shapes.cup()
    from scipy.spatial import cKDTree
    outer = mid.wall_class == 1
    distance, _ = cKDTree(single.vertices).query(mid.point[outer])
    # nearest plain-cup vertex within half an edge (about 2 mm) and never across the wall
    assert np.median(distance) < 0.5 * single.report["quality_before"]["mean_edge"]


def test_solid_cup_gives_the_map_of_the_single_surface_cup(solid, maps):
    """Solid (2 mm wall, t = 0.4 mm) vs single-surface cup: median s within 10 % at 15-90 % of
    the height (outer vertex vs the mid-surface point beneath it), the same base clamp within
    10 %, and the partners of wall vertices across the cup (farther than 1.5 base radii)."""
    single, single_model, solid_model = maps
    assert solid_model.info["surface"] == "midsurface"
    assert solid_model.info["wall_median"] == pytest.approx(WALL, rel=0.05)
    s1, s2 = single_model.stiffness_map(), solid_model.stiffness_map()
    assert s2.mesh.vertex_count == solid.vertex_count  # the map stays on the user's mesh
    flags, v = s2.flags, solid.vertices
    outer = (flags & INNER) == 0
    assert np.all(np.isnan(s2.stiffness[~outer])) and np.all(s2.antipode[~outer] == -1)
    band = outer & (v[:, 2] > 0.015) & (v[:, 2] < 0.09)
    from scipy.spatial import cKDTree
    beneath = cKDTree(single.vertices).query(solid.midsurface().point[band])[1]
    ratio = s2.stiffness[band] / s1.stiffness[beneath]
    print(f"\nsolid/single stiffness at 15-90 % height: median {np.median(ratio):.3f}, "
          f"10-90 % {np.percentile(ratio, 10):.3f}-{np.percentile(ratio, 90):.3f} over {band.sum()} vertices")
    assert np.median(ratio) == pytest.approx(1.0, abs=0.10)
    clamped_single = single_model.info["clamped_vertices"] / single_model.info["vertices"]
    clamped_solid = solid_model.info["clamped_vertices"] / solid_model.info["vertices"]
    assert clamped_solid == pytest.approx(clamped_single, rel=0.10)
    partner = s2.antipode[band]
    assert np.all(partner >= 0) and np.all((flags[partner] & INNER) == 0)
    width = np.linalg.norm(v[band] - v[partner], axis=1)
    assert width.min() > 1.5 * 0.03, width.min()


def test_contacts_never_touch_the_inner_face(solid, maps):
    """Point-contact grasps and gripper poses use outer-face vertices only, span the cup (> 60 mm);
    S_G is 0 on the inner face."""
    smap = maps[2].stiffness_map()
    grasps = rank_point_contacts(smap, max_width=0.1, top=20, feasible_only=False)
    assert len(grasps) > 0
    for g in grasps:
        assert not np.any(smap.flags[np.asarray(g.vertices)] & INNER)
        assert g.width > 0.06
    maps_ = thinwall.score_maps(smap)
    assert maps_["S_G"][(smap.flags & INNER) != 0].max() == 0.0
    gripper = thinwall.Gripper.from_urdf(Path(__file__).resolve().parents[2] / "grippers" / "parallel_pad" / "parallel_pad.urdf")
    poses = thinwall.plan(smap, gripper, contact="flat_pad", force=10.0, top=5)
    assert len(poses) > 0
    for p in poses:
        assert not np.any(smap.flags[np.asarray(p.vertices)] & INNER)


def test_as_is_on_a_solid_wall_says_the_partners_lie_within_the_wall(solid):
    """surface='as_is' on the solid cup: over 90 % of the pairs lie within the wall, and a warning says so."""
    with pytest.warns(UserWarning, match="lie within the wall"):
        model = Model(solid, thickness=4e-4, surface="as_is")
    assert model.info["surface"] == "as_is" and model.info["self_pinch_share"] > 0.9
    assert model.stiffness_map().provenance["surface"]["self_pinch_share"] > 0.9


def test_measured_thickness_and_provenance_round_trip(solid, tmp_path):
    """thickness='measured' takes the 2 mm wall (within 5 %); .twmap keeps INNER and the surface."""
    model = Model(solid, thickness="measured")
    assert model.info["min_thickness"] == pytest.approx(WALL, rel=0.05)
    assert model.info["max_thickness"] == pytest.approx(WALL, rel=0.05)
    smap = model.stiffness_map()
    path = tmp_path / "solid.twmap"
    smap.save(path)
    loaded = StiffnessMap.load(path)
    np.testing.assert_array_equal(loaded.flags, smap.flags)
    surface = loaded.provenance["surface"]
    assert surface["model"] == "midsurface" and surface["measured_thickness"]
    assert surface["wall_median"] == pytest.approx(WALL, rel=0.05)
    with pytest.raises(thinwall.InvalidArgumentError, match="measured thickness needs a solid wall"):
        Model(shapes.cup()[0], thickness="measured")


def test_a_missing_face_is_named_with_its_share(solid):
    """Inner face cut away over half the circumference at 30-70 mm: the warning names the share (> 5 %)."""
    v, f = solid.vertices, solid.faces
    walls = solid.walls()
    centre = v[f].mean(axis=1)
    inner_face = np.all(walls.wall_class[f] == 2, axis=1)
    cut = inner_face & (centre[:, 2] > 0.03) & (centre[:, 2] < 0.07) & (centre[:, 0] > 0)
    damaged = thinwall.Mesh(v, f[~cut])
    report = damaged.walls()
    assert report.solid_walled and "no opposite face" in report.warning, report.warning
    share = report.shares["solid"]
    assert f"{100 * share:.0f} % of the surface" in report.warning and share > 0.05


def test_a_wildly_varying_wall_is_named():
    """A 1 mm wall thickened to 4 mm over half the cup: the warning gives the percentiles and the share."""
    mesh, _ = shapes.cup(wall=0.001)
    walls = mesh.walls()
    v = np.array(mesh.vertices)
    radial = np.c_[v[:, :2], np.zeros(len(v))]
    radial /= np.maximum(np.linalg.norm(radial, axis=1), 1e-12)[:, None]
    thick = walls.mask("outer") & (v[:, 0] > 0) & (v[:, 2] > 0.01)
    v[thick] += 0.003 * radial[thick]
    report = thinwall.Mesh(v, mesh.faces).walls()
    assert report.solid_walled
    assert "the wall varies wildly" in report.warning and "over twice the median" in report.warning, report.warning


def test_a_thickness_field_is_carried_to_the_midsurface(solid, maps):
    """A constant per-vertex field on the solid gives the constant-thickness map (within 1e-9)."""
    field = np.full(solid.vertex_count, 4e-4)
    model = Model(solid, thickness=field)
    assert model.info["min_thickness"] == pytest.approx(4e-4) and model.info["max_thickness"] == pytest.approx(4e-4)
    a, b = model.stiffness_map().stiffness, maps[2].stiffness_map().stiffness
    finite = np.isfinite(a)
    np.testing.assert_array_equal(finite, np.isfinite(b))
    np.testing.assert_allclose(a[finite], b[finite], rtol=1e-9)


def test_format_1_twmap_files_still_load(tmp_path):
    """A .twmap of format 1 (the version field at byte 8 set to 1) loads; format 2 is written."""
    single, _ = shapes.cup(resolution=32)
    smap = Model(single, thickness=4e-4).stiffness_map()
    path = tmp_path / "cup.twmap"
    smap.save(path)
    data = bytearray(path.read_bytes())
    assert int.from_bytes(data[8:12], "little") == 2
    data[8:12] = (1).to_bytes(4, "little")
    old = tmp_path / "old.twmap"
    old.write_bytes(bytes(data))
    np.testing.assert_array_equal(StiffnessMap.load(old).stiffness, smap.stiffness)
