"""Hostile input through Python and the CLI (issue 11), one test per class, each failing before
its fix: tracebacks become one-line errors, integers crossing ctypes are range-checked, values
are refused instead of replaced, JSON is JSON, outputs never replace special files, plugins are
chosen by name without running other libraries, and 8 threads on shared handles match one."""
import ctypes
import json
import os
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

import thinwall
from thinwall import _abi, ply, shapes
from thinwall.cli import main

ROOT = Path(__file__).resolve().parents[2]
TWO_TIP = ROOT / "grippers" / "two_tip" / "two_tip.urdf"
CC = shutil.which("cc") or shutil.which("gcc")
needs_cc = pytest.mark.skipif(CC is None, reason="no C compiler to build test plugins")


@pytest.fixture(scope="module")
def cylinder_map(tmp_path_factory):
    """A small PET cylinder (834 vertices): model, map and its saved .twmap."""
    mesh, thickness = shapes.cylinder(resolution=32)
    model = thinwall.Model(mesh, material="pet", thickness=thickness)
    smap = model.stiffness_map(force=10.0)
    path = tmp_path_factory.mktemp("map") / "cylinder.twmap"
    smap.save(path)
    return model, smap, path


def run_cli(argv, capsys):
    code = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_readme_import_then_shapes():
    out = subprocess.run([sys.executable, "-c", "import thinwall; m, t = thinwall.shapes.bottle(); "
                          "print(m.vertex_count)"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout) > 1000


def test_cleaning_that_leaves_no_face_is_a_mesh_error():
    code = ("import thinwall\ntry:\n    thinwall.Mesh([[0,0,0],[.01,0,0],[0,.01,0]], [[0,0,1]])\n"
            "except thinwall.MeshError as e:\n    print('refused:', e)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, f"crashed with {out.returncode}: {out.stderr[-300:]}"
    assert "refused:" in out.stdout and "no faces left" in out.stdout


def fnv1a64(data: bytes) -> int:
    h = 14695981039346656037
    for byte in data:
        h = ((h ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def test_twmap_arrays_are_validated_even_with_a_recomputed_checksum(cylinder_map, tmp_path):
    _, smap, path = cylinder_map
    data = bytearray(path.read_bytes())
    payload = data[32:]
    at = 0
    for _ in range(3):  # mesh hash, library version, provenance
        at += 8 + int.from_bytes(payload[at:at + 8], "little")
    nv, nf = len(smap.stiffness), smap.mesh.face_count
    stiffness = at + 16 + 24 * nv + 12 * nf
    partner = stiffness + 56 * nv
    free = int(np.flatnonzero(np.isfinite(smap.stiffness))[0])

    def load_with(offset, raw):
        changed = bytearray(payload)
        changed[offset:offset + len(raw)] = raw
        out = tmp_path / "changed.twmap"
        out.write_bytes(bytes(data[:24]) + fnv1a64(bytes(changed)).to_bytes(8, "little") + bytes(changed))
        return thinwall.StiffnessMap.load(out)

    with pytest.raises(thinwall.ParseError, match=f"vertex {free}: stiffness nan"):
        load_with(stiffness + 8 * free, np.float64(np.nan).tobytes())
    with pytest.raises(thinwall.ParseError, match=f"vertex {free}: is its own partner"):
        load_with(partner + 4 * free, np.int32(free).tobytes())


def test_kinematic_trees_with_two_parents_or_a_cycle_are_refused(tmp_path):
    links = "".join(f"<link name='{n}'/>" for n in "abc")
    joint = "<joint name='{}' type='fixed'><parent link='{}'/><child link='{}'/></joint>"
    for name, joints in (("two_parents", [("j1", "a", "b"), ("j2", "a", "c"), ("j3", "b", "c")]),
                         ("cycle", [("j1", "a", "b"), ("j2", "b", "c"), ("j3", "c", "b")])):
        urdf = tmp_path / f"{name}.urdf"
        urdf.write_text(f"<robot name='g'>{links}{''.join(joint.format(*j) for j in joints)}</robot>")
        with pytest.raises(thinwall.ParseError, match=name + ".urdf"):
            thinwall.Gripper.from_urdf(urdf)


def test_cli_errors_are_one_line_not_tracebacks(cylinder_map, capsys):
    _, _, path = cylinder_map
    code, _, err = run_cli(["rank", path, "--contacts", "gripper"], capsys)
    assert code == 1 and "needs the gripper" in err and "Traceback" not in err
    code, _, err = run_cli(["demo", "--resolution", "10000000"], capsys)
    assert code == 1 and "exceeds the limit" in err
    code, _, err = run_cli(["stiffness", "builtin:bottle", "--target-edge", "1e-9", "-o", "x.twmap"], capsys)
    assert code == 1 and "finer than the built-in" in err


def test_integers_crossing_ctypes_are_range_checked(cylinder_map):
    _, smap, _ = cylinder_map
    with pytest.raises(thinwall.InvalidArgumentError, match="outside the range"):
        thinwall.rank_point_contacts(smap, top=2**32 + 1)  # wrapped to 1 grasp before
    o = _abi.options(_abi.MeshOptions, thinwall._abi.lib.tw_mesh_options_default)
    with pytest.raises(thinwall.InvalidArgumentError, match="remesh_iterations"):
        o.remesh_iterations = -2**40
    with pytest.raises(thinwall.InvalidArgumentError):
        thinwall._abi.lib.tw_status_name(2**63)


def test_physics_values_are_refused_not_replaced():
    mesh, thickness = shapes.cylinder(resolution=32)
    with pytest.raises(ValueError, match="nu must lie in"):
        thinwall.Model(mesh, thickness=thickness, E=2.7e9, nu=-1)
    o = _abi.options(_abi.ModelOptions, thinwall._abi.lib.tw_model_options_default)
    o.youngs_modulus, o.poisson_ratio = 2.7e9, -0.5
    out = ctypes.c_void_p()
    with pytest.raises(thinwall.InvalidArgumentError, match="poisson_ratio"):
        thinwall._abi.lib.tw_model_create(mesh.handle, ctypes.byref(o), _abi.PROGRESS_FN(), None,
                                          ctypes.byref(out))


def test_huge_directions_are_normalised_without_overflow(cylinder_map):
    model, _, _ = cylinder_map
    ids = [10, 400]
    plain = model.coupling(ids, directions=[[1, 1, 0], [0, 1, 1]])
    huge = model.coupling(ids, directions=[[1e200, 1e200, 0], [0, 1e-200, 1e-200]])
    assert np.abs(plain).max() > 0
    np.testing.assert_allclose(huge, plain, rtol=1e-12)


def test_json_output_is_strict_json(cylinder_map, tmp_path, capsys):
    _, _, path = cylinder_map
    out = tmp_path / "grasps.json"
    code, _, err = run_cli(["rank", path, "--top", "3", "--friction", "0", "--all", "--json", out], capsys)
    assert code == 0, err
    json.loads(out.read_text(), parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))
    summary = tmp_path / "summary.json"
    code, _, err = run_cli(["stiffness", "builtin:cylinder", "--quiet", "-o", tmp_path / "c.twmap",
                            "--json", summary], capsys)
    assert code == 0, err
    document = json.loads(summary.read_text(), parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))
    assert document["stiffness"]["max"] is None or np.isfinite(document["stiffness"]["max"])
    # A continuous joint's limits are infinite: printed as null (they were -Infinity / Infinity).
    urdf = (ROOT / "grippers" / "parallel_pad" / "parallel_pad.urdf").read_text().replace(
        '<link name="tcp"/>', '<link name="tcp"/><link name="wrist"/><joint name="wrist_joint" '
        'type="continuous"><parent link="palm"/><child link="wrist"/><axis xyz="0 0 1"/></joint>')
    (tmp_path / "wrist.urdf").write_text(urdf)
    code, printed, _ = run_cli(["gripper", tmp_path / "wrist.urdf", "--json"], capsys)
    assert code == 0
    joints = json.loads(printed, parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))["joints"]
    assert [j["lower"] for j in joints if j["name"] == "wrist_joint"] == [None]


def test_outputs_never_replace_symlinks_or_special_files(cylinder_map, tmp_path, capsys):
    from thinwall import _files
    _, smap, path = cylinder_map
    target = tmp_path / "precious.txt"
    target.write_text("keep")
    link = tmp_path / "link.twmap"
    link.symlink_to(target)
    with pytest.raises(thinwall.ThinwallIOError, match="symbolic link"):
        smap.save(link)
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    code, _, err = run_cli(["rank", path, "--top", "1", "--json", fifo], capsys)
    assert code == 1 and "FIFO" in err
    png = tmp_path / "figure.png"
    png.symlink_to(target)
    with pytest.raises(thinwall.ThinwallIOError):
        _files.save_figure(None, png, 50)
    assert link.is_symlink() and png.is_symlink() and target.read_text() == "keep"
    assert os.path.exists(fifo) and not os.path.isfile(fifo)


def test_failed_writes_leave_no_temporary(tmp_path):
    from thinwall import _files
    def fail(out):
        out.write(b"half")
        raise RuntimeError("disk full")
    with pytest.raises(RuntimeError):
        _files.write_atomically(tmp_path / "out.ply", fail)
    with pytest.raises(ValueError):  # a bad property name after the target was chosen
        ply.write_ply(tmp_path / "bad.ply", np.zeros((3, 3)), [[0, 1, 2]],
                               properties={"not an identifier": [1, 2, 3]})
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_special_files_are_refused_by_type(tmp_path):
    fifo = tmp_path / "pipe.twmap"
    os.mkfifo(fifo)
    with pytest.raises(thinwall.ThinwallIOError, match="FIFO"):
        thinwall.StiffnessMap.load(fifo)
    with pytest.raises(thinwall.ThinwallIOError, match="directory"):
        thinwall.StiffnessMap.load(tmp_path)


def test_unbounded_plan_parameters_are_refused(cylinder_map):
    _, smap, _ = cylinder_map
    g = thinwall.Gripper.from_urdf(TWO_TIP)
    with pytest.raises(thinwall.InvalidArgumentError, match="approach_step"):
        thinwall.plan(smap, g, approach_step=1e-12, max_pairs=1)
    with pytest.raises(thinwall.InvalidArgumentError, match="approach_distance"):
        thinwall.plan(smap, g, approach_distance=1e9, max_pairs=1)


def test_urdf_problems_are_parse_errors(tmp_path):
    latin1 = tmp_path / "latin1.urdf"
    latin1.write_bytes(b"<robot name='g'><link name='caf\xe9'/></robot>")
    with pytest.raises(thinwall.ParseError, match="UTF-8"):
        thinwall.Gripper.from_urdf(latin1)
    zero = tmp_path / "zero.gripper.json"
    config = json.loads((ROOT / "grippers" / "two_tip" / "two_tip.gripper.json").read_text())
    pads = config.get("pads")
    if pads is None:
        pytest.skip("two_tip's override file has no pads to break")
    pads[0]["normal"] = [0, 0, 0]
    zero.write_text(json.dumps(config))
    with pytest.raises(thinwall.ParseError, match="zero vector"):
        thinwall.Gripper.from_urdf(TWO_TIP, config=zero)


def build_plugin(source_text, name, folder):
    source = folder / f"{name}.c"
    source.write_text(source_text)
    out = folder / f"{name}.so"
    subprocess.run([CC, "-shared", "-fPIC", "-O1", f"-I{ROOT / 'libthinwall' / 'include'}", "-o", str(out),
                    str(source)], check=True, capture_output=True)
    return out


PLUGIN = r"""
#include <stdio.h>
#include <string.h>
#include "thinwall/plugin.h"
%(extra)s
static int create(const char* c, void** s, char* m, size_t n) { *s = NULL; return 0; }
static void destroy(void* s) {}
static int patch(void* s, const tw_contact_query* q, tw_contact_result* r) {
  for (int i = 0; i < q->point_count; ++i) r->weights[i] = i == 0;
  r->overlap = 1; r->normal[0] = 0; r->normal[1] = 0; r->normal[2] = 1; r->area = 0;
  %(answer)s
  return %(status)s;
}
static const tw_contact_plugin table = {TW_PLUGIN_ABI_VERSION, sizeof(tw_contact_plugin), "%(name)s",
                                        "test", create, destroy, patch};
TW_PLUGIN_EXPORT const tw_contact_plugin* tw_plugin_entry(uint32_t host) { return &table; }
"""


def plugin_source(name, answer="", status="0", extra=""):
    return PLUGIN % {"name": name, "answer": answer, "status": status, "extra": extra}


def one_patch(path):
    from test_plugins import load, pad_pose, patch, plane
    plugin = load(path)
    points, normals, areas, centre = plane()
    try:
        return patch(plugin, points, normals, areas, pad_pose(), 0.02, 0.02, index=centre)
    finally:
        thinwall._abi.lib.tw_plugin_release(plugin)


@needs_cc
@pytest.mark.parametrize("answer, says", [
    ("r->normal[2] = 0;", "length 0"),
    ("r->normal[2] = 0.0 / 0.0;", "length -?nan"),
    ("r->area = -1;", "patch area -1"),
])
def test_plugin_answers_are_validated(tmp_path, answer, says):
    path = build_plugin(plugin_source("bad", answer), "bad", tmp_path)
    with pytest.raises(thinwall.PluginError, match=says):
        one_patch(path)


@needs_cc
def test_plugin_message_without_nul_is_cut_at_the_buffer(tmp_path):
    path = build_plugin(plugin_source("loud", "memset(r->message, 'x', sizeof r->message);", "1"),
                        "loud", tmp_path)
    with pytest.raises(thinwall.PluginError) as error:
        one_patch(path)
    assert str(error.value).count("x" * 255) == 1 and "x" * 256 not in str(error.value)


@needs_cc
def test_plugin_by_name_runs_no_other_library_and_shadowing_is_reported(tmp_path, monkeypatch):
    marker = tmp_path / "constructor_ran"
    noisy = plugin_source("noisy", extra='__attribute__((constructor)) static void ran(void) '
                          '{ FILE* f = fopen("%s", "w"); if (f) fclose(f); }' % marker)
    build_plugin(noisy, "noisy", tmp_path)
    build_plugin(plugin_source("flat_pad"), "aaa_second_flat_pad", tmp_path)
    monkeypatch.setenv("THINWALL_PLUGIN_PATH", str(tmp_path))
    handle = ctypes.c_void_p()
    thinwall._abi.lib.tw_plugin_load(b"flat_pad", ctypes.byref(handle))
    info = _abi.out_struct(_abi.PluginInfo)
    thinwall._abi.lib.tw_plugin_get_info(handle, ctypes.byref(info))
    assert "thinwall-plugins" in info.path.decode()  # the shipped one, found by its file name
    thinwall._abi.lib.tw_plugin_release(handle)
    assert not marker.exists(), "resolving flat_pad ran another library's constructor"
    records = {Path(r.path).name: r for r in thinwall.plugins()}
    assert "shadowed" in records["aaa_second_flat_pad.so"].refusal


def test_cli_plugins_fails_on_a_refused_given_path(capsys):
    code, out, err = run_cli(["plugins", "/nonexistent.so"], capsys)
    assert code == 1 and "refused" in out and "error" in err


def test_eight_threads_on_shared_handles_match_one(cylinder_map):
    """Every public operation on the same handles from 8 threads at once equals one thread's."""
    model, smap, path = cylinder_map
    mesh = smap.mesh
    gripper = thinwall.Gripper.from_urdf(TWO_TIP)

    def everything():
        return {
            "antipodes": mesh.antipodes().partner.copy(),
            "neighbours": mesh.neighbours(0.01).counts().copy(),
            "solve": model.solve([5, 300], [[0, 0, -1], [0, 0, 1]]),
            "coupling": model.coupling([5, 300]),
            "scores": thinwall.score_maps(smap, force=10.0)["S_G"].copy(),
            "rank": [g.S_G for g in thinwall.rank_point_contacts(smap, top=5)],
            "plan": [g.S_G for g in thinwall.plan(smap, gripper, top=3, max_pairs=20, threads=1)],
            "pose": gripper.tcp(0.05),
            "collides": gripper.collides(mesh, np.eye(4), 0.05),
            "load": thinwall.StiffnessMap.load(path).stiffness.copy(),
        }

    reference = everything()
    results, failures = [None] * 8, []

    def worker(i):
        try:
            results[i] = everything()
        except Exception as exc:  # reported below with the thread number
            failures.append((i, exc))

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not failures
    for result in results:
        for key, value in reference.items():
            np.testing.assert_array_equal(np.asarray(result[key]), np.asarray(value), err_msg=key)
