"""The gripper planner: ranked, collision-free gripper poses on a stiffness map (``tw_plan``)."""
from __future__ import annotations

import json
import os
import warnings
from ctypes import byref, c_void_p

from . import _abi
from ._abi import lib
from ._progress import Progress
from .grasp import Grasps, grasps_from_set
from .gripper import Gripper
from .scores import rank_options
from .stiffness_map import map_handle
from .units import parse_quantity


def plan(smap, gripper: Gripper, contact=None, force=10.0, top=20, approaches=None, seed=1,
         contact_config=None, pregrasp_margin=0.01, approach_distance=0.05, approach_step=0.0,
         contact_clearance=5e-4, max_pairs=0, threads=0, ground=True, progress=None, model=None,
         nonlinear_top=10, order=1, **options) -> Grasps:
    """Ranked gripper poses on a stiffness map: each :class:`thinwall.Grasp` carries the root
    pose (4x4, object frame), width, joint values by name, contacts, every score component,
    deformation and provenance. ``contact`` is a plugin name or path (default flat_pad, or
    point_tip for pads without area); ``contact_config`` a dict or JSON string of its settings;
    ``ground``: the object stands on the plane through its lowest point along ``up`` and the
    gripper may not reach below it; ``progress``: None, True (a tqdm bar) or a callable
    ``(fraction, stage) -> bool`` (returning True cancels); ``model``, ``nonlinear_top``, ``order``:
    the nonlinear force window as in :func:`thinwall.rank_point_contacts`; other keywords are its
    score/rank options.
    A :class:`thinwall.Hand` plans through :func:`thinwall.hand.plan_hand` (its keywords)."""
    from .hand import Hand, plan_hand
    if isinstance(gripper, Hand):
        if approaches is not None:
            options["approaches"] = approaches
        return plan_hand(smap, gripper, model=model, force=force, top=top, seed=seed, threads=threads,
                         ground=ground, **options)
    struct = _abi.options(_abi.PlanOptions, lib.tw_plan_options_default)
    struct.rank = rank_options(force, gripper.width_range[1], top, **options)
    struct.approaches = 8 if approaches is None else int(approaches)
    for name, value in (("pregrasp_margin", pregrasp_margin), ("approach_distance", approach_distance),
                        ("approach_step", approach_step), ("contact_clearance", contact_clearance)):
        setattr(struct, name, parse_quantity(value, "length") if isinstance(value, str) else float(value))
    struct.seed = int(seed)
    struct.max_pairs = int(max_pairs)
    struct.threads = int(threads)
    struct.ground = 1 if ground else 0
    keep = []
    if contact is not None:
        keep.append(os.fsencode(contact))
        struct.contact = keep[-1]
    if contact_config is not None:
        text = contact_config if isinstance(contact_config, str) else json.dumps(contact_config)
        keep.append(text.encode())
        struct.contact_config = keep[-1]
    out = c_void_p()
    with Progress(progress) as callback:
        lib.tw_plan(map_handle(smap), gripper.handle, byref(struct), callback.fn, None, byref(out))
    grasps = grasps_from_set(out)
    for message in grasps.provenance.get("warnings", []):
        warnings.warn(f"thinwall.plan: {message}", RuntimeWarning, stacklevel=2)
    return grasps
