"""``thinwall rank MAP.twmap --contacts point``: the best grasps of a stiffness map as a table,
a JSON file (--json) and the Fig. 1-style picture with the grasps as arrows (--png).

Each contact model is one entry of PLANNERS: a function (args, smap, score keywords) -> Grasps.
"""
from __future__ import annotations

from ..units import parse_quantity
from .scores import add_score_arguments, score_keywords


def rank_point(args, smap, keywords):
    """Two ideal point tips on every antipodal vertex pair (the paper's gripper)."""
    from ..scores import rank_point_contacts
    return rank_point_contacts(smap, max_width=parse_quantity(args.max_width, "length"),
                               top=args.top, nms_distance=parse_quantity(args.nms_distance, "length"),
                               nms_angle_deg=args.nms_angle, mass=args.mass,
                               friction=args.friction, feasible_only=not args.all, **keywords)


def rank_gripper(args, smap, keywords):
    """A URDF gripper (--gripper) with a contact plugin (--contact): ranked root poses; a URDF
    that is no parallel jaw but a hand (three or more fingers) plans as a hand."""
    from ..errors import ParseError
    from ..gripper import Gripper
    from ..planner import plan
    try:
        gripper = Gripper.from_urdf(args.gripper, config=args.gripper_config)
    except ParseError as jaw_error:
        from ..hand import Hand, plan_hand
        try:
            hand = Hand.from_urdf(args.gripper, config=args.gripper_config)
        except ParseError as hand_error:
            raise ParseError(f"{jaw_error}; as a hand: {hand_error}") from None
        args.loaded_gripper = hand
        return plan_hand(smap, hand, top=args.top, seed=args.seed, ground=not args.no_ground,
                         approaches=args.approaches,
                         nms_distance=parse_quantity(args.nms_distance, "length"),
                         nms_angle_deg=args.nms_angle, friction=args.friction,
                         epsilon_weight=args.epsilon_weight, palm_contact=args.palm_contact,
                         closure_first=not args.any_closure,
                         forces=args.forces, mass=args.mass, **keywords)
    args.loaded_gripper = gripper
    return plan(smap, gripper, contact=args.contact, top=args.top, approaches=args.approaches,
                seed=args.seed, ground=not args.no_ground, nms_distance=parse_quantity(args.nms_distance, "length"),
                nms_angle_deg=args.nms_angle, mass=args.mass, friction=args.friction,
                feasible_only=not args.all, **keywords)


PLANNERS = {"point": rank_point, "gripper": rank_gripper}


SUMMARY = "rank grasps on a stiffness map by the paper's score"
DESCRIPTION = ("Rank grasps of a .twmap stiffness map: every candidate scored by S_G, "
               "near-duplicates suppressed, the best printed as a table.")
MAP_FILE = True  # the first argument is a .twmap stiffness map


def add_arguments(parser) -> None:
    """The arguments of ``thinwall rank``."""
    parser.add_argument("--contacts", choices=sorted(PLANNERS), default="point",
                        help="contact model: 'point' = two ideal fingertips (default)")
    parser.add_argument("--top", type=int, default=20, help="grasps kept (default 20; 0 = all)")
    parser.add_argument("--max-width", default="85mm", help="largest opening (default 85mm)")
    parser.add_argument("--nms-distance", default="2cm",
                        help="suppress grasps whose centre is closer than this to a better one "
                             "with a similar axis (default 2cm; 0 = off)")
    parser.add_argument("--nms-angle", type=float, default=30.0,
                        help="axes within this many degrees count as similar (default 30)")
    parser.add_argument("--mass", type=float, default=0.2,
                        help="object mass with contents, kg, for the force window (default 0.2)")
    parser.add_argument("--friction", type=float, default=0.5,
                        help="friction coefficient finger-object (default 0.5)")
    parser.add_argument("--all", action="store_true",
                        help="keep grasps whose force window is empty (default: drop them)")
    parser.add_argument("--gripper", metavar="URDF",
                        help="rank poses of this URDF gripper (collision-checked) instead of "
                             "ideal point tips")
    parser.add_argument("--gripper-config", metavar="OVERRIDE.json",
                        help="gripper override file (default: <stem>.gripper.json beside it)")
    parser.add_argument("--contact", metavar="PLUGIN",
                        help="contact plugin name or path for --gripper (default flat_pad, or "
                             "point_tip for point fingers); see `thinwall plugins`")
    parser.add_argument("--approaches", type=int, default=8,
                        help="approach directions around each closing axis (default 8); for a "
                             "hand, directions on a sphere around the object")
    parser.add_argument("--seed", type=int, default=1, help="seed of the approach angles")
    parser.add_argument("--no-ground", action="store_true",
                        help="let the gripper reach below the object's lowest point (default: the "
                             "object stands on a plane there)")
    parser.add_argument("--epsilon-weight", type=float, default=0.0,
                        help="hands: rank by S_G * epsilon^w (default 0: S_G alone)")
    parser.add_argument("--palm-contact", action="store_true",
                        help="hands: the palm may touch too (a power grasp)")
    parser.add_argument("--any-closure", action="store_true",
                        help="hands: rank force-closed and open grasps together (default: the "
                             "force-closed ones, epsilon > 0, first)")
    parser.add_argument("--forces", choices=("equal", "least"), default="equal",
                        help="hands: 'least' adds the least forces holding --mass inside the "
                             "friction cones (LP, scipy) and their deformation to each grasp "
                             "(default equal: F_G along each normal only)")
    add_score_arguments(parser)
    parser.add_argument("--json", metavar="OUT.json", help="write the grasps and provenance")
    parser.add_argument("--png", metavar="FIG.png", help="write the figure with the grasps")


def run(args) -> int:
    from .. import StiffnessMap
    if args.contacts == "gripper" and not args.gripper:
        raise ValueError("--contacts gripper needs the gripper: give --gripper URDF")
    smap = StiffnessMap.load(args.map)
    keywords = score_keywords(args)
    planner = "gripper" if args.gripper else args.contacts
    grasps = PLANNERS[planner](args, smap, keywords)
    from ..hand import HandGrasps
    if isinstance(grasps, HandGrasps):
        p = grasps.provenance
        print(f"{args.map}: {len(grasps)} grasps (hand {p['hand']['name']}, {p['poses']} poses closed, "
              f"{p['scored']} collision-free with every finger touching, {p['coupled']} through the "
              f"coupling matrix)")
    elif args.gripper:
        p = grasps.provenance
        print(f"{args.map}: {len(grasps)} grasps (gripper {p['gripper']['name']}, contact "
              f"{p['contact_model']['name']}, {p['poses_checked']} poses checked, "
              f"{p['collision_free']} collision-free)")
    else:
        print(f"{args.map}: {len(grasps)} grasps ({args.contacts} contacts, "
              f"{grasps.provenance.get('candidates', '?')} candidates, "
              f"{grasps.provenance.get('feasible', '?')} feasible)")
    if grasps:
        print(grasps.table())
    if args.json:
        from ..export import grasps_document, save_document
        from ..hand import Hand
        gripper = getattr(args, "loaded_gripper", None)
        if isinstance(gripper, Hand):  # hand grasps have k contacts: their own JSON records
            save_document({"format": "thinwall.hand_grasps", "version": 1, "map": args.map,
                           "grasps": [g.record for g in grasps],
                           "provenance": grasps.provenance}, args.json)
        else:
            save_document(grasps_document(grasps, gripper, map_file=args.map,
                                          up=keywords.get("up", (0, 0, 1))), args.json)
        print(f"wrote {args.json}")
    if args.png:
        from ..plot import score_figure
        from ..scores import score_maps
        if isinstance(grasps, HandGrasps):
            from ..gripper_plot import hand_figure
            hand_figure(smap, score_maps(smap, **keywords), grasps, args.loaded_gripper,
                        path=args.png, title=args.map, up=keywords.get("up", (0, 0, 1)))
        elif args.gripper:
            from ..gripper_plot import gripper_figure
            gripper_figure(smap, score_maps(smap, **keywords), grasps, args.loaded_gripper,
                           path=args.png, title=args.map, up=keywords.get("up", (0, 0, 1)))
        else:
            score_figure(smap, score_maps(smap, **keywords), grasps, path=args.png,
                         title=args.map, up=keywords.get("up", (0, 0, 1)))
        print(f"wrote {args.png}")
    return 0
