"""Batch precompute over an object database (docs/databases.md): one ``.twmap`` per object,
grasps per gripper as JSON and export formats, an optional figure, and a SQLite index.

``run(inputs, output)`` takes a folder of meshes or a manifest (CSV or JSON lines with the
columns path, name, scale, material, thickness, fixture, up, target_edge, surface) and returns a
:class:`Summary`. Objects whose input hash and parameters match a finished row of the index are
skipped; every output is written atomically and its row committed afterwards, so a killed batch
resumes where it stopped. A failing object is recorded with its message and the batch goes on.
Tasks are plain dictionaries of paths and parameters (:func:`process`), run in this process,
in ``workers`` local processes, or on a Dask cluster (``scheduler``).
"""
from __future__ import annotations

import csv
import hashlib
import json
import os
import socket
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from . import batch_index as _index
from .units import parse_quantity

MESH_SUFFIXES = (".stl", ".obj", ".ply", ".off", ".dae", ".glb", ".gltf")
COLUMNS = ("path", "name", "scale", "material", "thickness", "fixture", "up", "target_edge", "surface")
# Peak memory of model + map, fitted above the bench/stiffness_map.py table (0.13 GiB at 2k
# vertices, 0.58 at 12k, 2.66 at 50k) with a quarter on top: a fixed part and a per-vertex part.
MEMORY_BASE = 160 * 2 ** 20
MEMORY_PER_VERTEX = 70 * 2 ** 10


@dataclass
class Summary:
    """What a batch did: counts by outcome and the rows of this batch's objects."""
    done: int = 0
    failed: int = 0
    skipped: int = 0
    rows: list = field(default_factory=list)

    @property
    def failed_total(self) -> int:
        """Objects of this batch whose row is failed after the run (this run or an earlier one)."""
        return sum(1 for r in self.rows if r["status"] == "failed")


def estimate_memory(vertices: int) -> int:
    """Estimated peak bytes of assembling, factoring and mapping a mesh of this many vertices."""
    return MEMORY_BASE + MEMORY_PER_VERTEX * int(vertices)


def _available_memory() -> int:
    """MemAvailable of /proc/meminfo in bytes (0 when unknown)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def _number_or_text(value):
    """A manifest cell: a float when it reads as one, else the text (e.g. '0.35mm')."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return value


def _entry(raw: dict, base: Path, where: str) -> dict:
    """One manifest row with its path resolved against the manifest's folder."""
    unknown = set(raw) - set(COLUMNS)
    if unknown:
        raise ValueError(f"{where}: unknown column(s) {', '.join(sorted(unknown))} "
                         f"(known: {', '.join(COLUMNS)})")
    if not raw.get("path"):
        raise ValueError(f"{where}: no path")
    entry = {k: v for k, v in raw.items() if v not in (None, "")}
    entry["path"] = str((base / entry["path"]).resolve())
    if "up" in entry and isinstance(entry["up"], str):
        entry["up"] = [float(u) for u in entry["up"].replace(",", " ").split()]
    for key in ("scale", "thickness", "target_edge"):
        if key in entry:
            entry[key] = _number_or_text(entry[key])
    return entry


def read_inputs(inputs) -> list:
    """Entries (dicts with a resolved 'path') of a folder of meshes (sorted by name), a CSV
    manifest (header row) or a JSON-lines manifest (.jsonl / .ndjson)."""
    inputs = Path(inputs)
    if inputs.is_dir():
        files = sorted(p for p in inputs.iterdir() if p.suffix.lower() in MESH_SUFFIXES)
        if not files:
            raise ValueError(f"{inputs}: no mesh files ({', '.join(MESH_SUFFIXES)})")
        return [{"path": str(p.resolve())} for p in files]
    if not inputs.is_file():
        raise ValueError(f"{inputs}: no such folder or manifest")
    base = inputs.resolve().parent
    with open(inputs, encoding="utf-8", newline="") as stream:
        if inputs.suffix.lower() in (".jsonl", ".ndjson"):
            rows = []
            for number, line in enumerate(stream, 1):
                if line.strip():
                    try:
                        rows.append((json.loads(line), f"{inputs}:{number}"))
                    except json.JSONDecodeError as exc:
                        raise ValueError(f"{inputs}:{number}: not JSON ({exc})") from None
        elif inputs.suffix.lower() == ".csv":
            rows = [(row, f"{inputs}:{n}") for n, row in enumerate(csv.DictReader(stream), 2)]
        else:
            raise ValueError(f"{inputs}: a manifest is .csv or .jsonl (or give a folder of meshes)")
    return [_entry(row, base, where) for row, where in rows]


def _file_hash(path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _unique_names(entries) -> list:
    """Each entry's name (its own, or the file stem), made unique with a counter."""
    seen, names = {}, []
    for e in entries:
        name = str(e.get("name") or Path(e["path"]).stem)
        count = seen.get(name, 0)
        seen[name] = count + 1
        names.append(name if count == 0 else f"{name}_{count + 1}")
    return names


def make_tasks(entries, output, defaults: dict) -> list:
    """The task dictionaries (paths and parameters only) of the entries; ``defaults`` fills
    what a manifest row leaves out (material, thickness, fixture, up, scale, target_edge, force,
    grippers, top, formats, figure, max_width)."""
    tasks = []
    for entry, name in zip(entries, _unique_names(entries)):
        params = {key: entry.get(key, defaults.get(key)) for key in
                  ("scale", "material", "thickness", "fixture", "up", "target_edge", "surface")}
        params.update({key: defaults.get(key) for key in
                       ("force", "grippers", "top", "formats", "figure", "max_width", "gripper_files")})
        for key in ("thickness", "target_edge"):  # canonical metres: '0.35mm' and 3.5e-4 match
            if isinstance(params[key], str):
                params[key] = parse_quantity(params[key], "length")
        params["scale"] = float(params["scale"] if params["scale"] is not None else 1.0)
        params["grippers"] = [g if g == "point" else str(Path(g).resolve()) for g in params["grippers"] or []]
        params["formats"] = list(params["formats"] or [])
        tasks.append({"name": name, "path": entry["path"], "output": str(Path(output).resolve()),
                      "params": params})
    return tasks


def gripper_files(grippers) -> dict:
    """SHA-256 of each gripper's URDF and of its override file (``<stem>.gripper.json``) when
    present, by path: a changed gripper makes its objects' rows out of date."""
    out = {}
    for spec in grippers:
        if spec == "point":
            continue
        urdf = Path(spec).resolve()
        for path in (urdf, urdf.with_name(urdf.stem + ".gripper.json")):
            if path.is_file():
                out[str(path)] = _file_hash(path)
    return out


def params_hash(params: dict) -> str:
    """The hash of a task's parameters (canonical JSON) with the library version."""
    from . import __version__
    text = json.dumps({"params": params, "library": __version__}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _gripper_label(spec: str) -> str:
    return "point" if spec == "point" else Path(spec).stem


def _grasps(smap, spec, params, threads):
    """(Grasps, Gripper or None) of one requested gripper: 'point' or a URDF path."""
    from .gripper import Gripper
    from .planner import plan
    from .scores import rank_point_contacts
    up = params["up"] or (0.0, 0.0, 1.0)
    if spec == "point":
        return rank_point_contacts(smap, force=params["force"], top=params["top"],
                                   max_width=params["max_width"], up=up), None
    gripper = Gripper.from_urdf(spec)
    return plan(smap, gripper, force=params["force"], top=params["top"], threads=threads, up=up), gripper


def _export_options(task, fmt) -> dict:
    """The object's id in a format: graspnet's object_id is the manifest row, MoveIt's
    allowed_touch_objects and grasp ids use the object's name."""
    return {"graspnet": {"object_id": task.get("object_id", -1)},
            "moveit": {"object_id": task["name"]}}.get(fmt, {})


def _write_grasps(task, smap, folder, threads, outputs, timings) -> tuple:
    """Rank grasps for every requested gripper; write the JSON and each format. Returns the
    best S_G (None without grasps) and the first gripper's (grasps, gripper) for the figure."""
    from . import export
    params = task["params"]
    best, first = None, ((), None)
    clock = time.perf_counter()
    for spec in params["grippers"]:
        grasps, gripper = _grasps(smap, spec, params, threads)
        label = _gripper_label(spec)
        document = export.grasps_document(grasps, gripper, mesh_file=task["path"],
                                          scale=params["scale"] or 1.0,
                                          map_file=os.path.basename(outputs["twmap"]), up=params["up"] or (0, 0, 1),
                                          timings=False)
        json_path = str(folder / f"grasps_{label}.json")
        export.save_document(document, json_path)
        outputs[f"grasps:{label}"] = json_path
        for fmt in params["formats"]:
            path = export.default_path(json_path, fmt)
            export.export(document, fmt, path, **_export_options(task, fmt))
            outputs[f"{fmt}:{label}"] = path
        if grasps:
            best = max(best or 0.0, grasps[0].S_G)
        if spec == params["grippers"][0]:
            first = (grasps, gripper)
    timings["grasps"] = time.perf_counter() - clock
    return best, first


def _figure(smap, grasps, gripper, path, params) -> str:
    """The Fig. 1-style figure of an object with its best grasps (atomically written)."""
    from .scores import score_maps
    up = params["up"] or (0.0, 0.0, 1.0)
    maps = score_maps(smap, force=params["force"], up=up)
    if gripper is None:
        from .plot import score_figure
        score_figure(smap, maps, grasps, path=path, title=path.stem, up=up)
    else:
        from .gripper_plot import gripper_figure
        gripper_figure(smap, maps, grasps, gripper, path=path, title=path.stem, up=up)
    return str(path)


def _build_model(task, threads, memory_limit, timings):
    """(Model, vertex count): load, check the memory estimate, assemble and factor."""
    from .mesh import Mesh
    from .model import Model
    params = task["params"]
    clock = time.perf_counter()
    mesh = Mesh.load(task["path"], scale=params["scale"] or 1.0, target_edge=params["target_edge"])
    timings["load"] = time.perf_counter() - clock
    vertices = mesh.vertex_count
    needed = estimate_memory(vertices)
    if memory_limit and needed > memory_limit:
        raise MemoryError(f"{task['path']}: estimated peak memory {needed / 2 ** 30:.2f} GiB for "
                          f"{vertices} vertices exceeds the per-task limit "
                          f"{memory_limit / 2 ** 30:.2f} GiB (raise --memory-limit or remesh "
                          "coarser with --target-edge)")
    clock = time.perf_counter()
    model = Model(mesh, material=params["material"] or "pet",
                  thickness=params["thickness"] if params["thickness"] is not None else 3.5e-4,
                  fixture=params["fixture"] or "base", up=params["up"] or (0.0, 0.0, 1.0),
                  surface=params["surface"] or "auto", threads=threads)
    timings["model"] = time.perf_counter() - clock
    return model, vertices


def _worker_memory_limit() -> int:
    """The memory limit of one task on the Dask worker running it (its memory limit over its
    threads), or 0 outside a worker or without a limit."""
    try:
        from distributed import get_worker
        worker = get_worker()
    except (ImportError, ValueError):
        return 0
    nthreads = max(1, int(getattr(worker, "state", worker).nthreads))
    limit = getattr(getattr(worker, "memory_manager", None), "memory_limit", None) or 0
    return int(limit // nthreads)


def process(task: dict) -> dict:
    """Run one task (a plain dictionary: name, path, output, params, threads, memory_limit)
    and return its result row; never raises for a failing object (status 'failed', error)."""
    from .stiffness_map import StiffnessMap
    start = time.perf_counter()
    threads, memory_limit = task.get("threads", 0), task.get("memory_limit", 0)
    if task.get("on_cluster"):  # one thread per Dask thread unless the batch fixed the threads
        threads = threads if task.get("threads_fixed") else 1
        memory_limit = memory_limit or _worker_memory_limit()
    folder = Path(task["output"]) / task["name"]
    timings, outputs = {}, {}
    row = {"name": task["name"], "path": task["path"], "input_hash": task["input_hash"],
           "params_hash": task["params_hash"], "params": task["params"], "status": "done",
           "error": None, "vertices": None, "best_S_G": None, "host": socket.gethostname(),
           "timings": timings, "outputs": outputs}
    try:
        folder.mkdir(parents=True, exist_ok=True)
        model, row["vertices"] = _build_model(task, threads, memory_limit, timings)
        clock = time.perf_counter()
        smap = StiffnessMap.compute(model, force=task["params"]["force"], threads=threads)
        del model
        smap.save(folder / f"{task['name']}.twmap")
        outputs["twmap"] = str(folder / f"{task['name']}.twmap")
        timings["map"] = time.perf_counter() - clock
        row["best_S_G"], (grasps, gripper) = _write_grasps(task, smap, folder, threads, outputs, timings)
        if task["params"]["figure"]:
            outputs["figure"] = _figure(smap, grasps, gripper, folder / f"{task['name']}.png", task["params"])
    except MemoryError as exc:
        row.update(status="failed", error=str(exc) or "out of memory")
    except Exception as exc:  # noqa: BLE001 -- failure isolation: every error becomes the row's message
        message = str(exc) or traceback.format_exc(limit=3)
        row.update(status="failed", error=f"{type(exc).__name__}: {message}")
    timings["total"] = time.perf_counter() - start
    return row


def _budgets(workers: int, threads: int | None, memory_limit: int | None) -> tuple:
    """(threads per worker, memory per task) so that workers x threads <= cores."""
    cores = os.cpu_count() or 1
    if threads is None or threads <= 0:
        threads = max(1, cores // workers)
    if workers * threads > cores:
        raise ValueError(f"--workers {workers} x --threads {threads} exceeds the {cores} cores")
    if memory_limit is None:
        memory_limit = _available_memory() // workers
    return threads, int(memory_limit)


def _local_results(tasks, workers, function=process):
    """Yield each task's result row (``function(task)``, by default :func:`process`) as it
    finishes, in ``workers`` spawned processes (a worker that dies takes only its own task
    down: the tasks the broken pool left are re-run one per fresh process)."""
    if workers <= 1:
        for task in tasks:
            yield function(task)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool
    context = multiprocessing.get_context("spawn")
    orphans = []
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        futures = {pool.submit(function, task): task for task in tasks}
        for future in as_completed(futures):
            try:
                yield future.result()
            except BrokenProcessPool:
                orphans.append(futures[future])
    for task in orphans:
        with ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
            try:
                yield pool.submit(function, task).result()
            except BrokenProcessPool as exc:
                yield _crashed(task, f"worker process died ({exc})")


def _crashed(task, message) -> dict:
    return {"name": task["name"], "path": task["path"], "input_hash": task["input_hash"],
            "params_hash": task["params_hash"], "params": task["params"], "status": "failed",
            "error": message, "vertices": None, "best_S_G": None, "host": None, "timings": {},
            "outputs": {}}


def _dask_results(tasks, scheduler):
    """Yield each task's result row from a Dask cluster (an address or a distributed.Client)."""
    from distributed import Client, as_completed
    client = scheduler if isinstance(scheduler, Client) else Client(scheduler)
    try:
        futures = {client.submit(process, dict(task, on_cluster=True), key=f"thinwall-{task['name']}-"
                                 f"{task['params_hash'][:12]}", pure=False): task for task in tasks}
        for future in as_completed(futures):
            try:
                yield future.result()
            except Exception as exc:  # noqa: BLE001 -- KilledWorker and the like fail one object
                yield _crashed(futures[future], f"{type(exc).__name__}: {exc}")
    finally:
        if client is not scheduler:
            client.close()


def run(inputs, output, grippers=(), formats=(), figure=False, material="pet", thickness=3.5e-4,
        fixture="base", up=(0.0, 0.0, 1.0), scale=1.0, target_edge=None, surface="auto", force=10.0,
        top=20, max_width=0.085, workers=1, threads=None, memory_limit=None, scheduler=None,
        retry_failed=False, progress=False, on_result=None) -> Summary:
    """Run a batch; see the module docstring. ``grippers``: 'point' and/or URDF paths;
    ``formats``: export format names (thinwall.export.FORMATS); ``memory_limit``: bytes per task
    (default: available memory / workers; 0 = none); ``on_result(row)`` is called after each
    row is committed; ``progress``: one tqdm bar on stderr."""
    from . import export
    for fmt in formats:
        if fmt not in export.FORMATS:
            raise ValueError(f"unknown export format '{fmt}' (known: {', '.join(export.FORMATS)})")
    if formats and not grippers:
        raise ValueError("export formats need grasps: add --gripper point or --gripper URDF")
    output = Path(output)
    defaults = {"scale": scale, "material": material, "thickness": thickness, "fixture": fixture,
                "up": [float(u) for u in up], "target_edge": target_edge, "surface": surface,
                "force": float(force),
                "grippers": list(grippers), "top": int(top), "formats": list(formats),
                "figure": bool(figure), "max_width": float(max_width),
                "gripper_files": gripper_files(grippers)}
    budget, limit = _budgets(1 if scheduler else max(1, workers), threads, memory_limit)
    if scheduler and memory_limit is None:
        limit = 0  # each Dask worker applies its own memory limit
    tasks = make_tasks(read_inputs(inputs), output, defaults)

    output.mkdir(parents=True, exist_ok=True)
    summary = Summary()
    db = _index.Index(output / _index.FILENAME)
    try:
        todo = []
        for number, task in enumerate(tasks):
            task.update(params_hash=params_hash(task["params"]), threads=budget,
                        threads_fixed=bool(threads), memory_limit=limit, object_id=number)
            try:
                task["input_hash"] = _file_hash(task["path"])
            except OSError as exc:
                task["input_hash"] = ""
                db.commit(_crashed(task, f"{task['path']}: cannot read ({exc.strerror})"))
                summary.failed += 1
                continue
            if db.up_to_date(task, retry_failed):
                summary.skipped += 1
            else:
                todo.append(task)
        results = _dask_results(todo, scheduler) if scheduler else _local_results(todo, workers)
        bar = None
        if progress and todo:
            from tqdm import tqdm
            bar = tqdm(total=len(todo), unit="object", desc="thinwall batch")
        for row in results:
            db.commit(row)
            summary.done += row["status"] == "done"
            summary.failed += row["status"] == "failed"
            if bar is not None:
                bar.set_postfix_str(f"{row['name']} {row['status']}", refresh=False)
                bar.update(1)
            if on_result is not None:
                on_result(row)
        if bar is not None:
            bar.close()
        summary.rows = [db.row(task["name"]) for task in tasks]
    finally:
        db.close()
    return summary
