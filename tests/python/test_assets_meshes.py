"""Every object mesh in ../shared/assets/objects and every mesh a gripper URDF references loads
(with the URDF's scale) or is refused with a message saying why. Prints a table (pytest -s)."""
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import thinwall
from thinwall import Mesh

ASSETS = (Path(__file__).resolve().parents[2].parent / "shared" / "assets").resolve()  # ../shared may be a link
pytestmark = pytest.mark.skipif(not (ASSETS / "MANIFEST.md").is_file(),
                                reason=f"{ASSETS} is absent (third-party assets are not shipped)")


def object_meshes():
    """(path, scale) of every object mesh: the scans' STLs and the V-HACD OBJs."""
    objects = ASSETS / "objects"
    return [(p, 1.0) for p in sorted(objects.glob("*/*.stl")) + sorted(objects.glob("*/*.obj"))]


def urdf_meshes():
    """(path, scale) of every distinct mesh referenced by the gripper URDFs."""
    found = {}
    for urdf in sorted((ASSETS / "grippers").glob("*/*.urdf")):
        for mesh in ET.parse(urdf).getroot().iter("mesh"):
            scale = [float(s) for s in mesh.get("scale", "1 1 1").split()]
            path = (urdf.parent / mesh.get("filename")).resolve()
            found[(path, tuple(scale))] = None
    return list(found)


def load(path, scale):
    """(mesh, None) or (None, reason) for one asset."""
    if isinstance(scale, tuple):
        if len(set(scale)) != 1:
            return None, f"non-uniform scale {scale} is not supported"
        scale = scale[0]
    try:
        return Mesh.load(path, scale=scale), None
    except thinwall.ThinwallError as exc:
        return None, str(exc)


def table(rows):
    w = max(len(name) for name, *_ in rows)
    lines = [f"{'file':{w}} {'scale':>6} {'vertices':>8} {'faces':>6} {'watertight':>10}  "
             "extent (mm) / reason"]
    for name, scale, mesh, reason in rows:
        if mesh is None:
            lines.append(f"{name:{w}} {scale:>6} {'-':>8} {'-':>6} {'-':>10}  refused: {reason}")
            continue
        r = mesh.report
        extent = " x ".join(f"{1000 * e:.1f}" for e in r["extent"])
        lines.append(f"{name:{w}} {scale:>6} {mesh.vertex_count:>8} {mesh.face_count:>6} "
                     f"{'yes' if r['watertight'] else 'no':>10}  {extent}")
    return "\n".join(lines)


def check(entries):
    rows = []
    for path, scale in entries:
        mesh, reason = load(path, scale)
        shown = scale[0] if isinstance(scale, tuple) and len(set(scale)) == 1 else scale
        rows.append((str(Path(path).relative_to(ASSETS)), shown, mesh, reason))
        if mesh is None:  # a refusal names the file and the problem
            assert str(path) in reason and len(reason) > len(str(path)) + 10, reason
    print("\n" + table(rows))
    return rows


def test_object_meshes():
    rows = check(object_meshes())
    assert len(rows) == 35
    for name, _, mesh, reason in rows:
        # All of them load; the YCB scans (16k faces) become watertight once their
        # zero-volume sliver fins and degenerate faces are dropped.
        assert mesh is not None, reason
        if name.endswith("nontextured.stl") and name.startswith("objects/ycb_"):
            assert mesh.report["watertight"], name
            assert 12000 <= mesh.face_count <= 16384, name


def test_gripper_urdf_meshes():
    rows = check(urdf_meshes())
    assert len(rows) >= 15
    loaded = [mesh for _, _, mesh, _ in rows if mesh is not None]
    assert len(loaded) == len(rows), table(rows)
    # With the URDF's scale every part is gripper-sized (mixed mm/m units resolved).
    for name, _, mesh, _ in rows:
        assert 0.005 <= max(mesh.report["extent"]) <= 0.3, name
