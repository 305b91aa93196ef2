"""``thinwall export GRASPS.json --format F``: a grasps JSON (``rank --json``, ``batch``) in a
learning pipeline's format (thinwall.export, docs/databases.md)."""
from __future__ import annotations


SUMMARY = "grasps JSON to ACRONYM HDF5, graspnetAPI, Contact-GraspNet or MoveIt"
DESCRIPTION = ("Convert a thinwall grasps JSON to another convention's gripper frame and "
               "file layout: acronym (.h5), graspnet (GraspGroup .npy), contact_graspnet "
               "(.npz), moveit (moveit_msgs/Grasp .yaml or .json).")


def add_arguments(parser) -> None:
    """The arguments of ``thinwall export``."""
    from ..export import FORMATS
    parser.add_argument("grasps", metavar="GRASPS.json", help="grasps document")
    parser.add_argument("--format", required=True, choices=sorted(FORMATS))
    parser.add_argument("-o", "--output", metavar="FILE",
                        help="output file (default GRASPS.<format>.<suffix> beside the JSON)")
    parser.add_argument("--object-id", type=int, default=-1, help="graspnet object_id (default -1)")
    parser.add_argument("--frame-id", default="object", help="moveit frame of the object (default object)")
    parser.add_argument("--acronym-success-from-feasible", action="store_true",
                        help="acronym: also write grasps/qualities/flex/object_in_gripper as 1 where "
                             "the force window is non-empty (for readers that need it; not a simulation)")


def run(args) -> int:
    from .. import export
    document = export.load_document(args.grasps)
    path = args.output or export.default_path(args.grasps, args.format)
    options = {"graspnet": {"object_id": args.object_id},
               "moveit": {"object_frame": args.frame_id},
               "acronym": {"success_from_feasible": args.acronym_success_from_feasible}}.get(args.format, {})
    export.export(document, args.format, path, **options)
    print(f"{args.grasps}: {len(document['grasps'])} grasps written to {path} ({args.format})")
    return 0
