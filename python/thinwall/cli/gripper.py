"""``thinwall gripper URDF``: load a gripper and print its joints, the derived fingers (pad links,
contact faces, axes), the width range and the pad sizes."""
from __future__ import annotations

from .._files import json_text


SUMMARY = "load a URDF gripper and print its parallel-jaw model"
DESCRIPTION = ("Load a URDF (urdfdom; meshes via assimp), derive the parallel jaw (closing "
               "joint, pads, contact faces, axes, width range) and print it.")


def add_arguments(parser) -> None:
    """The arguments of ``thinwall gripper``."""
    parser.add_argument("urdf", metavar="URDF", help="gripper URDF file")
    parser.add_argument("--config", metavar="OVERRIDE.json",
                        help="override file (default: <stem>.gripper.json beside the URDF)")
    parser.add_argument("--package-path", metavar="DIRS",
                        help="colon-separated folders for package:// URIs (then ROS_PACKAGE_PATH)")
    parser.add_argument("--keep-self-collision", action="store_true",
                        help="do not ignore *_sc self-collision links")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead")


def run(args) -> int:
    from ..gripper import Gripper
    g = Gripper.from_urdf(args.urdf, config=args.config, package_path=args.package_path,
                          ignore_self_collision=not args.keep_self_collision)
    if not args.json:
        print(g.describe())
        return 0
    print(json_text({
        "urdf": g.path, "name": g.name, "root_link": g.root_link, "closing_joint": g.closing_joint,
        "width_range": list(g.width_range), "closing_axis": g.closing_axis.tolist(),
        "approach_axis": g.approach_axis.tolist(), "derivation": g.derivation,
        "ignored_links": g.ignored_links,
        "pads": [{"link": p.link, "centre": p.centre.tolist(), "normal": p.normal.tolist(),
                  "width_axis": p.width_axis.tolist(), "height_axis": p.height_axis.tolist(),
                  "width": p.width, "height": p.height} for p in g.pads],
        "joints": [{"name": j.name, "type": j.type, "role": j.role, "parent": j.parent,
                    "child": j.child, "lower": j.lower, "upper": j.upper, "mimic": j.mimic,
                    "multiplier": j.multiplier, "offset": j.offset} for j in g.joints],
    }, indent=1))
    return 0
