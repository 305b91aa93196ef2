"""thinwall.batch over a small database: the built-in shapes written to mesh files, a corrupt
mesh, and (when ../shared/assets is present) two YCB scans remeshed coarse. An uninterrupted run
is the reference; a run killed by SIGKILL after its first object resumes to the same index and
outputs; a second run does nothing; the same batch on a Dask LocalCluster (2 worker processes)
writes byte-identical .twmap files."""
import hashlib
import json
import multiprocessing
import os
import signal
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from thinwall import batch, shapes
from thinwall.batch_index import FILENAME

ROOT = Path(__file__).resolve().parents[2]
ASSETS = (ROOT.parent / "shared" / "assets").resolve()
TWO_TIP = ROOT / "grippers" / "two_tip" / "two_tip.urdf"
YCB = ("006_mustard_bottle", "021_bleach_cleanser")
OPTIONS = dict(grippers=["point", str(TWO_TIP)], formats=["acronym", "graspnet", "contact_graspnet",
                                                          "moveit"], top=5, threads=1)
# Columns that differ between two runs of the same batch by nature (when and where it ran).
VOLATILE = {"load_s", "model_s", "map_s", "grasps_s", "total_s", "host", "finished_at"}


@pytest.fixture(scope="module")
def database(tmp_path_factory):
    """A manifest of the coarse built-in shapes, a corrupt STL and (if present) YCB scans."""
    folder = tmp_path_factory.mktemp("database")
    rows = []
    for name, (mesh, _field) in {"cylinder": shapes.cylinder(resolution=32),
                                 "cup": shapes.cup(resolution=32),
                                 "bottle": shapes.bottle(resolution=32)}.items():
        mesh.save(folder / f"{name}.ply")
        rows.append({"path": f"{name}.ply"})
    (folder / "broken.stl").write_bytes(b"solid broken\n facet normal 0 0 1\n outer lo")
    rows.append({"path": "broken.stl"})
    if (ASSETS / "MANIFEST.md").is_file():
        for ycb in YCB:  # google_16k scans in metres; remeshed to 12 mm edges: ~1k vertices
            rows.append({"path": str(ASSETS / "objects" / f"ycb_{ycb}" / "nontextured.stl"),
                         "name": ycb, "target_edge": "12mm"})
    manifest = folder / "manifest.jsonl"
    manifest.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return manifest


def index_rows(output):
    """Every row of both tables without the volatile columns, by name."""
    db = sqlite3.connect(Path(output) / FILENAME)
    db.row_factory = sqlite3.Row
    objects = {r["name"]: {k: r[k] for k in r.keys() if k not in VOLATILE}
               for r in db.execute("SELECT * FROM objects")}
    outputs = sorted(tuple(r) for r in db.execute("SELECT name, kind, path, bytes FROM outputs"))
    db.close()
    return objects, outputs


def output_files(output, suffix=""):
    """sha256 of every output file (relative path -> digest), the index itself left out."""
    root = Path(output)
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(root.rglob(f"*{suffix}")) if p.is_file() and not p.name.startswith(FILENAME)}


@pytest.fixture(scope="module")
def reference(database, tmp_path_factory):
    """The uninterrupted run: (output folder, summary)."""
    output = tmp_path_factory.mktemp("reference")
    return output, batch.run(database, output, **OPTIONS)


def test_uninterrupted_run_records_the_corrupt_mesh_and_finishes_the_others(reference, database):
    output, summary = reference
    objects = len(database.read_text().splitlines())
    assert (summary.done, summary.failed, summary.skipped) == (objects - 1, 1, 0)
    rows = {r["name"]: r for r in summary.rows}
    broken = rows["broken"]
    assert broken["status"] == "failed" and "broken.stl" in broken["error"], broken["error"]
    for name, row in rows.items():
        if name == "broken":
            continue
        assert row["status"] == "done" and row["error"] is None
        assert row["vertices"] > 0 and 0 < row["best_S_G"] <= 1
        kinds = set(row["outputs"])
        assert {"twmap", "grasps:point", "grasps:two_tip", "acronym:two_tip", "moveit:point"} <= kinds
        for path in row["outputs"].values():
            assert (output / path).is_file()


def test_second_run_does_nothing_and_says_so(reference, database):
    output, _ = reference
    before = output_files(output)
    done = subprocess.run([sys.executable, "-m", "thinwall", "batch", str(database), "-o", str(output),
                           "--gripper", "point", "--gripper", str(TWO_TIP), "--top", "5", "--threads", "1",
                           *sum((["--format", f] for f in OPTIONS["formats"]), [])],
                          capture_output=True, text=True)
    assert done.returncode == 1, done.stderr  # the exit status counts the failed objects
    assert "nothing to do" in done.stdout and "failed: broken:" in done.stdout, done.stdout
    assert output_files(output) == before


def _killed_run(database, output):
    """Run the batch and SIGKILL this process as soon as the first row is committed."""
    batch.run(database, output, on_result=lambda row: os.kill(os.getpid(), signal.SIGKILL), **OPTIONS)


def test_killed_batch_resumes_to_the_same_index_and_outputs(reference, database, tmp_path):
    output = tmp_path / "killed"
    child = multiprocessing.get_context("spawn").Process(target=_killed_run, args=(database, output))
    child.start()
    child.join()
    assert child.exitcode == -signal.SIGKILL
    objects, _ = index_rows(output)
    assert len(objects) == 1  # the first object is committed, nothing else
    summary = batch.run(database, output, **OPTIONS)
    assert summary.skipped == 1 and summary.done + summary.failed == len(summary.rows) - 1
    assert index_rows(output) == index_rows(reference[0])
    assert output_files(output) == output_files(reference[0])


def test_memory_limit_refuses_before_factorization(database, tmp_path):
    summary = batch.run(database, tmp_path, memory_limit=64 * 2 ** 20, threads=1)
    assert summary.done == 0
    cylinder = next(r for r in summary.rows if r["name"] == "cylinder")
    assert "exceeds the per-task limit" in cylinder["error"] and "vertices" in cylinder["error"]


def test_dask_local_cluster_writes_identical_maps(reference, database, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        summary = batch.run(database, tmp_path, scheduler=client, **OPTIONS)
    assert summary.failed == 1 and summary.done == len(summary.rows) - 1
    maps = output_files(tmp_path, ".twmap")
    assert maps and maps == output_files(reference[0], ".twmap")
    assert index_rows(tmp_path) == index_rows(reference[0])


def test_manifest_errors_name_the_file_and_line(tmp_path):
    manifest = tmp_path / "m.csv"
    manifest.write_text("path,colour\na.ply,red\n")
    with pytest.raises(ValueError, match=r"m\.csv:2: unknown column\(s\) colour"):
        batch.read_inputs(manifest)
    with pytest.raises(ValueError, match="export formats need grasps"):
        batch.run(tmp_path, tmp_path / "out", formats=["acronym"])
    cores = os.cpu_count()
    with pytest.raises(ValueError, match=f"--workers {cores} x --threads 2 exceeds the {cores} cores"):
        batch.run(tmp_path, tmp_path / "out", workers=cores, threads=2)


def test_two_local_worker_processes_give_the_same_index_and_outputs(reference, database, tmp_path):
    summary = batch.run(database, tmp_path, workers=2, **OPTIONS)
    assert summary.failed == 1 and summary.done == len(summary.rows) - 1
    assert index_rows(tmp_path) == index_rows(reference[0])
    assert output_files(tmp_path) == output_files(reference[0])


def _dies_on_b(task):
    """A task function whose process is killed by a signal on the object named 'b'."""
    if task["name"] == "b":
        os.kill(os.getpid(), signal.SIGKILL)
    return {"name": task["name"], "status": "done"}


def test_a_worker_killed_by_a_signal_fails_only_its_own_object():
    tasks = [{"name": n, "path": f"{n}.ply", "input_hash": "", "params_hash": "", "params": {}}
             for n in "abc"]
    rows = {r["name"]: r for r in batch._local_results(tasks, 2, function=_dies_on_b)}
    assert rows["a"]["status"] == rows["c"]["status"] == "done"
    assert rows["b"]["status"] == "failed" and "worker process died" in rows["b"]["error"]


def test_csv_manifest_and_folder_give_the_tasks_of_the_same_parameters(tmp_path):
    mesh, _field = shapes.cylinder()
    mesh.save(tmp_path / "can.ply")
    (tmp_path / "m.csv").write_text("path,thickness,up,scale\ncan.ply,0.35mm,0 0 1,1\n")
    defaults = dict(thickness=3.5e-4, up=[0.0, 0.0, 1.0], force=10.0, scale=1.0)
    from_csv = batch.make_tasks(batch.read_inputs(tmp_path / "m.csv"), tmp_path / "out", defaults)
    from_folder = batch.make_tasks(batch.read_inputs(tmp_path), tmp_path / "out", defaults)
    assert [t["name"] for t in from_csv] == [t["name"] for t in from_folder] == ["can"]
    assert batch.params_hash(from_csv[0]["params"]) == batch.params_hash(from_folder[0]["params"])
