"""thinwall.StiffnessMap: arrays and flags, selected inversion vs blocked solves, .twmap round
trip and refusals, maps from arrays, PLY export, cancellation, and the cup of issue 3 (a thick
rim band stiffens the rim; the clamped base stiffens the wall near it)."""
import json

import numpy as np
import pytest

import thinwall
from thinwall import shapes
from thinwall.model import Model
from thinwall.ply import read_ply_header
from thinwall.stiffness_map import CLAMPED, PAIRED, SINGLE, StiffnessMap


@pytest.fixture(scope="module")
def model():
    mesh, thickness = shapes.cylinder(resolution=32)
    return Model(mesh, thickness=thickness)


@pytest.fixture(scope="module")
def smap(model):
    return model.stiffness_map(force=10.0)


def test_arrays_have_the_documented_shapes_and_flags(smap):
    nv = smap.mesh.vertex_count
    assert smap.stiffness.shape == (nv,)
    assert smap.displacement.shape == smap.partner_displacement.shape == (nv, 3)
    assert smap.compliance.shape == (nv, 3, 3)
    assert smap.antipode.shape == smap.rule.shape == smap.flags.shape == (nv,)
    assert smap.force == 10.0
    clamped = (smap.flags & CLAMPED) != 0
    z = np.asarray(smap.mesh.vertices)[:, 2]
    assert np.array_equal(clamped, z < 1e-9), "the base disc (z = 0) is exactly the clamped set"
    assert np.all(np.isinf(smap.stiffness[clamped]))
    assert np.all(smap.displacement[clamped] == 0)
    free = ~clamped
    assert np.all(smap.flags[free] == PAIRED), "a closed cylinder gives every free vertex an antipode"
    s = smap.stiffness[free]
    assert np.all(np.isfinite(s) & (s > 0))
    np.testing.assert_allclose(s, 10.0 / np.linalg.norm(smap.displacement[free], axis=1), rtol=1e-12)
    g = smap.compliance[free]
    np.testing.assert_allclose(g, np.transpose(g, (0, 2, 1)), atol=1e-12 * np.abs(g).max())
    assert not smap.stiffness.flags.writeable


def test_stiffness_is_independent_of_the_force(model, smap):
    """Linear model: s = F / |u| does not depend on F; u scales with it."""
    other = model.stiffness_map(force="25N")
    np.testing.assert_allclose(other.stiffness, smap.stiffness, rtol=1e-12)
    np.testing.assert_allclose(other.displacement, 2.5 * smap.displacement, rtol=1e-12, atol=0)


def test_selected_inversion_and_blocked_solves_agree_to_1e8(model, smap):
    reference = StiffnessMap.compute(model, method="blocked_solves", block_size=24)
    free = np.isfinite(smap.stiffness)
    for name in ("stiffness", "displacement", "partner_displacement", "compliance"):
        a, b = getattr(smap, name)[free], getattr(reference, name)[free]
        assert np.abs(a - b).max() <= 1e-8 * np.abs(b).max(), name
    assert smap.provenance["method"] == "selected_inversion"
    assert reference.provenance["method"] == "blocked_solves"


@pytest.mark.parametrize("fixture", ["base", "free"])
def test_vertices_without_antipode_get_a_single_load_on_both_paths(fixture):
    """An open cup pinched strictly along -n: the rays from the top of the flared wall escape, so
    those vertices are SINGLE (loaded against the fixture, or by inertia relief when free)."""
    mesh, thickness = shapes.cup(rim="none", resolution=32)
    model = Model(mesh, thickness=thickness, pinch="normal", fixture=fixture)
    fast, reference = model.stiffness_map(), StiffnessMap.compute(model, method="blocked_solves")
    single = fast.flags == SINGLE
    assert single.sum() >= 20
    assert np.all(fast.antipode[single] == -1) and np.all(fast.partner_displacement[single] == 0)
    assert np.all(np.isfinite(fast.stiffness[single]) & (fast.stiffness[single] > 0))
    free = np.isfinite(fast.stiffness)
    assert np.abs(fast.stiffness[free] - reference.stiffness[free]).max() <= \
        1e-8 * np.abs(reference.stiffness[free]).max()


def test_provenance_names_model_and_map(smap):
    p = smap.provenance
    assert p["material"] == "pet" and p["fixture"] == "base" and p["force"] == 10.0
    assert p["mesh_hash"] == smap.mesh.hash


def test_save_and_load_round_trip_exactly(smap, tmp_path):
    path = tmp_path / "cylinder.twmap"
    smap.save(path)
    loaded = StiffnessMap.load(path)
    for name in ("stiffness", "displacement", "partner_displacement", "compliance", "antipode",
                 "rule", "flags"):
        assert np.array_equal(getattr(loaded, name), getattr(smap, name)), name
    assert loaded.force == smap.force and loaded.provenance == smap.provenance
    assert loaded.mesh.hash == smap.mesh.hash
    assert np.array_equal(loaded.mesh.normals, smap.mesh.normals)


def test_damaged_or_missing_files_are_refused(smap, tmp_path):
    path = tmp_path / "map.twmap"
    smap.save(path)
    data = bytearray(path.read_bytes())
    data[-50] ^= 0xFF
    corrupt = tmp_path / "corrupt.twmap"
    corrupt.write_bytes(bytes(data))
    with pytest.raises(thinwall.ParseError, match="checksum"):
        StiffnessMap.load(corrupt)
    truncated = tmp_path / "truncated.twmap"
    truncated.write_bytes(path.read_bytes()[:1000])
    with pytest.raises(thinwall.ParseError, match="truncated"):
        StiffnessMap.load(truncated)
    other = tmp_path / "mesh.twmap"
    other.write_bytes(b"solid not a map\n")
    with pytest.raises(thinwall.ParseError, match="magic"):
        StiffnessMap.load(other)
    with pytest.raises(thinwall.ThinwallIOError):
        StiffnessMap.load(tmp_path / "absent.twmap")
    with pytest.raises(thinwall.ThinwallIOError):
        smap.save(tmp_path / "missing folder" / "map.twmap")


def test_mesh_outlives_the_map_object(model):
    mesh = model.stiffness_map().mesh
    assert mesh.vertices.shape == (mesh.vertex_count, 3)  # the map handle is kept alive


def test_from_arrays_derives_displacement_and_compliance(smap):
    mesh = smap.mesh
    nv = mesh.vertex_count
    s = np.linspace(100.0, 200.0, nv)
    s[0] = np.inf
    partner = np.full(nv, -1)
    partner[1] = 2
    m = StiffnessMap.from_arrays(mesh, s, partner, force="5N")
    n = np.asarray(mesh.normals)
    assert m.flags[0] == CLAMPED and m.flags[1] == PAIRED and m.flags[3] == SINGLE
    np.testing.assert_allclose(m.displacement[3], -5.0 / s[3] * n[3], rtol=1e-14)
    np.testing.assert_allclose(m.compliance[3], np.outer(n[3], n[3]) / s[3], rtol=1e-14)
    np.testing.assert_allclose(m.partner_displacement[1], -5.0 / s[2] * n[2], rtol=1e-14)
    assert m.provenance["source"] == "arrays"
    bad = s.copy()
    bad[4] = -1
    with pytest.raises(thinwall.InvalidArgumentError, match=r"stiffness\[4\]"):
        StiffnessMap.from_arrays(mesh, bad)
    with pytest.raises(ValueError, match="one value per vertex"):
        StiffnessMap.from_arrays(mesh, s[:-1])


def test_to_ply_writes_colours_and_raw_values(smap, tmp_path):
    path = tmp_path / "map.ply"
    smap.to_ply(path)
    header = read_ply_header(path)
    assert f"element vertex {smap.mesh.vertex_count}" in header
    for prop in ("red", "green", "blue", "stiffness", "displacement", "antipode", "flags"):
        assert any(line.endswith(" " + prop) for line in header), prop


def test_progress_callable_can_cancel_and_its_exception_propagates(model):
    fractions = []
    model.stiffness_map(progress=lambda f, stage: fractions.append(f))
    assert fractions[-1] == 1.0 and fractions == sorted(fractions)
    with pytest.raises(thinwall.CancelledError):
        StiffnessMap.compute(model, progress=lambda f, stage: True)

    def explode(fraction, stage):
        raise KeyError("from the callback")
    with pytest.raises(KeyError, match="from the callback"):
        StiffnessMap.compute(model, progress=explode)
    with pytest.raises(ValueError, match="method"):
        StiffnessMap.compute(model, method="fastest")


def _median_stiffness(smap, z_low, z_high):
    """Median s over wall vertices (normal within 30 degrees of horizontal) with z in the range."""
    z = np.asarray(smap.mesh.vertices)[:, 2]
    wall = np.abs(np.asarray(smap.mesh.normals)[:, 2]) < 0.5
    s = smap.stiffness[wall & (z >= z_low) & (z <= z_high) & np.isfinite(smap.stiffness)]
    assert s.size >= 20, (z_low, z_high, s.size)
    return float(np.median(s))


def test_cup_rim_band_is_stiffer_at_the_rim_and_both_cups_are_stiffer_near_the_base():
    """Cup of issue 3 (height 100 mm, wall 0.35 mm, band 1.05 mm over the top 10 mm). Measured at
    resolution 48: rim medians 4340 N/m (band) vs 880 N/m (plain), a ratio of 4.9 — asserted >= 2;
    near the clamped base (z 5-15 mm) 1.0e4 N/m vs 4.3e3-5.0e3 N/m at mid-height (z 45-55 mm),
    a ratio of 2.0-2.4 — asserted >= 1.5 for both cups."""
    medians = {}
    for rim in ("none", "band"):
        mesh, thickness = shapes.cup(rim=rim, resolution=48)
        smap = Model(mesh, thickness=thickness).stiffness_map()
        height = float(np.asarray(mesh.vertices)[:, 2].max())
        medians[rim] = {"rim": _median_stiffness(smap, height - 0.005, height),
                        "mid": _median_stiffness(smap, 0.45 * height, 0.55 * height),
                        "base": _median_stiffness(smap, 0.005, 0.015)}
    assert medians["band"]["rim"] >= 2.0 * medians["none"]["rim"], medians
    for rim in ("none", "band"):
        assert medians[rim]["base"] >= 1.5 * medians[rim]["mid"], (rim, medians)


def test_summary_counts_flags(smap):
    summary = smap.summary()
    assert summary["paired"] + summary["single"] + summary["clamped"] == summary["vertices"]
    assert summary["stiffness"]["min"] <= summary["stiffness"]["median"] <= summary["stiffness"]["max"]
    json.dumps(summary)


def test_max_pinch_width_changes_only_the_pinches_wider_than_it(tmp_path):
    """A tall bottle (0.4 m: its cap and shoulder pair through the body farther than 0.15 m): with
    max_pinch_width 0.15 m each such vertex gets the horizontal partner (within 0.15 m) or none
    (SINGLE); every other vertex keeps its partner, and its map values equal the unlimited map's
    to 1e-10 relative (the compliance blocks do not depend on which other pairs are in the pattern)."""
    import math
    mesh, thickness = shapes.bottle(height=0.4, resolution=32)
    unlimited = Model(mesh, thickness=thickness, max_pinch_width=math.inf)
    limited = Model(mesh, thickness=thickness, max_pinch_width="150mm")
    wide, narrow = mesh.antipodes(max_pinch_width=math.inf), mesh.antipodes(max_pinch_width=0.15)
    a, b = unlimited.stiffness_map(), limited.stiffness_map()
    assert np.array_equal(a.antipode, wide.partner) and np.array_equal(b.antipode, narrow.partner)

    too_wide = wide.distance > 0.15
    assert too_wide.sum() >= 10, "the test object must have pinches wider than the limit"
    horizontal = b.rule[too_wide] == 2
    assert np.all(narrow.distance[too_wide][horizontal] <= 0.15)
    single = b.rule[too_wide] == 0
    assert np.all(horizontal | single)
    free = (b.flags[too_wide] & CLAMPED) == 0
    assert np.all((b.flags[too_wide][single & free] & SINGLE) != 0)
    assert horizontal.any() and single.any(), (horizontal.sum(), single.sum())

    same = (a.antipode == b.antipode) & ~too_wide & ((a.flags & CLAMPED) == 0)
    assert same.sum() > 0.5 * mesh.vertex_count
    assert np.array_equal(a.rule[same], b.rule[same])
    relative = np.abs(b.stiffness[same] - a.stiffness[same]) / a.stiffness[same]
    assert relative.max() <= 1e-10, relative.max()
    scale = np.abs(a.displacement[same]).max()
    assert np.abs(b.displacement[same] - a.displacement[same]).max() <= 1e-10 * scale
    assert np.abs(b.partner_displacement[same] - a.partner_displacement[same]).max() <= 1e-10 * scale
    assert b.provenance["antipodes"]["max_pinch_width"] == 0.15
    b.save(tmp_path / "limited.twmap")
    assert StiffnessMap.load(tmp_path / "limited.twmap").provenance["antipodes"]["max_pinch_width"] == 0.15
    assert a.provenance["antipodes"]["max_pinch_width"] is None, "no limit is recorded as null"
    assert ((b.flags & PAIRED) != 0).sum() < ((a.flags & PAIRED) != 0).sum()


def test_max_pinch_width_is_checked():
    mesh, thickness = shapes.cylinder(resolution=32)
    for bad in (0.0, -0.1, float("nan")):
        with pytest.raises(thinwall.InvalidArgumentError, match="max_pinch_width"):
            Model(mesh, thickness=thickness, max_pinch_width=bad)
        with pytest.raises(thinwall.InvalidArgumentError, match="max_pinch_width"):
            mesh.antipodes(max_pinch_width=bad)
