"""Every writer of the Python package goes through the one helper (_files.write_atomically), as
the C side does (tests/c/internal_hostile_inputs.cpp, Hostile.OutputGoesOnlyOntoRegularFilesOrNewPaths):
a symlink or a special file at the target is refused (ThinwallIOError) and left as it was, a
regular file is replaced whole, and a failed write leaves neither a half file nor a temporary."""
import os

import numpy as np
import pytest

import thinwall
from thinwall import _files, export, ply, shapes


@pytest.fixture(scope="module")
def document():
    mesh, field = shapes.cylinder(resolution=32)
    smap = thinwall.Model(mesh, thickness=field).stiffness_map(force=10.0)
    grasps = thinwall.rank_point_contacts(smap, force=10.0, top=4)
    return export.grasps_document(grasps, mesh_file="cylinder.ply")


def _figure(path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(1, 1))
    try:
        _files.save_figure(fig, path, 20)
    finally:
        plt.close(fig)


# writer name -> (file name, function(document, path) that writes it)
WRITERS = {
    **{fmt: (f"grasps{suffix}", lambda doc, path, fmt=fmt: export.export(doc, fmt, path))
       for fmt, (_, suffix) in export.FORMATS.items()},
    "moveit_json": ("grasps.json", lambda doc, path: export.export(doc, "moveit", path)),
    "grasps_document": ("grasps.json", lambda doc, path: export.save_document(doc, path)),
    "json": ("summary.json", lambda doc, path: _files.write_json(path, {"grasps": len(doc["grasps"])})),
    "ply": ("mesh.ply", lambda doc, path: ply.write_ply(path, np.eye(3), [[0, 1, 2]])),
    "figure": ("figure.png", lambda doc, path: _figure(path)),
}


@pytest.mark.parametrize("writer", sorted(WRITERS))
def test_writer_refuses_symlinks_and_special_files(document, writer, tmp_path):
    name, write = WRITERS[writer]
    target = tmp_path / "precious.txt"
    target.write_text("keep")
    link = tmp_path / name
    link.symlink_to(target)
    with pytest.raises(thinwall.ThinwallIOError, match="symbolic link"):
        write(document, link)
    assert link.is_symlink() and target.read_text() == "keep"
    link.unlink()
    os.mkfifo(link)
    with pytest.raises(thinwall.ThinwallIOError, match="FIFO"):
        write(document, link)
    assert os.path.exists(link) and not os.path.isfile(link)
    link.unlink()
    (tmp_path / "folder").mkdir()
    with pytest.raises(thinwall.ThinwallIOError, match="directory"):
        write(document, tmp_path / "folder")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder", "precious.txt"]


@pytest.mark.parametrize("writer", sorted(WRITERS))
def test_writer_replaces_a_regular_file_whole_and_leaves_no_temporary(document, writer, tmp_path):
    name, write = WRITERS[writer]
    path = tmp_path / name
    path.write_bytes(b"old")
    write(document, path)
    assert path.is_file() and path.read_bytes() != b"old" and path.stat().st_size > 3
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


def test_a_failed_export_keeps_the_old_file_and_no_temporary(document, tmp_path):
    path = tmp_path / "grasps.npz"
    path.write_bytes(b"old")
    with pytest.raises(ValueError):  # raised by the writer, on the temporary already open
        export.export(document, "contact_graspnet", path, cam_pose="not a matrix")
    assert path.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grasps.npz"]
