"""thinwall: grasp planning for thin-walled deformable objects.

A Python front end over the libthinwall C ABI (ctypes). Start with :class:`Mesh`,
:class:`Model` and :meth:`Model.stiffness_map`; see the README and docs/.
"""
# OpenBLAS chooses its kernel when it loads: choose it for this CPU before anything loads it.
from . import _blas_core

_blas_core.choose_before_load()

from ._abi import HEADER_VERSION  # noqa: E402
from ._abi import lib as _lib  # noqa: E402
from .errors import (CancelledError, InternalError, InvalidArgumentError, LibraryNotFoundError,
                     MeshError, MismatchError, OutOfMemoryError, ParseError, PluginError,
                     SingularModelError, ThinwallError, ThinwallIOError, VersionMismatchError)
from .mesh import Mesh

__version__ = _lib.tw_version_string().decode()

__all__ = ["HEADER_VERSION", "__version__", "Mesh", "ThinwallError", "InvalidArgumentError",
           "ThinwallIOError", "ParseError", "MeshError", "SingularModelError", "PluginError",
           "CancelledError", "OutOfMemoryError", "InternalError", "MismatchError",
           "LibraryNotFoundError", "VersionMismatchError"]

# scores and grasps
# The paper's score maps and the ranked two-contact grasps.
from .grasp import Grasp, Grasps  # noqa: E402
from .scores import rank_point_contacts, score_maps  # noqa: E402

__all__ += ["Grasp", "Grasps", "score_maps", "rank_point_contacts"]

# finite element model
# The factored thin-shell model of a mesh (material, thickness, fixture).
from .model import Model, materials  # noqa: E402

__all__ += ["Model", "materials"]

# stiffness map
# Per-vertex stiffness under paired pinch loads, cached in .twmap files.
from .stiffness_map import StiffnessMap  # noqa: E402

__all__ += ["StiffnessMap"]

# nonlinear pinch curve
# Geometrically nonlinear force-deflection curve of one paired pinch.
from .pinch_curve import PinchCurve  # noqa: E402

__all__ += ["PinchCurve"]

# gripper, plugins, planner
# URDF grippers, contact-patch plugins and the gripper planner.
from .gripper import Gripper  # noqa: E402
from .planner import plan  # noqa: E402
from .plugins import plugin_folders, plugins  # noqa: E402

__all__ += ["Gripper", "plan", "plugins", "plugin_folders"]

# hands
# Multi-finger hands: closing, the hand planner, Ferrari-Canny epsilon.
from .hand import Hand, HandGrasps, ferrari_canny  # noqa: E402

__all__ += ["Hand", "HandGrasps", "ferrari_canny"]

# built-in shapes
# The built-in test objects, as the README uses them (thinwall.shapes.bottle()).
from . import shapes  # noqa: E402

__all__ += ["shapes"]

# solid walls and mid-surfaces
# Wall analysis of solid-walled scans and their mid-surface.
from .walls import MidSurface, Walls  # noqa: E402

__all__ += ["Walls", "MidSurface"]

# system information
# The BLAS the library runs on (and a warning when it is the generic kernel).
from .system import blas_info, warn_if_generic_blas  # noqa: E402

__all__ += ["blas_info"]
warn_if_generic_blas()
