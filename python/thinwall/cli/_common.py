"""What several subcommands share: how each one's parser is made, mesh specs (a file or
``builtin:NAME``) and how they load, and JSON output of plain data."""
from __future__ import annotations

import math

from .._json import finite  # noqa: F401  (re-exported for the subcommands)

BUILTIN_PREFIX = "builtin:"


def add_subcommand(subparsers, name: str, module) -> None:
    """Add ``thinwall NAME`` from its module: SUMMARY (the line in ``thinwall --help``),
    DESCRIPTION, MAP_FILE (optional: the first argument is a .twmap stiffness map),
    add_arguments(parser) and run(args)."""
    parser = subparsers.add_parser(name, help=module.SUMMARY, description=module.DESCRIPTION)
    if getattr(module, "MAP_FILE", False):
        parser.add_argument("map", metavar="MAP.twmap", help="stiffness map file")
    module.add_arguments(parser)
    parser.set_defaults(run=module.run)
BUILTINS = ("bottle", "cup", "cylinder")

# Widest radius of each built-in shape at its defaults: a target edge becomes a resolution
# (segments around the widest ring, edge = 2 pi r / resolution) so the thickness field stays valid.
_BUILTIN_RADIUS = {"bottle": 0.035, "cup": 0.04, "cylinder": 0.03}


def builtin_name(spec: str, scale: float = 1.0):
    """The built-in shape a ``builtin:NAME`` spec names (ValueError if unknown, or if a scale is
    given: built-ins are in metres); None for a file path."""
    if not spec.startswith(BUILTIN_PREFIX):
        return None
    name = spec[len(BUILTIN_PREFIX):]
    if name not in BUILTINS:
        raise ValueError(f"unknown built-in shape '{name}' (known: {', '.join(BUILTINS)})")
    if scale != 1.0:
        raise ValueError("--scale does not apply to built-in shapes (they are in metres)")
    return name


def _shape(name: str, **options):
    """(mesh, thickness field) of a built-in shape of thinwall.shapes."""
    try:
        from .. import shapes
    except ImportError as exc:
        raise ValueError(f"built-in shapes are not available: {exc}") from exc
    return getattr(shapes, name)(**options)


def load_mesh(spec: str, scale: float = 1.0, target_edge=None, **options):
    """The Mesh named by a file path or ``builtin:NAME`` (a built-in is remeshed to target_edge)."""
    from ..mesh import Mesh
    name = builtin_name(spec, scale)
    if name is None:
        return Mesh.load(spec, scale=scale, target_edge=target_edge, **options)
    mesh, _thickness = _shape(name)
    return mesh.remesh(target_edge) if target_edge is not None else mesh


def mesh_and_thickness(spec: str, scale: float = 1.0, target_edge=None, thickness=None):
    """The mesh of a spec with its wall thickness (metres: a float or a per-vertex array): the
    given thickness, else a built-in shape's own field (the shape is regenerated at the
    resolution matching target_edge, so the field stays valid), else 0.35 mm."""
    name = builtin_name(spec, scale)
    if name is None:
        mesh = load_mesh(spec, scale=scale, target_edge=target_edge)
        return mesh, 3.5e-4 if thickness is None else thickness
    options = {}
    if target_edge is not None:
        if not target_edge > 0:
            raise ValueError(f"--target-edge must be positive, got {target_edge}")
        options["resolution"] = int(round(2 * math.pi * _BUILTIN_RADIUS[name] / target_edge))
        from .. import shapes
        if options["resolution"] > shapes.MAX_RESOLUTION:
            raise ValueError(f"--target-edge {target_edge} is finer than the built-in {name} "
                             f"supports (resolution {options['resolution']} > {shapes.MAX_RESOLUTION}, "
                             f"about {2 * math.pi * _BUILTIN_RADIUS[name] / shapes.MAX_RESOLUTION * 1000:.2g} mm)")
    mesh, field = _shape(name, **options)
    return mesh, field if thickness is None else thickness


