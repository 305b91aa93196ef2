"""The batch's overhead per object over bare ``thinwall stiffness`` runs (issue 13 target: < 5 %).

Ten objects (built-in cylinders, cups and bottles of 2-6k vertices written as PLY files) are
mapped (a) by ten ``thinwall stiffness OBJ -o OBJ.twmap --quiet`` processes and (b) by one
``thinwall batch FOLDER -o OUT --quiet`` process (one worker, the same thread count), each timed
on the wall clock; the runs alternate, ``--repeat`` times, and the medians are compared. The
stricter figure compares the batch, less one interpreter start-up (``thinwall --version``), with
the same load + model + map + save done in this process: what hashing, the index, the task
dictionaries and the result rows cost.

    .venv/bin/python bench/batch.py [--repeat 3]
"""
from __future__ import annotations

import argparse
import shutil
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from thinwall import shapes

SHAPES = [("cylinder", shapes.cylinder, 32), ("cylinder", shapes.cylinder, 48),
          ("cylinder", shapes.cylinder, 64), ("cup", shapes.cup, 32), ("cup", shapes.cup, 48),
          ("cup", shapes.cup, 64), ("bottle", shapes.bottle, 32), ("bottle", shapes.bottle, 40),
          ("bottle", shapes.bottle, 48), ("bottle", shapes.bottle, 56)]
CLI = [sys.executable, "-m", "thinwall"]


def write_objects(folder: Path) -> list:
    """The ten objects as PLY files; returns their paths and vertex counts."""
    out = []
    for i, (name, make, resolution) in enumerate(SHAPES):
        mesh, _field = make(resolution=resolution)
        path = folder / f"{i:02d}_{name}_{resolution}.ply"
        mesh.save(path)
        out.append((path, mesh.vertex_count))
    return out


def timed(command) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def bare(objects, folder: Path) -> float:
    """Seconds of one ``thinwall stiffness`` process per object, in sequence."""
    return sum(timed(CLI + ["stiffness", str(p), "-o", str(folder / (p.stem + ".twmap")), "--quiet"])
               for p, _ in objects)


def in_process(objects, folder: Path) -> float:
    """Seconds of load + model + map + save of every object in this process (no CLI)."""
    from thinwall import Mesh, Model, StiffnessMap
    start = time.perf_counter()
    for path, _ in objects:
        model = Model(Mesh.load(path), thickness=3.5e-4)
        StiffnessMap.compute(model, force=10.0).save(folder / (path.stem + ".twmap"))
    return time.perf_counter() - start


def batch(objects_folder: Path, output: Path) -> tuple:
    """(wall seconds of one ``thinwall batch`` process, sum of its tasks' total_s)."""
    shutil.rmtree(output, ignore_errors=True)
    seconds = timed(CLI + ["batch", str(objects_folder), "-o", str(output), "--quiet"])
    db = sqlite3.connect(output / "index.sqlite")
    inside = db.execute("SELECT SUM(total_s), COUNT(*) FROM objects WHERE status = 'done'").fetchone()
    db.close()
    if inside[1] != len(SHAPES):
        raise RuntimeError(f"the batch mapped {inside[1]} of {len(SHAPES)} objects")
    return seconds, inside[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="alternating runs (default 3)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        scratch = Path(scratch)
        (scratch / "objects").mkdir()
        (scratch / "bare").mkdir()
        objects = write_objects(scratch / "objects")
        print(f"{len(objects)} objects, {min(n for _, n in objects)}-{max(n for _, n in objects)} vertices")
        bare_runs, batch_runs, inside_runs, work_runs, startup_runs = [], [], [], [], []
        for _ in range(args.repeat):
            bare_runs.append(bare(objects, scratch / "bare"))
            work_runs.append(in_process(objects, scratch / "bare"))
            startup_runs.append(timed(CLI + ["--version"]))
            seconds, inside = batch(scratch / "objects", scratch / "out")
            batch_runs.append(seconds)
            inside_runs.append(inside)
    n = len(objects)
    t_bare, t_batch, t_inside, t_work, t_startup = (statistics.median(r) for r in (
        bare_runs, batch_runs, inside_runs, work_runs, startup_runs))
    overhead = (t_batch - t_bare) / n
    print(f"bare `thinwall stiffness`: {t_bare / n:.3f} s per object (median of {args.repeat}; "
          f"runs {', '.join(f'{r:.2f}' for r in bare_runs)} s for {n})")
    print(f"`thinwall batch`:          {t_batch / n:.3f} s per object (runs "
          f"{', '.join(f'{r:.2f}' for r in batch_runs)} s), of which inside the tasks "
          f"{t_inside / n:.3f} s")
    print(f"overhead per object over the bare run: {overhead * 1e3:+.1f} ms = "
          f"{100 * overhead / (t_bare / n):+.1f} % (target < 5 %); batch bookkeeping outside the "
          f"tasks (start-up, hashing, index): {(t_batch - t_inside) / n * 1e3:.1f} ms per object")
    strict = (t_batch - t_startup - t_work) / n
    print(f"in-process load + model + map + save: {t_work / n:.3f} s per object; interpreter "
          f"start-up {t_startup:.2f} s; batch less one start-up over it: {strict * 1e3:+.1f} ms = "
          f"{100 * strict / (t_work / n):+.1f} % per object")


if __name__ == "__main__":
    main()
