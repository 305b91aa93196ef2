"""thinwall.Model: presets, refusals, coupling vs direct solves, free fixture, and the cup physics
of the issue (a rim band stiffens the rim; the clamped base stiffens the wall near it)."""
import numpy as np
import pytest

import thinwall
from thinwall import shapes


@pytest.fixture(scope="module")
def cylinder():
    return shapes.cylinder(resolution=32)


@pytest.fixture(scope="module")
def model(cylinder):
    mesh, thickness = cylinder
    return thinwall.Model(mesh, thickness=thickness)


def side_vertex(mesh, z, angle=0.0):
    """The wall vertex (normal within 17 degrees of horizontal) nearest height z at azimuth angle."""
    v, n = np.asarray(mesh.vertices), np.asarray(mesh.normals)
    wall = np.abs(n[:, 2]) < 0.3
    azimuth = np.arctan2(v[:, 1], v[:, 0])
    cost = np.abs(v[:, 2] - z) + 0.01 * np.abs(np.angle(np.exp(1j * (azimuth - angle))))
    cost[~wall] = np.inf
    return int(np.argmin(cost))


def test_material_presets_are_listed_with_si_values():
    presets = thinwall.materials()
    for name in ("pet", "hdpe", "pp", "ldpe", "ps", "aluminium"):
        assert name in presets
    assert 2.5e9 <= presets["pet"]["youngs_modulus"] <= 3.1e9
    assert 0.3 < presets["pet"]["poisson_ratio"] < 0.45


def test_info_counts_clamped_base_and_dofs(model, cylinder):
    info = model.info
    assert info["vertices"] == cylinder[0].vertex_count == model.mesh.vertex_count
    assert info["clamped_vertices"] > 0
    assert info["dofs"] == 6 * (info["vertices"] - info["clamped_vertices"])
    assert info["youngs_modulus"] == thinwall.materials()["pet"]["youngs_modulus"]
    assert "pet" in repr(model)


def test_thickness_accepts_units_and_arrays_and_refuses_zero(cylinder):
    mesh, thickness = cylinder
    assert thinwall.Model(mesh, thickness="0.5mm", E="3GPa", nu=0.4).info["min_thickness"] == pytest.approx(5e-4)
    with pytest.raises(thinwall.SingularModelError, match="thickness"):
        thinwall.Model(mesh, thickness=0.0)
    bad = np.array(thickness)
    bad[3] = -1.0
    with pytest.raises(thinwall.InvalidArgumentError, match=r"thickness_field\[3\]"):
        thinwall.Model(mesh, thickness=bad)
    with pytest.raises(ValueError, match="one value per vertex"):
        thinwall.Model(mesh, thickness=thickness[:-1])
    with pytest.raises(thinwall.InvalidArgumentError, match="unknown material"):
        thinwall.Model(mesh, material="cheese")


def test_coupling_is_symmetric_positive_definite_and_matches_solve(model):
    mesh = model.mesh
    ids = [side_vertex(mesh, 0.05, a) for a in (0.0, 1.0, 3.1)]
    c, g = model.coupling(ids, block=True)
    assert np.abs(c - c.T).max() <= 1e-10 * np.abs(c).max()
    assert np.abs(g - g.T).max() <= 1e-10 * np.abs(g).max()
    assert np.all(np.linalg.eigvalsh(c) > 0)
    d = -np.asarray(mesh.normals)[ids]
    u = model.solve([ids[1]], [d[1]])
    np.testing.assert_allclose(u[ids], (g[:, 3:6] @ d[1]).reshape(3, 3), rtol=0, atol=1e-9 * np.abs(g).max())
    np.testing.assert_allclose(np.einsum("ij,ij->i", d, u[ids]), c[:, 1], rtol=0, atol=1e-9 * np.abs(c).max())


def test_free_fixture_gives_finite_displacements_without_rigid_motion(cylinder):
    mesh, thickness = cylinder
    free = thinwall.Model(mesh, thickness=thickness, fixture="free")
    x, y = side_vertex(mesh, 0.05, 0.0), side_vertex(mesh, 0.05, np.pi)
    n = np.asarray(mesh.normals)
    u = free.solve([x, y], [-n[x], -n[y]])
    assert np.all(np.isfinite(u))
    assert np.dot(u[x] - u[y], n[x]) < 0  # the two points approach each other
    areas = np.asarray(mesh.areas)
    assert np.abs(areas @ u).max() / areas.sum() < 1e-9 * np.abs(u).max()


def pinch_stiffness(model, mesh, z, force=10.0):
    """s(x) = F / |u_x| under the paired pinch at the wall vertex nearest height z."""
    x = side_vertex(mesh, z)
    y = int(mesh.antipodes(pinch="auto").partner[x])
    assert y >= 0
    n = np.asarray(mesh.normals)
    u = model.solve([x, y], [-force * n[x], -force * n[y]])
    return force / np.linalg.norm(u[x])


def test_cup_rim_band_stiffens_rim_and_base_stiffens_lower_wall():
    plain_mesh, plain_t = shapes.cup(rim="none", resolution=48)
    band_mesh, band_t = shapes.cup(rim="band", resolution=48)
    plain, band = thinwall.Model(plain_mesh, thickness=plain_t), thinwall.Model(band_mesh, thickness=band_t)
    rim_plain, rim_band = pinch_stiffness(plain, plain_mesh, 0.095), pinch_stiffness(band, band_mesh, 0.095)
    assert rim_band > 1.5 * rim_plain, (rim_band, rim_plain)
    for model, mesh in ((plain, plain_mesh), (band, band_mesh)):
        assert pinch_stiffness(model, mesh, 0.01) > 2 * pinch_stiffness(model, mesh, 0.05)


def test_progress_bar_and_callable_cancellation(cylinder):
    mesh, thickness = cylinder
    stages = []
    with pytest.raises(thinwall.CancelledError):
        thinwall.Model(mesh, thickness=thickness, progress=lambda f, s: stages.append(s) or len(stages) >= 2)
    assert len(stages) == 2


@pytest.mark.parametrize("fixture", ["base", "free"])
def test_stiffness_map_entries_equal_the_paired_direct_solve(cylinder, fixture):
    mesh, thickness = cylinder
    model = thinwall.Model(mesh, thickness=thickness, fixture=fixture)
    smap = model.stiffness_map(force=10.0)
    partner = np.asarray(smap.antipode)
    n = np.asarray(mesh.normals)
    for z in (0.02, 0.05, 0.08):
        x = side_vertex(mesh, z)
        y = int(partner[x])
        assert y >= 0
        u = model.solve([x, y], [-10.0 * n[x], -10.0 * n[y]])
        assert smap.stiffness[x] == pytest.approx(10.0 / np.linalg.norm(u[x]), rel=1e-8)
        np.testing.assert_allclose(smap.displacement[x], u[x], rtol=0, atol=1e-8 * np.linalg.norm(u[x]))


def test_a_second_model_of_the_same_pattern_reuses_the_analysis_and_gives_the_fresh_map():
    """Issue 9: another material or thickness on the same mesh keeps the pattern, so the ordering
    and symbolic analysis of a live model are reused; the map equals a fresh model's to 1e-12
    relative. Another fixture changes the pattern and is analysed afresh."""
    import gc
    from thinwall.model import Model
    mesh, thickness = shapes.bottle(resolution=32)
    first = Model(mesh, material="pet", thickness=thickness)
    assert first.info["reused_analysis"] == 0
    second = Model(mesh, material="hdpe", thickness=1.5 * thickness)
    assert second.info["reused_analysis"] == 1
    assert Model(mesh, material="hdpe", fixture="free").info["reused_analysis"] == 0
    reused_map = second.stiffness_map()
    reused = {"antipode": reused_map.antipode.copy(), "stiffness": reused_map.stiffness.copy(),
              "compliance": reused_map.compliance.copy()}
    del first, second, reused_map  # a map computed in-process keeps its model (hands plan with it)
    gc.collect()
    fresh_model = Model(mesh, material="hdpe", thickness=1.5 * thickness)
    assert fresh_model.info["reused_analysis"] == 0, "nothing of the released models is kept"
    fresh = fresh_model.stiffness_map()
    free = np.isfinite(fresh.stiffness)
    assert np.array_equal(reused["antipode"], fresh.antipode)
    assert np.abs(reused["stiffness"][free] / fresh.stiffness[free] - 1).max() <= 1e-12
    assert np.abs(reused["compliance"] - fresh.compliance).max() <= 1e-12 * np.abs(fresh.compliance).max()


def test_material_none_with_E_is_a_custom_material(cylinder):
    mesh, thickness = cylinder
    m = thinwall.Model(mesh, material=None, thickness=thickness, E="2GPa", nu=0.3)
    assert m.material == "custom"
    assert m.info["youngs_modulus"] == pytest.approx(2e9)
    assert m.info["poisson_ratio"] == pytest.approx(0.3)
    with pytest.raises(ValueError, match="custom material"):
        thinwall.Model(mesh, material=None, thickness=thickness)
