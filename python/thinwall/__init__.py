"""thinwall: grasp planning for thin-walled deformable objects.

A Python front end over the libthinwall C ABI (ctypes). Start with :class:`Mesh`,
:class:`Model` and :meth:`Model.stiffness_map`; see the README and docs/.
"""
from ._abi import HEADER_VERSION
from ._abi import lib as _lib
from .errors import (CancelledError, InternalError, InvalidArgumentError, LibraryNotFoundError,
                     MeshError, MismatchError, OutOfMemoryError, ParseError, PluginError,
                     SingularModelError, ThinwallError, ThinwallIOError, VersionMismatchError)
from .mesh import Mesh

__version__ = _lib.tw_version_string().decode()

__all__ = ["HEADER_VERSION", "__version__", "Mesh", "ThinwallError", "InvalidArgumentError",
           "ThinwallIOError", "ParseError", "MeshError", "SingularModelError", "PluginError",
           "CancelledError", "OutOfMemoryError", "InternalError", "MismatchError",
           "LibraryNotFoundError", "VersionMismatchError"]

# scores and grasps (issue 4)
from .grasp import Grasp, Grasps  # noqa: E402
from .scores import rank_point_contacts, score_maps  # noqa: E402

__all__ += ["Grasp", "Grasps", "score_maps", "rank_point_contacts"]

# finite element model (issue 3)
from .model import Model, materials  # noqa: E402

__all__ += ["Model", "materials"]

# stiffness map (issue 3)
from .stiffness_map import StiffnessMap  # noqa: E402

__all__ += ["StiffnessMap"]

# nonlinear pinch curve (issue 14)
from .pinch_curve import PinchCurve  # noqa: E402

__all__ += ["PinchCurve"]

# gripper, plugins, planner (issue 5)
from .gripper import Gripper, plan, plugin_folders, plugins  # noqa: E402

__all__ += ["Gripper", "plan", "plugins", "plugin_folders"]

# solid walls and mid-surfaces (issue 15)
from .walls import MidSurface, Walls  # noqa: E402

__all__ += ["Walls", "MidSurface"]
