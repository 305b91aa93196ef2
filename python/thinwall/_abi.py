"""ctypes declarations of the thinwall C ABI: every C function is declared once, here.

The library is found through ``THINWALL_LIBRARY``, then beside this package (``_lib/``), then in
the build folder of a source checkout. Its ``tw_version()`` must equal the header version this
table was written for, else :class:`VersionMismatchError` is raised at import.
"""
from __future__ import annotations

import ctypes
import os
from ctypes import (POINTER, c_char, c_char_p, c_double, c_int, c_int32, c_int64, c_size_t,
                    c_uint32, c_uint64, c_void_p)
from pathlib import Path

from . import errors

HEADER_VERSION = (0, 2, 0)  # TW_VERSION_MAJOR/MINOR/PATCH of thinwall.h this table matches

c_double_p = POINTER(c_double)
c_int32_p = POINTER(c_int32)
PROGRESS_FN = ctypes.CFUNCTYPE(c_int, c_void_p, c_double, c_char_p)

# ctypes wraps an out-of-range Python int silently (2**32 + 1 becomes 1 in a c_int32): every
# integer that crosses into C, as an argument or a struct field, is range-checked here first.
_INTEGER_TYPES = (c_int, c_int32, c_int64, c_uint32, c_uint64, c_size_t)


def _integer_range(ctype):
    bits = 8 * ctypes.sizeof(ctype)
    signed = ctype(-1).value < 0
    return (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if signed else (0, (1 << bits) - 1)


def check_integer(value, ctype, what):
    """value as an int that fits ctype, else InvalidArgumentError naming what."""
    if isinstance(value, ctypes._SimpleCData):
        value = value.value
    if isinstance(value, bool) or not isinstance(value, int):
        try:
            index = value.__index__()  # numpy integers
        except (AttributeError, TypeError):
            raise errors.InvalidArgumentError(f"{what} must be an integer, got {value!r}") from None
        value = index
    low, high = _integer_range(ctype)
    if not low <= value <= high:
        raise errors.InvalidArgumentError(f"{what} = {value} is outside the range of a C "
                                          f"{ctype.__name__} ({low}..{high})")
    return value


def _range_checked(function, name, integer_arguments):
    """function, refusing integer arguments (position -> ctype) their C type cannot hold."""
    def call(*args):
        for position, ctype in integer_arguments.items():
            if position < len(args):
                check_integer(args[position], ctype, f"{name}: argument {position + 1}")
        return function(*args)
    call.__name__ = name
    call.__wrapped__ = function
    return call


class _Struct(ctypes.Structure):
    """A structure whose integer fields refuse values their C type cannot hold."""

    def __setattr__(self, name, value):
        field_type = self._field_types().get(name)
        if field_type in _INTEGER_TYPES and not isinstance(value, bool):
            value = check_integer(value, field_type, f"option {name}")
        super().__setattr__(name, value)

    @classmethod
    def _field_types(cls):
        if "_types" not in cls.__dict__:
            cls._types = dict(cls._fields_)
        return cls._types


class PinchCurveOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("partner", c_int32), ("force_max", c_double),
                ("steps", c_int), ("follower", c_int), ("threads", c_int),
                ("max_deflection", c_double)]


class PinchCurveInfo(_Struct):
    _fields_ = [("struct_size", c_size_t), ("vertex", c_int32), ("partner", c_int32),
                ("points", c_int32), ("critical_kind", c_int32), ("critical_force", c_double),
                ("critical_deflection", c_double), ("half_stiffness_deflection", c_double),
                ("half_stiffness_force", c_double), ("linear_stiffness", c_double),
                ("axis", c_double * 3), ("completed", c_int32), ("cutbacks", c_int32),
                ("factorizations", c_int32)]


class MeshOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("scale", c_double), ("clean", c_int), ("weld", c_int),
                ("weld_tolerance", c_double), ("drop_degenerate", c_int),
                ("drop_duplicate_faces", c_int), ("orient", c_int),
                ("keep_largest_component", c_int), ("check_units", c_int),
                ("min_extent", c_double), ("max_extent", c_double), ("remesh", c_int),
                ("target_edge", c_double), ("remesh_iterations", c_int),
                ("feature_angle_deg", c_double)]


class TriangleQuality(_Struct):
    _fields_ = [("min_angle_deg", c_double), ("mean_min_angle_deg", c_double),
                ("fraction_above_20deg", c_double), ("max_aspect_ratio", c_double),
                ("mean_aspect_ratio", c_double), ("mean_edge", c_double)]


class MeshReport(_Struct):
    _fields_ = [("struct_size", c_size_t)] + [(name, c_int32) for name in (
        "input_vertices", "input_faces", "welded_vertices", "degenerate_faces_removed",
        "duplicate_faces_removed", "faces_flipped", "components", "components_removed",
        "faces_in_removed_components", "boundary_edges", "boundary_loops", "nonmanifold_edges",
        "nonmanifold_vertices", "watertight", "remeshed")] + [
        ("target_edge", c_double), ("extent", c_double * 3),
        ("quality_before", TriangleQuality), ("quality_after", TriangleQuality)]


class AntipodeOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("pinch", c_int), ("up", c_double * 3),
                ("min_distance", c_double), ("max_angle_deg", c_double),
                ("max_pinch_width", c_double)]


class WallOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("max_wall", c_double), ("max_angle_deg", c_double),
                ("escape_rays", c_int32), ("min_wall_share", c_double), ("target_edge", c_double),
                ("remesh_iterations", c_int32)]


class WallReport(_Struct):
    _fields_ = [("struct_size", c_size_t), ("solid_walled", c_int32), ("count", c_int32 * 5),
                ("share", c_double * 5), ("wall_share", c_double), ("median_wall", c_double),
                ("p10_wall", c_double), ("p90_wall", c_double), ("summary", c_char * 160),
                ("warning", c_char * 480)]


class ModelOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("material", c_char_p),
                ("youngs_modulus", c_double), ("poisson_ratio", c_double),
                ("thickness", c_double), ("thickness_field", c_double_p), ("fixture", c_int),
                ("up", c_double * 3), ("base_tolerance", c_double),
                ("antipodes", AntipodeOptions), ("threads", c_int), ("surface", c_int),
                ("walls", WallOptions), ("measured_thickness", c_int)]


class ModelInfo(_Struct):
    _fields_ = [("struct_size", c_size_t), ("vertices", c_int32), ("dofs", c_int32),
                ("clamped_vertices", c_int32), ("nnz_stiffness", c_int64),
                ("nnz_factor", c_int64), ("assembly_seconds", c_double),
                ("symbolic_seconds", c_double), ("numeric_seconds", c_double),
                ("youngs_modulus", c_double), ("poisson_ratio", c_double),
                ("min_thickness", c_double), ("max_thickness", c_double),
                ("surface", c_int32), ("inner_vertices", c_int32), ("wall_median", c_double),
                ("wall_share", c_double), ("self_pinch_share", c_double),
                ("factor_flops", c_double), ("inversion_flops", c_double),
                ("paired_vertices", c_int32), ("reused_analysis", c_int32)]


class BlasInfo(_Struct):
    _fields_ = [("struct_size", c_size_t), ("library", c_char * 256), ("config", c_char * 128),
                ("core", c_char * 32), ("recommended_core", c_char * 32), ("generic", c_int),
                ("threads", c_int), ("dgemm_gflops", c_double)]


class ReferenceFactorization(_Struct):
    _fields_ = [("struct_size", c_size_t), ("analyse_seconds", c_double),
                ("factor_seconds", c_double), ("nnz_factor", c_int64), ("flops", c_double)]


class StiffnessOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("force", c_double), ("method", c_int), ("block_size", c_int), ("threads", c_int)]


# ---- scores and grasps: structs
# Score weights, ranking options and one ranked grasp.
class ScoreOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("force", c_double), ("w_d", c_double),
                ("w_n", c_double), ("w_c", c_double), ("w_h", c_double),
                ("delta_max", c_double), ("radius", c_double), ("up", c_double * 3),
                ("curvature_unit", c_double), ("neighbourhood", c_int), ("threads", c_int)]


class RankOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("scores", ScoreOptions), ("max_width", c_double),
                ("top", c_int32), ("nms_distance", c_double), ("nms_angle_deg", c_double),
                ("mass", c_double), ("friction", c_double), ("feasible_only", c_int)]


class Grasp(_Struct):
    _fields_ = [("struct_size", c_size_t), ("pose", c_double * 16), ("width", c_double),
                ("contact", c_double * 6), ("normal", c_double * 6), ("centre", c_double * 3),
                ("axis", c_double * 3), ("S_d", c_double), ("S_n", c_double),
                ("S_c", c_double), ("S_h", c_double), ("S_G", c_double),
                ("S_n_contact", c_double * 2), ("S_c_contact", c_double * 2),
                ("overlap", c_double * 2), ("deformation", c_double), ("force", c_double),
                ("force_min", c_double), ("force_max", c_double), ("feasible", c_int32),
                ("vertex", c_int32 * 2), ("joint_count", c_int32), ("nonlinear", c_int32),
                ("buckles_below_grip_force", c_int32), ("limit_force", c_double),
                ("force_max_linear", c_double), ("grasp_frame", c_double * 16)]


class NonlinearWindowOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("top", c_int32), ("order", c_int), ("steps", c_int),
                ("threads", c_int), ("scores", ScoreOptions)]


# ---- gripper, plugins, planner: structs
# Gripper loading and description, plugin info and contact queries, planner options.
class GripperOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("config_path", c_char_p), ("package_path", c_char_p),
                ("ignore_self_collision", c_int)]


class JointInfo(_Struct):
    _fields_ = [("struct_size", c_size_t), ("name", c_char_p), ("parent", c_char_p),
                ("child", c_char_p), ("type", c_int32), ("role", c_int32), ("lower", c_double),
                ("upper", c_double), ("axis", c_double * 3), ("mimic", c_char_p),
                ("multiplier", c_double), ("offset", c_double)]


class PadInfo(_Struct):
    _fields_ = [("struct_size", c_size_t), ("link", c_char_p), ("centre", c_double * 3),
                ("normal", c_double * 3), ("width_axis", c_double * 3),
                ("height_axis", c_double * 3), ("width", c_double), ("height", c_double)]


class GripperInfo(_Struct):
    _fields_ = [("struct_size", c_size_t), ("name", c_char_p), ("root_link", c_char_p),
                ("closing_joint", c_char_p), ("link_count", c_int32), ("joint_count", c_int32),
                ("width_min", c_double), ("width_max", c_double), ("closing", c_double * 3),
                ("approach", c_double * 3), ("derivation", c_char_p)]


class PluginInfo(_Struct):
    _fields_ = [("struct_size", c_size_t), ("name", c_char_p), ("description", c_char_p),
                ("path", c_char_p), ("abi_version", c_uint32)]


class ContactQuery(_Struct):
    _fields_ = [("struct_size", c_size_t), ("pad_pose", c_double * 16), ("pad_width", c_double),
                ("pad_height", c_double), ("force", c_double), ("point_count", c_int32),
                ("points", c_double_p), ("normals", c_double_p), ("areas", c_double_p),
                ("contact_index", c_int32)]


class ContactResult(_Struct):
    _fields_ = [("struct_size", c_size_t), ("weights", c_double_p), ("overlap", c_double),
                ("normal", c_double * 3), ("point", c_double * 3), ("area", c_double),
                ("message", c_char * 256)]


class PlanOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("rank", RankOptions), ("approaches", c_int32),
                ("pregrasp_margin", c_double), ("approach_distance", c_double),
                ("approach_step", c_double), ("contact_clearance", c_double),
                ("seed", c_uint64), ("contact", c_char_p), ("contact_config", c_char_p),
                ("max_pairs", c_int32), ("threads", c_int), ("ground", c_int)]


# ---- hands: structs
# Options of the hand planner.
class HandPlanOptions(_Struct):
    _fields_ = [("struct_size", c_size_t), ("scores", ScoreOptions), ("approaches", c_int32),
                ("rolls", c_int32), ("spreads", c_int32), ("depths", c_int32),
                ("clearance", c_double), ("standoff", c_double), ("tolerance", c_double),
                ("palm_contact", c_int), ("min_contacts", c_int32), ("friction", c_double),
                ("cone_edges", c_int32), ("epsilon_weight", c_double), ("top", c_int32),
                ("nms_distance", c_double), ("nms_angle_deg", c_double), ("shortlist", c_int32),
                ("seed", c_uint64), ("threads", c_int), ("ground", c_int),
                ("closure_first", c_int)]


PLUGIN_FOUND_FN = ctypes.CFUNCTYPE(c_int, c_void_p, c_char_p, POINTER(PluginInfo), c_char_p)


# (name, argtypes, restype). restype c_int means a tw_status, checked by _check.
_STATUS = "status"
_FUNCTIONS = [
    # ---- version and errors
    # Which library runs, and the message of the last failure.
    ("tw_version", [], c_int),
    ("tw_version_string", [], c_char_p),
    ("tw_last_error", [], c_char_p),
    ("tw_status_name", [c_int], c_char_p),
    # ---- mesh
    # Loading, cleaning, remeshing, views, neighbourhoods and antipodes.
    ("tw_mesh_options_default", [POINTER(MeshOptions)], None),
    ("tw_mesh_load", [c_char_p, POINTER(MeshOptions), POINTER(c_void_p)], _STATUS),
    ("tw_mesh_create", [c_double_p, c_int32, c_int32_p, c_int32, POINTER(MeshOptions),
                        POINTER(c_void_p)], _STATUS),
    ("tw_mesh_remesh", [c_void_p, c_double, POINTER(MeshOptions), POINTER(c_void_p)], _STATUS),
    ("tw_mesh_save", [c_void_p, c_char_p], _STATUS),
    ("tw_mesh_release", [c_void_p], None),
    ("tw_mesh_size", [c_void_p, c_int32_p, c_int32_p], _STATUS),
    ("tw_mesh_vertices", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_mesh_faces", [c_void_p, POINTER(c_int32_p)], _STATUS),
    ("tw_mesh_normals", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_mesh_areas", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_mesh_get_report", [c_void_p, POINTER(MeshReport)], _STATUS),
    ("tw_mesh_hash", [c_void_p, c_char * 17], _STATUS),
    ("tw_mesh_neighbours", [c_void_p, c_double, POINTER(c_void_p)], _STATUS),
    ("tw_neighbours_view", [c_void_p, POINTER(POINTER(c_int64)), POINTER(c_int32_p)], _STATUS),
    ("tw_neighbours_release", [c_void_p], None),
    ("tw_antipode_options_default", [POINTER(AntipodeOptions)], None),
    ("tw_mesh_antipodes", [c_void_p, POINTER(AntipodeOptions), c_int32_p, c_double_p,
                           c_double_p, c_int32_p], _STATUS),
    # ---- materials and model
    # Material presets and the factored shell model.
    ("tw_material_preset", [c_char_p, c_double_p, c_double_p, c_double_p], _STATUS),
    ("tw_material_names", [], c_char_p),
    # ---- solid walls and mid-surfaces
    # Wall analysis and the mid-surface a shell model is built on.
    ("tw_wall_options_default", [POINTER(WallOptions)], None),
    ("tw_mesh_walls", [c_void_p, POINTER(WallOptions), c_double_p, c_int32_p, POINTER(WallReport)],
     _STATUS),
    ("tw_mesh_midsurface", [c_void_p, POINTER(WallOptions), POINTER(c_void_p)], _STATUS),
    ("tw_midsurface_release", [c_void_p], None),
    ("tw_midsurface_mesh", [c_void_p, POINTER(c_void_p)], _STATUS),
    ("tw_midsurface_thickness", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_midsurface_map", [c_void_p, POINTER(c_int32_p), POINTER(c_double_p), POINTER(c_double_p),
                           POINTER(c_int32_p)], _STATUS),
    ("tw_model_options_default", [POINTER(ModelOptions)], None),
    ("tw_model_create", [c_void_p, POINTER(ModelOptions), PROGRESS_FN, c_void_p,
                         POINTER(c_void_p)], _STATUS),
    ("tw_model_release", [c_void_p], None),
    ("tw_model_get_info", [c_void_p, POINTER(ModelInfo)], _STATUS),
    ("tw_model_mesh", [c_void_p, POINTER(c_void_p)], _STATUS),
    ("tw_model_solve_contacts", [c_void_p, c_int32, c_int32_p, c_double_p, c_double_p], _STATUS),
    ("tw_model_coupling", [c_void_p, c_int32, c_int32_p, c_double_p, c_double_p, c_double_p],
     _STATUS),
    # ---- nonlinear pinch curve
    # Force-deflection curve of one paired pinch.
    ("tw_pinch_curve_options_default", [POINTER(PinchCurveOptions)], None),
    ("tw_model_pinch_curve", [c_void_p, c_int32, POINTER(PinchCurveOptions), PROGRESS_FN, c_void_p,
                              POINTER(c_void_p)], _STATUS),
    ("tw_pinch_curve_release", [c_void_p], None),
    ("tw_pinch_curve_get_info", [c_void_p, POINTER(PinchCurveInfo)], _STATUS),
    ("tw_pinch_curve_force", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_pinch_curve_deflection", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_pinch_curve_closing", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_pinch_curve_negative_pivots", [c_void_p, POINTER(c_int32_p)], _STATUS),
    ("tw_pinch_curve_notes", [c_void_p, POINTER(c_char_p)], _STATUS),
    # ---- stiffness map
    # Per-vertex stiffness, its views and its cache files.
    ("tw_stiffness_options_default", [POINTER(StiffnessOptions)], None),
    ("tw_stiffness_map_compute", [c_void_p, POINTER(StiffnessOptions), PROGRESS_FN, c_void_p,
                                  POINTER(c_void_p)], _STATUS),
    ("tw_stiffness_map_from_arrays", [c_void_p, c_double_p, c_int32_p, c_double,
                                      POINTER(c_void_p)], _STATUS),
    ("tw_stiffness_map_release", [c_void_p], None),
    ("tw_stiffness_map_save", [c_void_p, c_char_p], _STATUS),
    ("tw_stiffness_map_load", [c_char_p, POINTER(c_void_p)], _STATUS),
    ("tw_stiffness_map_mesh", [c_void_p, POINTER(c_void_p)], _STATUS),
    ("tw_stiffness_map_force", [c_void_p, c_double_p], _STATUS),
    ("tw_stiffness_map_stiffness", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_stiffness_map_displacement", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_stiffness_map_partner_displacement", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_stiffness_map_partner", [c_void_p, POINTER(c_int32_p)], _STATUS),
    ("tw_stiffness_map_rule", [c_void_p, POINTER(c_int32_p)], _STATUS),
    ("tw_stiffness_map_flags", [c_void_p, POINTER(c_int32_p)], _STATUS),
    ("tw_stiffness_map_compliance", [c_void_p, POINTER(c_double_p)], _STATUS),
    ("tw_stiffness_map_provenance", [c_void_p, POINTER(c_char_p)], _STATUS),
    # ---- scores and grasps
    # Score maps, point-contact ranking and the accessors of a grasp set.
    ("tw_score_options_default", [POINTER(ScoreOptions)], None),
    ("tw_score_maps", [c_void_p, POINTER(ScoreOptions), c_double_p, c_double_p, c_double_p,
                       c_double_p, c_double_p], _STATUS),
    ("tw_rank_options_default", [POINTER(RankOptions)], None),
    ("tw_rank_point_contacts", [c_void_p, POINTER(RankOptions), POINTER(c_void_p)], _STATUS),
    ("tw_grasp_set_release", [c_void_p], None),
    ("tw_grasp_set_size", [c_void_p, c_int32_p], _STATUS),
    ("tw_grasp_set_get", [c_void_p, c_int32, POINTER(Grasp)], _STATUS),
    ("tw_grasp_set_joints", [c_void_p, c_int32, c_int32_p, POINTER(POINTER(c_char_p)),
                             POINTER(c_double_p)], _STATUS),
    ("tw_grasp_set_provenance", [c_void_p, POINTER(c_char_p)], _STATUS),
    # ---- grasps: higher-order force window
    # The nonlinear pinch curve applied to the first grasps of a set.
    ("tw_nonlinear_window_options_default", [POINTER(NonlinearWindowOptions)], None),
    ("tw_grasp_set_nonlinear_window", [c_void_p, c_void_p, POINTER(NonlinearWindowOptions),
                                       PROGRESS_FN, c_void_p, POINTER(c_void_p)], _STATUS),
    ("tw_grasp_set_curve", [c_void_p, c_int32, POINTER(c_void_p)], _STATUS),
    # ---- gripper, plugins, planner
    # URDF grippers, contact-patch plugins and the gripper planner.
    ("tw_gripper_options_default", [POINTER(GripperOptions)], None),
    ("tw_gripper_load", [c_char_p, POINTER(GripperOptions), POINTER(c_void_p)], _STATUS),
    ("tw_gripper_release", [c_void_p], None),
    ("tw_gripper_get_info", [c_void_p, POINTER(GripperInfo)], _STATUS),
    ("tw_gripper_joint", [c_void_p, c_int32, POINTER(JointInfo)], _STATUS),
    ("tw_gripper_link", [c_void_p, c_int32, POINTER(c_char_p), c_int32_p], _STATUS),
    ("tw_gripper_pad", [c_void_p, c_int32, POINTER(PadInfo)], _STATUS),
    ("tw_gripper_joint_values", [c_void_p, c_double, c_double_p], _STATUS),
    ("tw_gripper_width_at", [c_void_p, c_double, c_double_p], _STATUS),
    ("tw_gripper_tcp", [c_void_p, c_double, c_double_p], _STATUS),
    ("tw_gripper_pose_at", [c_void_p, c_double, c_double_p, c_double_p], _STATUS),
    ("tw_gripper_link_surface", [c_void_p, c_int32, c_int32_p, c_int32_p, c_double_p, c_int32_p],
     _STATUS),
    ("tw_gripper_collides", [c_void_p, c_void_p, c_double_p, c_double, c_int32_p, c_int32_p],
     _STATUS),
    ("tw_gripper_distance", [c_void_p, c_void_p, c_double_p, c_double, c_int32, c_double_p,
                             c_int32_p], _STATUS),
    ("tw_plugin_load", [c_char_p, POINTER(c_void_p)], _STATUS),
    ("tw_plugin_release", [c_void_p], None),
    ("tw_plugin_get_info", [c_void_p, POINTER(PluginInfo)], _STATUS),
    ("tw_plugins_discover", [c_char_p, PLUGIN_FOUND_FN, c_void_p], _STATUS),
    ("tw_plugin_folders", [POINTER(c_char_p)], _STATUS),
    ("tw_plugin_contact_patch", [c_void_p, c_char_p, POINTER(ContactQuery),
                                 POINTER(ContactResult)], _STATUS),
    ("tw_plan_options_default", [POINTER(PlanOptions)], None),
    ("tw_plan", [c_void_p, c_void_p, POINTER(PlanOptions), PROGRESS_FN, c_void_p,
                 POINTER(c_void_p)], _STATUS),
    # ---- hands
    # Multi-finger hands: closing, distances, planning, epsilon.
    ("tw_hand_load", [c_char_p, POINTER(GripperOptions), POINTER(c_void_p)], _STATUS),
    ("tw_hand_release", [c_void_p], None),
    ("tw_hand_describe", [c_void_p, POINTER(c_char_p)], _STATUS),
    ("tw_hand_joint_values", [c_void_p, c_double, c_double_p, c_double_p], _STATUS),
    ("tw_hand_link_poses", [c_void_p, c_double_p, c_double_p], _STATUS),
    ("tw_hand_link_surface", [c_void_p, c_int32, c_int32_p, c_int32_p, c_double_p, c_int32_p],
     _STATUS),
    ("tw_hand_close", [c_void_p, c_void_p, c_double_p, c_double, c_double, c_double_p, c_int32_p,
                       c_double_p], _STATUS),
    ("tw_hand_distance", [c_void_p, c_void_p, c_double_p, c_double_p, c_int32, c_double_p],
     _STATUS),
    ("tw_hand_plan_options_default", [POINTER(HandPlanOptions)], None),
    ("tw_hand_plan", [c_void_p, c_void_p, c_void_p, POINTER(HandPlanOptions), PROGRESS_FN,
                      c_void_p, POINTER(c_void_p)], _STATUS),
    ("tw_hand_grasp_set_release", [c_void_p], None),
    ("tw_hand_grasp_set_size", [c_void_p, c_int32_p], _STATUS),
    ("tw_hand_grasp_set_json", [c_void_p, POINTER(c_char_p)], _STATUS),
    ("tw_ferrari_canny", [c_int32, c_double_p, c_double_p, c_double, c_int32, c_double_p, c_double,
                          c_double_p], _STATUS),
    ("tw_model_contact_deformation", [c_void_p, c_int32, c_int32_p, c_double_p, c_double_p,
                                      c_double_p], _STATUS),
    # ---- BLAS kernel and reference timing
    # Which BLAS runs, and the factorization other timings are stated against.
    ("tw_blas_get_info", [c_double, POINTER(BlasInfo)], _STATUS),
    ("tw_model_time_reference", [c_void_p, POINTER(ReferenceFactorization)], _STATUS),
]


def _library_candidates():
    env = os.environ.get("THINWALL_LIBRARY")
    if env:
        yield Path(env)
        return
    here = Path(__file__).resolve().parent
    yield here / "_lib" / "libthinwall.so"
    yield here.parent.parent / "build" / "lib" / "libthinwall.so"


def _load_library():
    tried = []
    for path in _library_candidates():
        tried.append(str(path))
        if path.is_file():
            try:
                return ctypes.CDLL(str(path)), path
            except OSError as exc:
                raise errors.LibraryNotFoundError(f"cannot load {path}: {exc}") from exc
    raise errors.LibraryNotFoundError(
        "libthinwall.so not found (tried " + ", ".join(tried) +
        "); build it with `make build` or point THINWALL_LIBRARY at it")


lib, library_path = _load_library()


def _check(status, function, args):
    if status != 0:
        message = lib.tw_last_error().decode("utf-8", "replace")
        raise errors.error_for_status(status, message or f"{function.__name__} failed")
    return status


def _declare(table):
    for name, argtypes, restype in table:
        try:
            function = getattr(lib, name)
        except AttributeError:
            raise errors.VersionMismatchError(
                f"{library_path} has no function {name}: it is older than this Python package; "
                "rebuild it (`make build`)") from None
        function.argtypes = argtypes
        if restype == _STATUS:
            function.restype = c_int
            function.errcheck = _check
        else:
            function.restype = restype
        integers = {i: t for i, t in enumerate(argtypes) if t in _INTEGER_TYPES}
        if integers:
            setattr(lib, name, _range_checked(function, name, integers))


_declare(_FUNCTIONS)


def _check_version():
    expected = HEADER_VERSION[0] * 10000 + HEADER_VERSION[1] * 100 + HEADER_VERSION[2]
    found = lib.tw_version()
    if found != expected:
        raise errors.VersionMismatchError(
            f"{library_path} is libthinwall {lib.tw_version_string().decode()} ({found}) but this "
            f"Python package was written for {'.'.join(map(str, HEADER_VERSION))} ({expected})")


_check_version()


def options(struct_type, default_function):
    """A new option struct filled by the library's ``*_options_default`` function."""
    value = struct_type()
    value.struct_size = ctypes.sizeof(struct_type)
    default_function(ctypes.byref(value))
    return value


def out_struct(struct_type):
    """A zeroed output struct with its struct_size set."""
    value = struct_type()
    value.struct_size = ctypes.sizeof(struct_type)
    return value
