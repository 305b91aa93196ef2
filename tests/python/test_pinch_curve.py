"""thinwall.PinchCurve (tw_model_pinch_curve): the small-load slope equals the linear map's s(x)
to 1e-6, refusals of bad input, cancellation, and the containers of issue 14 (plain and banded
cup rims, bottle mid-body), whose curves the test prints."""
import numpy as np
import pytest

import thinwall
from thinwall import shapes
from thinwall.model import Model

DELTA_MAX = 5e-3  # the paper's delta_max, m


@pytest.fixture(scope="module")
def cylinder_model():
    mesh, thickness = shapes.cylinder(resolution=32)
    return Model(mesh, thickness=thickness)


def _mid_vertex(model, height):
    """A paired vertex on the wall nearest the given height."""
    v = np.asarray(model.mesh.vertices)
    n = np.asarray(model.mesh.normals)
    wall = np.abs(n[:, 2]) < 0.2
    candidates = np.where(wall)[0]
    return int(candidates[np.argmin(np.abs(v[candidates, 2] - height))])


def test_small_load_slope_equals_the_linear_map_stiffness_to_1e_6(cylinder_model):
    """The secant F / |u_x| of the nonlinear curve at F and 2F (1 mN, 2 mN) extrapolated to F = 0
    (Richardson: the first-order nonlinear term cancels) equals the map's s(x) to 1e-6."""
    smap = cylinder_model.stiffness_map(force=10.0)
    x = _mid_vertex(cylinder_model, 0.05)
    secants = []
    for force in (1e-3, 2e-3):
        curve = cylinder_model.pinch_curve(x, force_max=force, steps=1)
        assert curve.completed, curve.notes
        assert curve.linear_stiffness == pytest.approx(smap.stiffness[x], rel=1e-9)
        secants.append(curve.force[-1] / curve.deflection[-1])
    slope = 2 * secants[0] - secants[1]
    assert abs(slope / smap.stiffness[x] - 1) < 1e-6, (secants, smap.stiffness[x])


def test_bad_input_is_refused_with_a_clear_error(cylinder_model):
    nv = cylinder_model.mesh.vertex_count
    with pytest.raises(thinwall.InvalidArgumentError, match="vertex"):
        cylinder_model.pinch_curve(nv)
    with pytest.raises(thinwall.InvalidArgumentError, match="force_max"):
        cylinder_model.pinch_curve(0, force_max=-1.0)
    with pytest.raises(thinwall.InvalidArgumentError, match="partner"):
        cylinder_model.pinch_curve(_mid_vertex(cylinder_model, 0.05), partner=nv + 3)
    clamped = int(np.argmin(np.asarray(cylinder_model.mesh.vertices)[:, 2]))
    with pytest.raises(thinwall.InvalidArgumentError, match="clamped"):
        cylinder_model.pinch_curve(clamped)


def test_a_progress_callback_cancels(cylinder_model):
    with pytest.raises(thinwall.CancelledError):
        cylinder_model.pinch_curve(_mid_vertex(cylinder_model, 0.05), progress=lambda f, s: f > 0.2)


def _print_curve(name, curve):
    print(f"\n{name}: vertex {curve.vertex}, linear s(x) {curve.linear_stiffness:.1f} N/m, "
          f"critical {curve.critical} at {curve.critical_force} N, half stiffness at "
          f"{curve.half_stiffness_force} N / {curve.half_stiffness_deflection} m, "
          f"{curve.factorizations} factorizations, {curve.cutbacks} cut-backs")
    for f, d in zip(curve.force, curve.deflection):
        print(f"  F {f:7.3f} N  |u_x| {1e3 * d:7.3f} mm  linear {1e3 * f / curve.linear_stiffness:7.3f} mm")


def _tangents(curve):
    """Segment tangents dF/d|u_x| (N/m) at the segment mid-deflections, on the rising branch."""
    f, d = np.asarray(curve.force), np.asarray(curve.deflection)
    rising = np.diff(f) > 0
    return ((d[1:] + d[:-1]) / 2)[rising], (np.diff(f) / np.diff(d))[rising]


def _rim_curve(rim):
    """The pinch curve at the rim (the free top edge) of the built-in cup at resolution 48: the
    10 mm band of rim='band' then spans three vertex rows (at resolution 32 only two, and the
    band is under-resolved: its faces straddling the band's edge average thick and thin)."""
    mesh, thickness = shapes.cup(rim=rim, resolution=48)
    model = Model(mesh, thickness=thickness)
    curve = model.pinch_curve(_mid_vertex(model, 0.1), force_max=10.0, steps=20,
                              max_deflection=2 * DELTA_MAX)
    _print_curve(f"cup ({rim}) rim", curve)
    return curve


def test_validation_plain_cup_rim_shows_a_limit_point_or_halved_tangent_below_10_n():
    """Issue 14: the plain cup's rim pinch (PET, 0.35 mm) has a limit point or a tangent halved
    below 10 N (measured at resolution 48: tangent halved at 0.56 N, no limit point before 10 mm)."""
    plain = _rim_curve("none")
    assert (plain.critical == "limit" and plain.critical_force < 10) or \
        (plain.half_stiffness_force is not None and plain.half_stiffness_force < 10)


def test_validation_banded_cup_rim_keeps_over_half_its_tangent_and_no_limit_to_10_n():
    """Issue 14: the banded cup's rim (3x the wall over the top 10 mm) has neither a critical point
    nor a halved tangent up to 10 N (measured: the smallest tangent is 0.52 of the initial one at
    resolution 48, 0.55 at 64; 0.48 at the under-resolved 32)."""
    band = _rim_curve("band")
    assert band.completed, band.notes
    assert band.critical is None, (band.critical, band.critical_force)
    assert band.half_stiffness_force is None, band.half_stiffness_force
    _, k = _tangents(band)
    print(f"banded rim: smallest tangent {k.min() / band.linear_stiffness:.3f} of the initial")


# The CalculiX model of a PET bottle (0.35 mm wall, 80 mm across, E 2.7 GPa, NLGEOM),
# pinched at mid-body: 3.7 mm at 5 N (1.35 mm linear), delta_max reached near 6.7 N.
CALCULIX_BOTTLE = {"deflection_at_5n": 3.7e-3, "force_at_delta_max": 6.7}


def test_validation_bottle_mid_body_stiffens_before_delta_max_and_matches_calculix_within_5_percent():
    """Issue 14: the bottle's mid-body tangent, after its initial softening, rises again before
    delta_max (at delta_max at least 1.3x its minimum: the section ovalises and the membrane takes
    the load), and the curve matches the CalculiX figures within 5 %. The bottle is the built-in
    one at the CalculiX diameter (radius 40 mm), resolution 32 (measured: 3.60 mm at 5 N, delta_max
    at 6.84 N; at resolution 48: 3.69 mm, 6.55 N)."""
    mesh, thickness = shapes.bottle(radius=0.04, resolution=32)
    model = Model(mesh, thickness=thickness)
    curve = model.pinch_curve(_mid_vertex(model, 0.07), force_max=10.0, steps=20,
                              max_deflection=1.2 * DELTA_MAX)
    _print_curve("bottle mid-body", curve)
    at_5n, at_delta = curve.deflection_at(5.0), curve.force_at(DELTA_MAX)
    where, k = _tangents(curve)
    before = where < DELTA_MAX
    k_min, k_at_delta = k[before].min(), k[before][-1]
    print(f"bottle: {1e3 * at_5n:.2f} mm at 5 N (CalculiX 3.7 mm; linear {5e3 / curve.linear_stiffness:.2f} mm, "
          f"CalculiX 1.35 mm), delta_max at {at_delta:.2f} N (CalculiX 6.7 N); tangent at delta_max "
          f"{k_at_delta:.0f} N/m = {k_at_delta / k_min:.2f} x its minimum {k_min:.0f} N/m")
    limit_before = curve.critical == "limit" and curve.critical_deflection < DELTA_MAX
    assert limit_before or k_at_delta >= 1.3 * k_min
    assert at_5n == pytest.approx(CALCULIX_BOTTLE["deflection_at_5n"], rel=0.05)
    assert at_delta == pytest.approx(CALCULIX_BOTTLE["force_at_delta_max"], rel=0.05)


def test_nonlinear_force_window_of_the_top_grasps_uses_the_curve(cylinder_model):
    """rank_point_contacts with the model: the first nonlinear_top grasps carry their pinch curve,
    force_max = min(force at delta_max on the curve, first limit force), and order 2 S_d from the
    curve's deflection at F_G; the others keep the linear window."""
    smap = cylinder_model.stiffness_map(force=10.0)
    linear = thinwall.rank_point_contacts(smap, force=10.0, top=4)
    grasps = thinwall.rank_point_contacts(smap, force=10.0, top=4, model=cylinder_model,
                                          nonlinear_top=2, order=2)
    assert [g.nonlinear for g in grasps] == [True, True, False, False]
    for g, lin in zip(grasps[:2], linear[:2]):
        c = g.curve
        assert c is not None and c.vertex == g.vertices[0] and c.partner == g.vertices[1]
        at_delta = c.force_at(DELTA_MAX)
        expected = min(at_delta if at_delta is not None else np.inf, g.limit_force)
        if at_delta is not None:
            assert g.force_max == pytest.approx(expected, rel=1e-12)
        assert g.force_max_linear == pytest.approx(lin.force_max, rel=1e-12)
        assert g.buckles_below_grip_force == (g.limit_force < g.force)
        assert g.deformation == pytest.approx(c.deflection_at(g.force), rel=1e-9)
        print(f"\ngrasp at vertices {g.vertices}: window upper end {g.force_max:.2f} N nonlinear, "
              f"{lin.force_max:.2f} N linear; |u| at F_G {1e3 * g.deformation:.2f} mm nonlinear, "
              f"{1e3 * lin.deformation:.2f} mm linear; S_d {g.S_d:.3f} vs {lin.S_d:.3f}")
    assert grasps[2].curve is None and grasps[2].force_max == linear[2].force_max


def _elastica_tip(load_parameter, follower):
    """Tip (x, w) / L of the inextensible elastica EI theta'' = -F cos(theta - beta), clamped at
    s = 0, force F at s = L normal to beta (0: dead, along w; the tip angle: a follower), for
    F L^2 / EI = load_parameter: RK4 from the tip (theta(L) = tip, theta'(L) = 0), the tip
    angle by bisection so that theta(0) = 0."""
    steps, h = 4000, 1.0 / 4000

    def shoot(tip):
        beta = tip if follower else 0.0
        rhs = lambda th, dth: np.array([dth, -load_parameter * np.cos(th - beta)])
        y, x, w = np.array([tip, 0.0]), 0.0, 0.0
        for _ in range(steps):
            x, w = x + h * np.cos(y[0]), w + h * np.sin(y[0])
            k1 = rhs(*y)
            k2 = rhs(*(y - h / 2 * k1))
            k3 = rhs(*(y - h / 2 * k2))
            k4 = rhs(*(y - h * k3))
            y = y - h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return y[0], x, w

    lo, hi = 0.0, 3.0
    for _ in range(50):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if shoot(mid)[0] > 0 else (mid, hi)
    _, x, w = shoot((lo + hi) / 2)
    return x, w


def test_validation_follower_pinch_of_a_clamped_strip_matches_the_elastica_within_2_percent():
    """follower=True against a reference: a strip (L 0.12, b 0.01, h 1 mm, E 1.2 GPa, nu 0, 16 x 1
    cells) clamped at its base, pinch_curve at the two tip corners (both normals alike: a tip
    force 2F normal to the strip) to F L^2 / EI = 3. The tip's |u| follows the elastica of a
    follower force with follower=True and of a dead force without, each within 2 % of L; at
    small load the two agree to 1e-6 (the rotation is then ~1e-7)."""
    length, width, h, e = 0.12, 0.01, 1e-3, 1.2e9
    ei = e * width * h ** 3 / 12
    rows = 16
    vertices = [(x, 0.0, length * j / rows) for j in range(rows + 1) for x in (-width / 2, width / 2)]
    faces = []
    for j in range(rows):
        a = 2 * j
        faces += [(a, a + 1, a + 3), (a, a + 3, a + 2)]
    model = Model(thinwall.Mesh(np.array(vertices), np.array(faces)), material=None, E=e, nu=0.0,
                  thickness=h)
    tip, partner = 2 * rows, 2 * rows + 1
    total = 3 * ei / length ** 2
    for follower in (False, True):
        small = model.pinch_curve(tip, partner=partner, force_max=1e-6 * total / 2, steps=1,
                                  follower=follower)
        assert small.deflection[-1] * small.linear_stiffness / small.force[-1] == pytest.approx(1, abs=1e-6)
        curve = model.pinch_curve(tip, partner=partner, force_max=total / 2, steps=60, follower=follower)
        assert curve.completed, curve.notes
        x, w = _elastica_tip(3.0, follower)
        reference = length * np.hypot(1 - x, w)
        print(f"\n{'follower' if follower else 'dead'} tip force: |u| {curve.deflection[-1]:.5f} m, "
              f"elastica {reference:.5f} m ({len(curve.force)} points, {curve.factorizations} factorizations)")
        assert abs(curve.deflection[-1] - reference) < 0.02 * length
