"""``thinwall batch INPUT -o OUT``: stiffness maps (and grasps, exports, figures) of a folder of
meshes or a manifest, with a resumable SQLite index (thinwall.batch, docs/databases.md). The
exit status is the number of objects whose row is failed (at most 125)."""
from __future__ import annotations

import re

from ..units import parse_quantity

_BYTES = {"": 1, "b": 1, "kb": 10 ** 3, "mb": 10 ** 6, "gb": 10 ** 9, "kib": 2 ** 10,
          "mib": 2 ** 20, "gib": 2 ** 30, "tib": 2 ** 40}


def parse_bytes(text: str) -> int:
    """'4GiB', '500MB', '0' -> bytes."""
    match = re.fullmatch(r"\s*(\d+(?:\.\d*)?)\s*([a-zA-Z]*)\s*", str(text))
    if not match or match.group(2).lower() not in _BYTES:
        raise ValueError(f"'{text}' is not a memory size (e.g. 4GiB, 500MB, 0 for no limit)")
    return int(float(match.group(1)) * _BYTES[match.group(2).lower()])


SUMMARY = "stiffness maps and grasps of a whole object database, resumable"
DESCRIPTION = ("Precompute a database: one .twmap per object, grasps per gripper (JSON and "
               "export formats), optional figures, and OUT/index.sqlite. Objects whose input "
               "hash and parameters match a finished row are skipped; a failing object is "
               "recorded with its message and the batch goes on.")


def add_arguments(parser) -> None:
    """The arguments of ``thinwall batch``."""
    from ..export import FORMATS
    parser.add_argument("inputs", metavar="INPUT",
                        help="folder of meshes, or a manifest (.csv or .jsonl with columns path, "
                             "name, scale, material, thickness, fixture, up, target_edge, surface)")
    parser.add_argument("-o", "--output", required=True, metavar="OUT", help="output folder")
    parser.add_argument("--gripper", action="append", default=[], metavar="URDF|point",
                        help="rank grasps with this URDF gripper or 'point' contacts (repeatable)")
    parser.add_argument("--format", action="append", default=[], choices=sorted(FORMATS),
                        help="also export each gripper's grasps in this format (repeatable)")
    parser.add_argument("--figure", action="store_true", help="write a figure per object")
    parser.add_argument("--material", default="pet", help="material preset (default pet)")
    parser.add_argument("--thickness", default="0.35mm", help="wall thickness (default 0.35mm)")
    parser.add_argument("--fixture", choices=("base", "free"), default="base")
    parser.add_argument("--up", nargs=3, type=float, default=(0.0, 0.0, 1.0), metavar=("X", "Y", "Z"))
    parser.add_argument("--scale", type=float, default=1.0, help="coordinate scale (0.001 for mm)")
    parser.add_argument("--target-edge", metavar="LENGTH", help="remesh to this edge, e.g. 5mm")
    parser.add_argument("--surface", choices=("auto", "as_is", "midsurface"), default="auto",
                        help="surface the shell lives on, as for `thinwall stiffness` (default auto)")
    parser.add_argument("--force", default="10N", help="grasp force (default 10N)")
    parser.add_argument("--top", type=int, default=20, help="grasps kept per gripper (default 20)")
    parser.add_argument("--max-width", default="85mm", help="point contacts' largest opening")
    parser.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    parser.add_argument("--threads", type=int, default=0,
                        help="threads per worker (default cores / workers)")
    parser.add_argument("--memory-limit", metavar="SIZE",
                        help="per-task memory limit, e.g. 4GiB (default available / workers; 0 = none)")
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                        help="run the tasks on this Dask scheduler (OUT must be shared)")
    parser.add_argument("--retry-failed", action="store_true", help="run failed objects again")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args) -> int:
    from .. import batch
    if args.workers < 1:
        raise ValueError(f"--workers must be at least 1, got {args.workers}")
    summary = batch.run(
        args.inputs, args.output, grippers=args.gripper, formats=args.format, figure=args.figure,
        material=args.material, thickness=args.thickness, fixture=args.fixture, up=args.up,
        scale=args.scale, target_edge=args.target_edge, surface=args.surface, force=parse_quantity(args.force, "force"),
        top=args.top, max_width=parse_quantity(args.max_width, "length"), workers=args.workers,
        threads=args.threads, scheduler=args.scheduler, retry_failed=args.retry_failed,
        memory_limit=None if args.memory_limit is None else parse_bytes(args.memory_limit),
        progress=not args.quiet)
    total = len(summary.rows)
    if summary.done == summary.failed == 0:
        print(f"nothing to do: all {total} objects are up to date in {args.output}/index.sqlite "
              f"({summary.failed_total} of them failed; --retry-failed runs those again)"
              if summary.failed_total else
              f"nothing to do: all {total} objects are up to date in {args.output}/index.sqlite")
    else:
        print(f"{total} objects: {summary.done} done, {summary.failed} failed, "
              f"{summary.skipped} skipped (up to date); index {args.output}/index.sqlite")
    for row in summary.rows:
        if row["status"] == "failed":
            print(f"failed: {row['name']}: {row['error']}")
    return min(summary.failed_total, 125)
