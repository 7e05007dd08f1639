"""Hostile meshes and parameters for every filter of the plugin (MaterialDeform,
AnisotropicDeform, LearnStiffness, PaintStiffness), table-driven.

Every case names an input (a file of Testing/Hostile/data, written by make_corpus.py, or a
generator), a filter, its properties and the expected outcome: an error whose text contains
given substrings naming the culprit, or success with given warnings. For every case: the
process must not crash, the case must end within CASE_TIMEOUT seconds, and every output is
empty or finite (points and every numeric point, cell and field array).

    pvpython TestHostileInputs.py /path/to/MaterialDeformation.so [case ...]

The parent runs the cases in a child pvpython (HOSTILE_PVPYTHON, else `pvpython` on PATH)
that reports each case as it goes; a child that dies (crash) or goes quiet for longer than
CASE_TIMEOUT (hang) is killed, the case is recorded as CRASH or HANG, and a new child runs the
rest. A summary table is printed at the end.
"""
import collections
import json
import os
import queue
import shutil
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")
CASE_TIMEOUT = float(os.environ.get("HOSTILE_CASE_TIMEOUT", "40"))

# The tube of make_corpus.py: 12 quads around, 8 along, 2 triangles per quad: ring j is cells
# 24 j .. 24 j + 23; its points are 12 j .. 12 j + 11.
RING0 = list(range(0, 24))
RING1 = list(range(24, 48))
RING2 = list(range(48, 72))
RING7 = list(range(168, 192))
ENDS = RING0 + RING7
ALL = list(range(192))


def sel(ids, field="CELL"):
    return {"ids": list(ids), "field": field}


def nodes(*selections):
    return {"nodes": list(selections)}


TUBE = "tube.vtp"
NONFINITE = "tube_nonfinite_arrays.vtp"  # NaN, Inf, Vec3 (a nan), PNaN, TextureNaN
POSES = [f"pose_good_{s}.vtp" for s in range(4)]


def series(prefix):
    return {"series": [f"{prefix}_{s}.vtp" for s in range(4)]}


# name, filter, input, options, expectation.
#   options: sel, region, poses, props (proxy properties)
#   expectation: ("error", [substrings]) or ("ok", [warning substrings]) -- an "ok" case fails
#   on any error message; ("ok", None) also accepts any warnings.
MD, AD, LS, PS = "MaterialDeform", "AnisotropicDeform", "LearnStiffness", "PaintStiffness"
BEND = {"PinnedAnchors": [0], "AnchorRotations": [0, 0, 1, 0, 1, 0, 0, 60]}
DRAG = {"DragAnchor": 1, "TargetPosition": [3.0, 0.0, 6.0]}
CASES = [
    # ---- MaterialDeform: meshes
    ("md_empty", MD, "empty.vtp", {"sel": sel(ENDS)}, ("error", ["input mesh is empty (0 points, 0 cells)"])),
    ("md_points_no_cells", MD, "points_only.vtp", {"sel": sel(ENDS)},
     ("error", ["input mesh is empty (108 points, 0 cells)"])),
    ("md_vertices_only", MD, "verts_only.vtk", {"sel": sel(ENDS)}, ("error", ["no triangles", "108 vertices"])),
    ("md_lines_only", MD, "lines_only.vtp", {"sel": sel(ENDS)}, ("error", ["no triangles", "300 lines"])),
    ("md_quads", MD, "quads.vtp", {"sel": sel(list(range(12)) + list(range(84, 96))), "props": BEND},
     ("ok", ["96 non-triangle cells (the first is cell 0) were triangulated"])),
    ("md_quads_legacy_vtk", MD, "quads.vtk", {"sel": sel(list(range(12)) + list(range(84, 96))), "props": BEND},
     ("ok", ["96 non-triangle cells"])),
    ("md_polygons_and_strip", MD, "polygons.vtp", {"sel": sel([0, 1, 2, 3, 4, 5, 42]), "props": BEND},
     ("ok", ["43 non-triangle cells"])),
    ("md_duplicate_points", MD, "duplicate_points.vtp", {"sel": sel(ENDS), "props": BEND}, ("ok", [])),
    ("md_duplicate_cells", MD, "duplicate_cells.vtp", {"sel": sel(ENDS), "props": BEND}, ("ok", [])),
    ("md_nonmanifold_edge", MD, "nonmanifold_edge.vtp", {"sel": sel([12, 13, 14, 15, 28, 29, 30, 31]), "props": BEND},
     ("ok", [])),
    ("md_nonmanifold_vertex_one_side", MD, "nonmanifold_vertex.vtp", {"sel": sel([0, 1, 16, 17]), "props": BEND},
     ("ok", ["1 dual-graph component without an anchor (18 faces; the first cell of each: 18) keeps the identity"])),
    ("md_nonmanifold_vertex_both", MD, "nonmanifold_vertex.vtp", {"sel": sel([16, 17, 34, 35]), "props": BEND},
     ("ok", [])),
    ("md_components_anchored", MD, "two_components.vtp",
     {"sel": sel(ENDS + [192 + c for c in ENDS]), "props": {"PinnedAnchors": [0, 2],
                                                              "AnchorRotations": [0, 0, 1, 0, 1, 0, 0, 60, 0, 0, 1, 0, 0, 1, 0, 30]}},
     ("ok", [])),
    ("md_components_one_anchored", MD, "two_components.vtp", {"sel": sel(ENDS), "props": BEND},
     ("ok", ["1 connected component without an anchor (the first cell of each: 192) follows the anchored surface"])),
    ("md_components_one_anchored_keep", MD, "two_components.vtp",
     {"sel": sel(ENDS), "props": dict(BEND, FreeComponents="KeepAtRest")},
     ("ok", ["1 dual-graph component without an anchor (192 faces; the first cell of each: 192) keeps the identity",
             "1 connected component with no anchor and no fixed point (108 points; the first point of each: 108) "
             "keeps its rest positions"])),
    ("md_zero_area_faces", MD, "zero_area.vtp", {"sel": sel(ENDS), "props": BEND},
     ("ok", ["3 degenerate (zero-area) faces, the first is cell 192"])),
    ("md_zero_area_isolated", MD, "zero_area_isolated.vtp", {"sel": sel(ENDS), "props": BEND},
     ("ok", ["1 connected component without an anchor (the first cell of each: 192) follows"])),
    ("md_zero_area_isolated_keep", MD, "zero_area_isolated.vtp",
     {"sel": sel(ENDS), "props": dict(BEND, FreeComponents="KeepAtRest")},
     ("ok", ["3 points lie only on degenerate (zero-area) faces, the first points 108, 109, 110",
             "3 (the first 108, 109, 110) have none and keep their rest positions"])),
    ("md_needle_face", MD, "needle.vtp", {"sel": sel(ENDS), "props": BEND},
     ("error", ["position system", "the thinnest face is cell 192", "needle faces"])),
    ("md_needle_face_mild", MD, "needle_mild.vtp", {"sel": sel(ENDS), "props": BEND}, ("ok", [])),
    ("md_sliver_face", MD, "sliver.vtp", {"sel": sel(ENDS), "props": BEND},
     ("ok", ["1 point lies only on degenerate (zero-area) faces, the first point 108: each moves rigidly"])),
    ("md_nan_point", MD, "nan_point.vtp", {"sel": sel(ENDS)}, ("error", ["point 5", "non-finite coordinate"])),
    ("md_inf_point", MD, "inf_point.vtp", {"sel": sel(ENDS)}, ("error", ["point 7", "non-finite coordinate"])),
    ("md_nan_unused_point", MD, "nan_unused_point.vtp", {"sel": sel(ENDS)}, ("error", ["point 108", "non-finite coordinate"])),
    ("md_nan_vertex_cell_point", MD, "nan_vertex_cell.vtp", {"sel": sel(ENDS)},
     ("error", ["point 108", "non-finite coordinate"])),
    ("md_huge_1e30", MD, "huge_1e30.vtp", {"sel": sel(ENDS), "props": BEND}, ("ok", [])),
    ("md_huge_1e30_anchor_ids_scale", MD, "huge_1e30.vtp",
     {"props": {"AnchorIdArray": "AnchorEnds", "PinnedAnchors": [0, 1], "AnchorScales": [1, 1e12],
                "AnchorTranslations": [0, 0, 0, 1e30, 0, 0]}}, ("ok", [])),
    ("md_huge_offset_1e30", MD, "huge_offset_1e30.vtp", {"sel": sel(ENDS), "props": BEND},
     ("error", ["all the triangles' points coincide (at 1e+30 1e+30 1e+30)"])),
    ("md_huge_1e200", MD, "huge_1e200.vtp", {"sel": sel(ENDS), "props": BEND},
     ("error", ["bounding-box diagonal 8.48", "e+200) is outside 1e-50 to 1e50"])),
    ("md_tiny_1e-200", MD, "tiny_1e-200.vtp", {"sel": sel(ENDS), "props": BEND},
     ("error", ["bounding-box diagonal 8.48", "e-200) is outside 1e-50 to 1e50"])),
    ("md_point_id_beyond_points", MD, "bad_connectivity.vtk", {"sel": sel(ENDS)},
     ("error", ["Cell 192 uses point 113 beyond the 108 points"])),

    # ---- MaterialDeform: stiffness arrays
    ("md_shear_short_array", MD, {"gen": "short_arrays"}, {"sel": sel(ENDS), "props": {"ShearStiffness": ["CELLS", "Short"]}},
     ("error", ["Shear stiffness array 'Short'", "187 tuples", "192 cells"])),
    ("md_bending_short_point_array", MD, {"gen": "short_arrays"},
     {"sel": sel(ENDS), "props": {"BendingStiffness": ["POINTS", "PShort"]}},
     ("error", ["Bending stiffness array 'PShort'", "104 tuples", "108 points"])),
    ("md_shear_string_array", MD, TUBE, {"sel": sel(ENDS), "props": {"ShearStiffness": ["CELLS", "Str"]}},
     ("error", ["Shear stiffness array 'Str'", "not numeric"])),
    ("md_shear_missing_array", MD, TUBE, {"sel": sel(ENDS), "props": {"ShearStiffness": ["CELLS", "Nope"]}},
     ("error", ["Shear stiffness array 'Nope' is not in the input's cell data"])),
    ("md_shear_int_array", MD, TUBE, {"sel": sel(ENDS), "props": dict(BEND, ShearStiffness=["CELLS", "Int"])},
     ("ok", [])),
    ("md_bending_4_components", MD, TUBE, {"sel": sel(ENDS), "props": {"BendingStiffness": ["CELLS", "Vec4"]}},
     ("error", ["Bending stiffness array 'Vec4'", "4 components; expected 1 or 3"])),
    ("md_bending_point_3_components", MD, TUBE, {"sel": sel(ENDS), "props": {"BendingStiffness": ["POINTS", "PVec3"]}},
     ("error", ["Bending stiffness array 'PVec3' (point data) has 3 components; expected 1"])),
    ("md_bending_per_edge_nan", MD, NONFINITE, {"sel": sel(ENDS), "props": {"BendingStiffness": ["CELLS", "Vec3"]}},
     ("error", ["'Vec3' has the value nan at cell 4 component 2"])),
    ("md_bending_zero", MD, TUBE, {"sel": sel(ENDS), "props": {"BendingStiffness": ["CELLS", "Zero"]}},
     ("error", ["'Zero' has the value 0 at cell 12"])),
    ("md_bending_inf", MD, NONFINITE, {"sel": sel(ENDS), "props": {"BendingStiffness": ["CELLS", "Inf"]}},
     ("error", ["'Inf' has the value inf at cell 14"])),
    ("md_shear_point_nan", MD, NONFINITE, {"sel": sel(ENDS), "props": {"ShearStiffness": ["POINTS", "PNaN"]}},
     ("error", ["'PNaN' has the value nan at point 9"])),
    ("md_shear_point_negative", MD, TUBE, {"sel": sel(ENDS), "props": {"ShearStiffness": ["POINTS", "PNeg"]}},
     ("error", ["'PNeg' has the value -1 at point 10"])),
    ("md_per_edge_on_quads", MD, {"gen": "quads_vec3"}, {"sel": sel(list(range(12))),
                                                          "props": {"BendingStiffness": ["CELLS", "Vec3"]}},
     ("error", ["'Vec3' has 3 components (one per face edge), which needs a triangle mesh; cell 0"])),
    ("md_stiffness_ratio_1e300", MD, TUBE, {"sel": sel(ENDS), "props": dict(BEND, ShearStiffness=["CELLS", "Huge"],
                                                                             BendingStiffness=["CELLS", "Huge"])},
     ("ok", None)),
    ("md_stiffness_1e-300", MD, TUBE, {"sel": sel(ENDS), "props": dict(BEND, ShearStiffness=["CELLS", "Tiny"],
                                                                        BendingStiffness=["CELLS", "Tiny"])},
     ("ok", None)),

    # ---- MaterialDeform: anchors and selections
    ("md_anchor_whole_mesh", MD, TUBE, {"sel": sel(ALL), "props": {"AnchorRotations": [0, 0, 1, 45]}}, ("ok", [])),
    ("md_anchor_whole_mesh_pinned", MD, TUBE, {"sel": sel(ALL), "props": {"PinnedAnchors": [0], "AnchorScales": [2.0]}},
     ("ok", [])),
    ("md_anchor_ids_whole_mesh", MD, TUBE, {"props": dict(BEND, AnchorIdArray="AnchorAll")}, ("ok", [])),
    ("md_anchors_touch", MD, TUBE, {"sel": nodes(sel(RING0 + RING1), sel(RING2)), "props": BEND}, ("ok", [])),
    ("md_anchors_touch_pinned", MD, TUBE,
     {"sel": nodes(sel(RING0 + RING1), sel(RING2)),
      "props": {"PinnedAnchors": [0, 1], "AnchorTranslations": [0, 0, 0, 0, 0, 3]}}, ("ok", [])),
    ("md_anchors_overlap", MD, TUBE, {"sel": nodes(sel(RING0 + RING1), sel(RING1 + RING7)), "props": BEND},
     ("ok", ["Selection node 1 overlaps an earlier node in 24 triangles (the first in cell 24)"])),
    ("md_point_selection_no_triangle", MD, TUBE, {"sel": sel(range(12), "POINT")},
     ("error", ["Selection node 0", "selects no triangles", "three points"])),
    ("md_point_selection", MD, TUBE, {"sel": sel(list(range(24)) + list(range(84, 108)), "POINT"), "props": BEND},
     ("ok", [])),
    ("md_point_ids_beyond", MD, TUBE, {"sel": sel([10 ** 6], "POINT")},
     ("error", ["Selection node 0", "selects no triangles"])),
    ("md_cell_ids_partly_beyond", MD, TUBE, {"sel": sel(ENDS + [500, 10 ** 7]), "props": BEND},
     ("ok", ["2 cell ids beyond the input's 192 cells (the first is 500)"])),
    ("md_region_ids_beyond", MD, TUBE, {"sel": sel(ENDS), "region": sel([10 ** 7])},
     ("error", ["RegionOfInterest selects no triangles"])),
    ("md_anchor_id_gap", MD, TUBE, {"props": {"AnchorIdArray": "AnchorGap"}}, ("error", ["anchor 1 selects no cells"])),
    ("md_anchor_id_float", MD, TUBE, {"props": {"AnchorIdArray": "AnchorFloat"}},
     ("error", ["'AnchorFloat' must be an integer cell array"])),
    ("md_anchor_id_huge", MD, TUBE, {"props": {"AnchorIdArray": "AnchorHuge"}},
     ("error", ["gives cell 3 the anchor id 1e+09: too large"])),
    ("md_anchor_id_none", MD, TUBE, {"props": {"AnchorIdArray": "AnchorNone"}},
     ("error", ["'AnchorNone' marks no cell as an anchor"])),
    ("md_anchor_id_string", MD, TUBE, {"props": {"AnchorIdArray": "Str"}},
     ("error", ["Anchor id array 'Str'", "not numeric"])),
    ("md_pinned_negative", MD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [-1]}},
     ("error", ["PinnedAnchors: anchor -1 does not exist"])),
    ("md_active_anchor_beyond", MD, TUBE, {"sel": sel(ENDS), "props": {"ActiveAnchor": 7}},
     ("error", ["ActiveAnchor 7 does not exist"])),

    # ---- MaterialDeform: transforms
    ("md_angle_1e6_degrees", MD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0], "AnchorRotations": [0, 0, 1, 0, 1, 0, 0, 1e6]}},
     ("ok", [])),
    ("md_angle_1e300_degrees", MD, TUBE,
     {"sel": sel(ENDS), "props": {"PinnedAnchors": [0], "AnchorRotations": [0, 0, 1, 0, 1, 0, 0, 1e300]}},
     ("error", ["anchor 1: angle 1e+300 degrees is too large"])),
    ("md_angle_nan", MD, TUBE, {"sel": sel(ENDS), "props": {"AnchorRotations": [0, 0, 1, 0, 1, 0, 0, float("nan")]}},
     ("error", ["anchor 1", "not finite"])),
    ("md_axis_huge", MD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0], "AnchorRotations": [0, 0, 1, 0, 1e200, 1e200, 0, 90]}},
     ("ok", [])),
    ("md_axis_denormal", MD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0], "AnchorRotations": [0, 0, 1, 0, 1e-320, 0, 0, 90]}},
     ("ok", [])),
    ("md_scale_1e-12", MD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0], "AnchorScales": [1, 1e-12]}},
     ("ok", [])),
    ("md_scale_1e12", MD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0], "AnchorScales": [1, 1e12]}},
     ("ok", [])),
    ("md_scale_1e12_pinned", MD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0, 1], "AnchorScales": [1e-12, 1e12]}},
     ("ok", [])),
    ("md_scale_overflow", MD, "huge_1e30.vtp", {"sel": sel(ENDS), "props": {"PinnedAnchors": [0, 1], "AnchorScales": [1, 1e300]}},
     ("error", ["position of point", "not finite"])),
    ("md_translation_inf", MD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0], "AnchorTranslations": [float("inf"), 0, 0]}},
     ("error", ["anchor 0", "translation is not finite"])),

    # ---- MaterialDeform: drag properties
    ("drag_ok", MD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, PinnedAnchors=[0])}, ("ok", [])),
    ("drag_anchor_beyond", MD, TUBE, {"sel": sel(ENDS), "props": {"DragAnchor": 2}},
     ("error", ["DragAnchor 2 does not exist (there are 2 anchors"])),
    ("drag_target_nan", MD, TUBE, {"sel": sel(ENDS), "props": {"DragAnchor": 1, "TargetPosition": [float("nan"), 0, 0]}},
     ("error", ["DragAnchor 1", "drag target", "not finite"])),
    ("drag_target_inf", MD, TUBE, {"sel": sel(ENDS), "props": {"DragAnchor": 1, "TargetPosition": [0, float("inf"), 0]}},
     ("error", ["DragAnchor 1", "drag target", "not finite"])),
    ("drag_target_1e30", MD, TUBE, {"sel": sel(ENDS), "props": {"DragAnchor": 1, "PinnedAnchors": [0], "TargetPosition": [1e30, 0, 0]}},
     ("ok", None)),
    ("drag_functional_zero", MD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, Functional=[0, 0, 0, 0])},
     ("error", ["all functional weights are 0"])),
    ("drag_functional_negative", MD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, Functional=[1, -1, 0, 0])},
     ("error", ["Functional: the weight of Volume is -1"])),
    ("drag_functional_nan", MD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, Functional=[1, 0, float("nan"), 0])},
     ("error", ["Functional: the weight of Shape is nan"])),
    ("drag_collinear", MD, TUBE, {"sel": sel(ENDS), "props": {"DragAnchor": 1, "PinnedAnchors": [0], "TargetPosition": [0, 0, 10]}},
     ("ok", ["collinear"])),
    ("drag_fixed_zero_axis", MD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, RotationAxisMode="Fixed", RotationAxis=[0, 0, 0])},
     ("error", ["fixed rotation axis", "is zero or not finite"])),
    ("drag_angle_range_reversed", MD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, AngleRange=[1, -1])},
     ("error", ["angle range [1, -1] is not valid"])),
    ("drag_angle_range_1e6", MD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, AngleRange=[-1e6, 1e6])}, ("ok", [])),
    ("drag_brute_force_1e9_samples", MD, TUBE,
     {"sel": sel(ENDS), "props": dict(DRAG, AngleSolver="BruteForce", BruteForceSamples=10 ** 9)},
     ("error", ["brute-force samples 1000000000"])),
    ("drag_coarse_1e9_samples", MD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, CoarseSamples=10 ** 9)},
     ("error", ["coarse samples 1000000000"])),
    ("drag_free_mode_far", MD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, RotationAxisMode="Free", TargetPosition=[1e6, 1e6, 0])},
     ("ok", None)),
    ("drag_only_anchor", MD, TUBE, {"sel": sel(RING7), "props": {"DragAnchor": 0, "TargetPosition": [2, 0, 7]}}, ("ok", [])),
    ("drag_whole_mesh_anchor", MD, TUBE, {"sel": sel(ALL), "props": {"DragAnchor": 0, "TargetPosition": [2, 0, 7]}}, ("ok", [])),
    ("drag_huge_mesh", MD, "huge_1e30.vtp", {"sel": sel(ENDS), "props": {"DragAnchor": 1, "PinnedAnchors": [0],
                                                                         "TargetPosition": [3e30, 0, 6e30]}}, ("ok", [])),

    ("drag_huge_mesh_all_functionals", MD, "huge_1e30.vtp",
     {"sel": sel(ENDS), "props": {"DragAnchor": 1, "PinnedAnchors": [0], "TargetPosition": [3e30, 0, 6e30],
                                  "Functional": [1, 1, 1, 1], "AngleSolver": "BinarySearch"}}, ("ok", [])),
    ("drag_brute_force_max_samples", MD, TUBE,
     {"sel": sel(ENDS), "props": dict(DRAG, AngleSolver="BruteForce", BruteForceSamples=2000, AngleRange=[-1e6, 1e6])},
     ("ok", [])),

    # ---- AnisotropicDeform: per-axis arrays and AxesFrame
    ("ad_x_2_components", AD, TUBE, {"sel": sel(ENDS), "props": {"BendingStiffnessX": ["CELLS", "Vec2"]}},
     ("error", ["BendingStiffnessX array 'Vec2' (cell data) has 2 components"])),
    ("ad_xyz_1_component", AD, TUBE, {"sel": sel(ENDS), "props": {"BendingStiffnessXYZ": ["CELLS", "Good"]}},
     ("error", ["BendingStiffnessXYZ array 'Good' (cell data) has 1 components; expected 3 (one per axis)"])),
    ("ad_y_negative", AD, TUBE, {"sel": sel(ENDS), "props": {"BendingStiffnessY": ["CELLS", "Neg"]}},
     ("error", ["BendingStiffnessY array 'Neg' has the value -3 at cell 11"])),
    ("ad_z_point_nan", AD, NONFINITE, {"sel": sel(ENDS), "props": {"BendingStiffnessZ": ["POINTS", "PNaN"]}},
     ("error", ["BendingStiffnessZ array 'PNaN' has the value nan at point 9"])),
    ("ad_xyz_point_zero", AD, TUBE, {"sel": sel(ENDS), "props": {"BendingStiffnessXYZ": ["POINTS", "PVec3Bad"]}},
     ("error", ["BendingStiffnessXYZ array 'PVec3Bad' has the value 0 at point 6 component 1"])),
    ("ad_x_short_array", AD, {"gen": "short_arrays"}, {"sel": sel(ENDS), "props": {"BendingStiffnessX": ["CELLS", "Short"]}},
     ("error", ["BendingStiffnessX array 'Short'", "187 tuples"])),
    ("ad_x_string_array", AD, TUBE, {"sel": sel(ENDS), "props": {"BendingStiffnessX": ["CELLS", "Str"]}},
     ("error", ["BendingStiffnessX array 'Str'", "not numeric"])),
    ("ad_axes_not_orthonormal", AD, TUBE, {"sel": sel(ENDS), "props": {"AxesFrame": [1, 0, 0, 1, 0, 0, 0, 0, 1]}},
     ("error", ["AxesFrame is not orthonormal"])),
    ("ad_axes_nan", AD, TUBE, {"sel": sel(ENDS), "props": {"AxesFrame": [float("nan"), 0, 0, 0, 1, 0, 0, 0, 1]}},
     ("error", ["AxesFrame is not orthonormal"])),
    ("ad_axes_huge", AD, TUBE, {"sel": sel(ENDS), "props": {"AxesFrame": [1e300, 0, 0, 0, 1, 0, 0, 0, 1]}},
     ("error", ["AxesFrame is not orthonormal"])),
    ("ad_axes_left_handed", AD, TUBE, {"sel": sel(ENDS), "props": dict(BEND, AxesFrame=[1, 0, 0, 0, 1, 0, 0, 0, -1])},
     ("ok", [])),
    ("ad_principal_axes_symmetric", AD, TUBE, {"sel": sel(ENDS), "props": dict(BEND, AxesFromPrincipalAxes=1)},
     ("ok", ["AxesFromPrincipalAxes"])),
    ("ad_principal_axes_huge", AD, "huge_1e30.vtp",
     {"sel": sel(ENDS), "props": dict(BEND, AxesFromPrincipalAxes=1, BendingStiffnessXYZ=["POINTS", "Nope"])},
     ("error", ["BendingStiffnessXYZ array 'Nope' is not in the input's point data"])),
    ("ad_huge_1e30", AD, "huge_1e30.vtp", {"sel": sel(ENDS), "props": dict(BEND, AxesFromPrincipalAxes=1)}, ("ok", None)),
    ("ad_angle_1e6", AD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0], "AnchorRotations": [0, 0, 1, 0, 1, 1, 0, 1e6],
                                                             "BendingStiffnessX": ["CELLS", "Int"]}}, ("ok", [])),
    ("ad_scale_1e-12", AD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0], "AnchorScales": [1, 1e-12],
                                                               "BendingStiffnessXYZ": ["POINTS", "PVec3"]}}, ("ok", [])),
    ("ad_scale_1e12_pinned", AD, TUBE, {"sel": sel(ENDS), "props": {"PinnedAnchors": [0, 1], "AnchorScales": [1, 1e12],
                                                                     "AnchorRotations": [0, 0, 1, 0, 1, 1, 1, 1e6]}},
     ("ok", [])),
    ("ad_quads_per_axis", AD, "quads.vtp", {"sel": sel(list(range(12)) + list(range(84, 96))), "props": BEND},
     ("ok", ["96 non-triangle cells"])),
    ("ad_nonmanifold_vertex", AD, "nonmanifold_vertex.vtp", {"sel": sel([0, 1, 16, 17]), "props": dict(BEND, AxesFromPrincipalAxes=1)},
     ("ok", None)),
    ("ad_drag_free", AD, TUBE, {"sel": sel(ENDS), "props": dict(DRAG, PinnedAnchors=[0], RotationAxisMode="Free")}, ("ok", [])),

    # ---- LearnStiffness
    ("ls_empty_reference", LS, "empty.vtp", {"poses": POSES}, ("error", ["reference mesh (Input) is empty (0 points"])),
    ("ls_points_no_cells", LS, "points_only.vtp", {"poses": POSES},
     ("error", ["reference mesh (Input) is empty (108 points, 0 cells)"])),
    ("ls_lines_only", LS, "lines_only.vtp", {"poses": POSES}, ("error", ["no triangles", "300 lines"])),
    ("ls_quads_reference", LS, "quads.vtp", {"poses": POSES}, ("error", ["cell 0 has 4 points", "Triangulate"])),
    ("ls_polygons_and_strip", LS, "polygons.vtp", {"poses": POSES}, ("error", ["cell 42 is a triangle strip"])),
    ("ls_nan_reference_point", LS, "nan_point.vtp", {"poses": POSES}, ("error", ["eference point 5 is not finite"])),
    ("ls_nan_unused_reference_point", LS, "nan_unused_point.vtp", {"poses": ["nan_unused_point.vtp"]},
     ("error", ["eference point 108 is not finite"])),
    ("ls_zero_area_reference", LS, "zero_area.vtp", {"poses": ["zero_area.vtp"]},
     ("error", ["Reference cell 192 is degenerate"])),
    ("ls_huge_1e30", LS, "huge_1e30.vtp", {"poses": ["huge_1e30.vtp"]}, ("ok", [])),
    ("ls_huge_1e200", LS, "huge_1e200.vtp", {"poses": ["huge_1e200.vtp"]},
     ("error", ["reference mesh's size (bounding-box diagonal 8.48", "e+200) is outside 1e-50 to 1e50"])),
    ("ls_point_id_beyond_points", LS, "bad_connectivity.vtk", {"poses": ["bad_connectivity.vtk"]},
     ("error", ["eference cell 192 uses point 113, which does not exist (108 points)"])),
    ("ls_duplicate_points", LS, "duplicate_points.vtp", {"poses": ["duplicate_points.vtp"]}, ("ok", [])),
    ("ls_nonmanifold_edge", LS, "nonmanifold_edge.vtp", {"poses": ["nonmanifold_edge.vtp"], "props": {"Anisotropic": 1}},
     ("ok", [])),
    ("ls_two_components", LS, "two_components.vtp", {"poses": ["two_components.vtp"]}, ("ok", [])),
    ("ls_series_good", LS, TUBE, {"poses": series("pose_good"), "props": {"Anisotropic": 1}}, ("ok", [])),
    ("ls_series_other_topology", LS, TUBE, {"poses": series("pose_topo")},
     ("error", ["Pose at time 2 (step 3 of 4): cell 57 is the triangle"])),
    ("ls_series_other_point_count", LS, TUBE, {"poses": series("pose_count")},
     ("error", ["Pose at time 1 (step 2 of 4) has 96 points; the reference has 108"])),
    ("ls_series_nan_point", LS, TUBE, {"poses": series("pose_nan")},
     ("error", ["Pose at time 3 (step 4 of 4): point 40 is not finite"])),
    ("ls_connections_other_topology", LS, TUBE, {"poses": ["pose_good_0.vtp", "pose_topo_2.vtp", "pose_good_3.vtp"]},
     ("error", ["Pose 1: cell 57 is the triangle"])),
    ("ls_pose_scaled_1e200", LS, TUBE, {"poses": ["pose_good_0.vtp", "pose_huge.vtp"]},
     ("error", ["Pose 1: the deformation of cell 0 overflows double precision"])),
    ("ls_pose_scaled_1e12", LS, TUBE, {"poses": ["pose_good_0.vtp", "pose_scaled_1e12.vtp"]}, ("ok", [])),
    ("ls_pose_quads", LS, TUBE, {"poses": ["pose_quads.vtp"]}, ("error", ["Pose 0: cell 0 has 4 points"])),
    ("ls_pose_empty", LS, TUBE, {"poses": ["empty.vtp"]}, ("error", ["Pose 0", "no points"])),
    ("ls_pose_lines", LS, TUBE, {"poses": ["lines_only.vtp"]}, ("error", ["Pose 0 has 0 triangles; the reference has 192"])),
    ("ls_percentile_nan", LS, TUBE, {"poses": POSES, "props": {"Percentile": float("nan")}},
     ("error", ["Percentile must be in [0, 100] (it is nan)"])),
    ("ls_epsilon_nan", LS, TUBE, {"poses": POSES, "props": {"Epsilon": float("nan")}},
     ("error", ["Epsilon must be in (0, 1] (it is nan)"])),

    # ---- PaintStiffness
    ("ps_empty", PS, "empty.vtp", {}, ("error", ["input mesh is empty (0 points"])),
    ("ps_points_no_cells", PS, "points_only.vtp", {}, ("error", ["input mesh is empty (108 points, 0 cells)"])),
    ("ps_lines_only", PS, "lines_only.vtp", {}, ("error", ["no triangles", "300 lines"])),
    ("ps_value_zero", PS, TUBE, {"props": {"Value": 0.0}}, ("error", ["Value is 0"])),
    ("ps_value_inf", PS, TUBE, {"props": {"Value": float("inf")}}, ("error", ["Value is inf"])),
    ("ps_value_nan", PS, TUBE, {"props": {"Value": float("nan")}}, ("error", ["Value is nan"])),
    ("ps_default_negative", PS, TUBE, {"props": {"ArrayName": "New", "DefaultValue": -1.0}},
     ("error", ["DefaultValue is -1"])),
    ("ps_falloff_nan", PS, TUBE, {"sel": sel(RING0), "props": {"Falloff": float("nan")}}, ("error", ["Falloff is nan"])),
    # Falloff is clamped to [0, DBL_MAX] by its setter: inf is the largest falloff, not an error
    ("ps_falloff_inf", PS, TUBE, {"sel": sel(RING0), "props": {"ArrayName": "New", "Falloff": float("inf")}}, ("ok", [])),
    ("ps_falloff_1e30", PS, TUBE, {"sel": sel(RING0), "props": {"ArrayName": "New", "Falloff": 1e30}}, ("ok", [])),
    ("ps_association_5", PS, TUBE, {"props": {"Association": 5}}, ("error", ["Association 5", "unknown"])),
    ("ps_existing_2_components", PS, TUBE, {"props": {"ArrayName": "Vec2"}}, ("error", ["Array 'Vec2'", "2 components"])),
    ("ps_existing_negative", PS, TUBE, {"props": {"ArrayName": "Neg"}}, ("error", ["Array 'Neg' has the value -3 at cell 11"])),
    ("ps_existing_string", PS, TUBE, {"props": {"ArrayName": "Str"}}, ("error", ["Array 'Str'", "not numeric"])),
    ("ps_existing_short", PS, {"gen": "short_arrays"}, {"props": {"ArrayName": "Short"}},
     ("error", ["Array 'Short'", "187 tuples", "192 cells"])),
    ("ps_texture_nan", PS, NONFINITE, {"props": {"Source": "Texture", "TextureArray": ["POINTS", "TextureNaN"]}},
     ("error", ["TextureArray 'TextureNaN' has the value nan at point 20"])),
    ("ps_texture_short", PS, {"gen": "short_arrays"}, {"props": {"Source": "Texture", "TextureArray": ["POINTS", "PShort"]}},
     ("error", ["TextureArray 'PShort'", "104 tuples", "108 points"])),
    ("ps_texture_range_equal", PS, TUBE, {"props": {"Source": "Texture", "TextureArray": ["POINTS", "Texture"],
                                                     "TextureRange": [0.5, 0.5]}}, ("error", ["TextureRange is (0.5, 0.5)"])),
    ("ps_stiffness_range_negative", PS, TUBE, {"props": {"Source": "Girth", "StiffnessRange": [-1, 1]}},
     ("error", ["StiffnessRange is (-1, 1)"])),
    ("ps_multiply_overflow", PS, TUBE, {"props": {"ArrayName": "Huge", "Mode": "Multiply", "Value": 1e300}},
     ("error", ["Painting 'Huge' gives inf at cell 0"])),
    ("ps_selection_beyond", PS, TUBE, {"sel": sel([10 ** 7])}, ("error", ["selects no cell"])),
    ("ps_point_selection_no_triangle", PS, TUBE, {"sel": sel(range(12), "POINT"), "props": {"Association": "Points"}},
     ("error", ["selects no cell", "three points"])),
    ("ps_nan_point_girth", PS, "nan_point.vtp", {"props": {"Source": "Girth"}}, ("error", ["point 5", "not finite"])),
    ("ps_nan_point_constant", PS, "nan_point.vtp", {"props": {"ArrayName": "New"}}, ("error", ["point 5", "not finite"])),
    ("ps_inf_point_falloff", PS, "inf_point.vtp", {"sel": sel(RING0), "props": {"ArrayName": "New", "Falloff": 2.0}},
     ("error", ["point 7", "not finite"])),
    ("ps_girth_huge_1e30", PS, "huge_1e30.vtp", {"props": {"Source": "Girth", "OutputGirth": 1}}, ("ok", [])),
    ("ps_girth_flat_sheet", PS, "nonmanifold_vertex.vtp", {"props": {"Source": "Girth", "OutputGirth": 1}}, ("ok", None)),
    ("ps_girth_zero_area", PS, "zero_area.vtp", {"props": {"Source": "Girth", "OutputGirth": 1}}, ("ok", None)),
    ("ps_girth_duplicate_points", PS, "duplicate_points.vtp", {"props": {"Source": "Girth"}}, ("ok", None)),
    ("ps_girth_polygons", PS, "polygons.vtp", {"props": {"Source": "Girth"}}, ("ok", None)),
    ("ps_girth_nonmanifold_edge", PS, "nonmanifold_edge.vtp", {"props": {"Source": "Girth"}}, ("ok", None)),
    ("ps_falloff_two_components", PS, "two_components.vtp", {"sel": sel(RING0), "props": {"ArrayName": "New", "Falloff": 100.0}},
     ("ok", [])),
    ("ps_falloff_needle", PS, "needle.vtp", {"sel": sel(RING0), "props": {"ArrayName": "New", "Falloff": 3.0}}, ("ok", [])),
    ("ps_falloff_huge_1e30", PS, "huge_1e30.vtp", {"sel": sel(RING0), "props": {"ArrayName": "New", "Falloff": 3e30,
                                                                                 "FalloffBlend": "Geometric"}}, ("ok", [])),
    ("ps_falloff_huge_1e200", PS, "huge_1e200.vtp", {"sel": sel(RING0), "props": {"ArrayName": "New", "Falloff": 1e200}},
     ("ok", None)),
    ("ps_point_id_beyond_points", PS, "bad_connectivity.vtk", {}, ("error", ["Cell 192 uses point 113 beyond the 108 points"])),

    # ---- the supervision itself: a case that hangs and one that crashes must be caught as such
    ("selftest_hang", PS, {"gen": "hang"}, {"timeout": 5}, ("hang", None)),
    ("selftest_crash", PS, {"gen": "crash"}, {}, ("crash", None)),
]


# ------------------------------------------------------------------ child: run the cases
def child(plugin, names):
    import builtins
    import math

    import numpy as np
    from paraview import simple
    from paraview.simple import (AppendSelections, IDSelectionSource, LoadPlugin, OpenDataFile,
                                 ProgrammableFilter, Delete)
    from vtkmodules.util.misc import calldata_type
    from vtkmodules.util.vtkConstants import VTK_STRING
    from vtkmodules.vtkCommonCore import vtkDataArray

    LoadPlugin(plugin, remote=False)
    texts = []

    @calldata_type(VTK_STRING)
    def collect(obj, event, text):
        texts.append(f"{event}: {text}")

    def reader(name):
        return OpenDataFile(os.path.join(DATA, name))

    def generator(kind):
        if kind == "short_arrays":
            # stiffness arrays one would think are cell/point data of the tube, but shorter
            pf = ProgrammableFilter(Input=reader(TUBE))
            pf.Script = """
from vtkmodules.vtkCommonCore import vtkDoubleArray
inp = self.GetPolyDataInput()
out = self.GetPolyDataOutput()
out.ShallowCopy(inp)
for data, name, count in ((out.GetCellData(), 'Short', inp.GetNumberOfCells() - 5),
                          (out.GetPointData(), 'PShort', inp.GetNumberOfPoints() - 4)):
    a = vtkDoubleArray()
    a.SetName(name)
    a.SetNumberOfTuples(count)
    a.Fill(1.0)
    data.AddArray(a)
"""
            return pf
        if kind == "quads_vec3":
            pf = ProgrammableFilter(Input=reader("quads.vtp"))
            pf.Script = """
from vtkmodules.vtkCommonCore import vtkDoubleArray
inp = self.GetPolyDataInput()
out = self.GetPolyDataOutput()
out.ShallowCopy(inp)
a = vtkDoubleArray()
a.SetName('Vec3')
a.SetNumberOfComponents(3)
a.SetNumberOfTuples(inp.GetNumberOfCells())
a.Fill(1.0)
out.GetCellData().AddArray(a)
"""
            return pf
        if kind in ("hang", "crash"):
            pf = ProgrammableFilter(Input=reader(TUBE))
            pf.Script = "import time\nwhile True: time.sleep(0.1)" if kind == "hang" else "import os\nos.abort()"
            return pf
        raise ValueError(kind)

    def selection(spec):
        if spec is None:
            return None
        if "nodes" in spec:
            return AppendSelections(Input=[selection(s) for s in spec["nodes"]])
        ids = []
        for i in spec["ids"]:
            ids += [0, i]
        return IDSelectionSource(IDs=ids, FieldType=spec["field"])

    def finite_output(data):
        """None if every point and numeric array value is finite, else what is not."""
        if data is None:
            return None
        from vtkmodules.util.numpy_support import vtk_to_numpy
        pts = data.GetPoints() if hasattr(data, "GetPoints") else None
        if pts is not None and pts.GetNumberOfPoints() > 0:
            if not np.isfinite(vtk_to_numpy(pts.GetData())).all():
                return "points"
        for kind, attrs in (("point", data.GetPointData()), ("cell", data.GetCellData()), ("field", data.GetFieldData())):
            for a in range(attrs.GetNumberOfArrays()):
                arr = attrs.GetAbstractArray(a)
                if isinstance(arr, vtkDataArray) and arr.GetNumberOfTuples() > 0:
                    values = vtk_to_numpy(arr)
                    if values.dtype.kind == "f" and not np.isfinite(values).all():
                        return f"{kind} array {arr.GetName()}"
        return None

    def report(line):
        # straight to the pipe: pvpython's sys.stdout is buffered by ParaView's output window
        os.write(1, (line + "\n").encode())

    cases = {c[0]: c for c in CASES}
    for name in names:
        _, filt, source, opts, expect = cases[name]
        report("@@START " + name)
        t0 = time.time()
        result = {"name": name, "filter": filt}
        try:
            made = []
            if isinstance(source, dict):
                inp = generator(source["gen"])
            else:
                inp = reader(source)
            made.append(inp)
            kwargs = {"Input": inp}
            if opts.get("sel") is not None:
                kwargs["Selection"] = selection(opts["sel"])
            if opts.get("region") is not None:
                kwargs["RegionOfInterest"] = selection(opts["region"])
            if "poses" in opts:
                p = opts["poses"]
                if isinstance(p, dict):
                    kwargs["Poses"] = [OpenDataFile([os.path.join(DATA, f) for f in p["series"]])]
                else:
                    kwargs["Poses"] = [reader(f) for f in p]
            proxy = getattr(simple, filt)(**kwargs)
            for key, value in opts.get("props", {}).items():
                setattr(proxy, key, value)
            algorithm = proxy.GetClientSideObject()
            algorithm.AddObserver("ErrorEvent", collect)
            algorithm.AddObserver("WarningEvent", collect)
            del texts[:]
            proxy.UpdatePipeline()
            text = "\n".join(texts)
            outputs = [algorithm.GetOutputDataObject(p) for p in range(algorithm.GetNumberOfOutputPorts())]
            bad = [finite_output(o) for o in outputs]
            bad = [b for b in bad if b]
            npoints = builtins.sum(o.GetNumberOfPoints() for o in outputs if o is not None and hasattr(o, "GetNumberOfPoints"))
            ncells = builtins.sum(o.GetNumberOfCells() for o in outputs if o is not None and hasattr(o, "GetNumberOfCells"))
            errors = [t for t in texts if t.startswith("ErrorEvent")]
            kind, wanted = expect
            problems = []
            if bad:
                problems.append("non-finite output: " + ", ".join(bad))
            if kind == "error":
                if not errors:
                    problems.append("expected an error, got none")
                if npoints or ncells:
                    problems.append(f"an error but the output is not empty ({npoints} points, {ncells} cells)")
            else:
                if errors:
                    problems.append("unexpected error")
                if npoints == 0:
                    problems.append("no output")
            for w in wanted or []:
                if w not in text:
                    problems.append(f"missing text {w!r}")
            if kind == "ok" and wanted is not None and not wanted and text:
                problems.append("unexpected warnings")
            result.update(outcome=("error" if errors else ("warning" if text else "ok")),
                          passed=not problems, problems=problems, text=text)
            for p in made:
                pass
        except Exception as e:  # a Python-side failure of the case itself
            import traceback
            result.update(outcome="exception", passed=False, problems=[f"exception {e!r}"],
                          text=traceback.format_exc()[-600:])
        result["seconds"] = round(time.time() - t0, 3)
        report("@@RESULT " + json.dumps(result))
        try:
            for p in list(simple.GetSources().values()):
                Delete(p)
        except Exception:
            pass
    report("@@DONE")


# ------------------------------------------------------------------ parent: supervise
def limit_memory():
    """A runaway allocation in a case fails that case (bad_alloc: a crash) instead of the machine."""
    import resource
    if os.environ.get("MATERIALDEFORM_SANITIZED") == "1":
        # ASan reserves terabytes of address space for its shadow memory, so an address-space
        # limit stops it at start-up; it reports a runaway allocation itself
        # (allocation-size-too-big, or out of memory at the RSS limit).
        return
    limit = int(float(os.environ.get("HOSTILE_MEMORY_GB", "6")) * 2 ** 30)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def timeout_of(name):
    return dict((c[0], c[3]) for c in CASES)[name].get("timeout", CASE_TIMEOUT)


def expected_of(name):
    return dict((c[0], c[4]) for c in CASES)[name][0]


def parent(plugin, names):
    pvpython = os.environ.get("HOSTILE_PVPYTHON") or shutil.which("pvpython")
    if not pvpython:
        print("FAIL: no pvpython (set HOSTILE_PVPYTHON)")
        return 1
    results = {}
    pending = list(names)
    total0 = time.time()
    while pending:
        cmd = [pvpython, "--force-offscreen-rendering", os.path.abspath(__file__), plugin, "--child"] + pending
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1,
                                preexec_fn=limit_memory)
        lines = queue.Queue()
        stderr_tail = collections.deque(maxlen=40)

        # (the queues are bound now: a killed child's reader must not feed the next round's queue)
        def pump_out(stream=proc.stdout, sink=lines):
            for line in stream:
                sink.put(line)
            sink.put(None)

        def pump_err(stream=proc.stderr, sink=stderr_tail):
            for line in stream:
                sink.append(line)

        threading.Thread(target=pump_out, daemon=True).start()
        threading.Thread(target=pump_err, daemon=True).start()
        before = len(results)
        current, started = None, time.time()
        startup = 120.0  # pvpython start and plugin load, on a loaded machine
        while True:
            limit = (timeout_of(current) if current else startup) - (time.time() - started)
            try:
                line = lines.get(timeout=max(limit, 0.01))
            except queue.Empty:
                proc.kill()
                proc.wait()
                if current is None:
                    print("FAIL: the child pvpython did not start in time")
                    return 1
                results[current] = {"name": current, "filter": dict((c[0], c[1]) for c in CASES)[current],
                                    "outcome": "HANG", "passed": expected_of(current) == "hang",
                                    "seconds": timeout_of(current),
                                    "problems": [f"no result after {timeout_of(current)} s"], "text": ""}
                break
            if line is None:  # the child's stdout closed: it ended
                proc.wait()
                if current is not None:
                    results[current] = {"name": current, "filter": dict((c[0], c[1]) for c in CASES)[current],
                                        "outcome": "CRASH", "passed": expected_of(current) == "crash",
                                        "seconds": round(time.time() - started, 3),
                                        "problems": [f"the process died (exit code {proc.returncode})"],
                                        "text": "".join(list(stderr_tail)[-8:])}
                break
            if line.startswith("@@START "):
                current, started = line.split(" ", 1)[1].strip(), time.time()
            elif line.startswith("@@RESULT "):
                r = json.loads(line.split(" ", 1)[1])
                results[r["name"]] = r
                current, started = None, time.time()
                startup = CASE_TIMEOUT
            elif line.startswith("@@DONE"):
                pass
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        pending = [n for n in names if n not in results]
        if pending and len(results) == before:
            print("FAIL: the child pvpython ended without running a case (exit code", proc.returncode, ")")
            print("".join(stderr_tail))
            return 1

    # ---- summary table
    def excerpt(text):
        """The first error message of a case, else its first warning (without VTK's prefix)."""
        events = []
        for line in text.splitlines():
            if line.startswith(("ErrorEvent:", "WarningEvent:")):
                events.append([line.startswith("ErrorEvent"), ""])
            elif events and not events[-1][1] and "): " in line:
                events[-1][1] = line.split("): ", 1)[1].strip()
        for error, message in sorted(events, key=lambda e: not e[0]):
            if message:
                return message[:120]
        import re
        text = re.sub(r"\x1b\[[0-9;]*m", "", text).strip()
        return text.splitlines()[-1][:120] if text else ""

    print()
    print(f"{'case':38} {'filter':18} {'outcome':8} {'time':>7}  message")
    print("-" * 150)
    failed = 0
    for n in names:
        r = results[n]
        msg = excerpt(r.get("text", ""))
        status = "" if r["passed"] else "  <-- FAIL: " + "; ".join(r["problems"])
        failed += 0 if r["passed"] else 1
        print(f"{n:38} {r['filter']:18} {r['outcome']:8} {r['seconds']:7.2f}  {msg}{status}")
    print("-" * 150)
    print(f"{len(names) - failed} of {len(names)} cases passed in {time.time() - total0:.1f} s")
    if failed:
        for n in names:
            r = results[n]
            if not r["passed"]:
                print(f"\n--- {n}: {r['problems']}\n{r.get('text', '').strip()[:1500]}")
        return 1
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    plugin = args[0] if args and args[0].endswith(".so") else None
    rest = args[1:] if plugin else args
    if plugin is None:
        print("usage: TestHostileInputs.py MaterialDeformation.so [case ...]")
        sys.exit(2)
    if rest and rest[0] == "--child":
        child(plugin, rest[1:])
        sys.exit(0)
    known = [c[0] for c in CASES]
    assert len(set(known)) == len(known), "duplicate case names"
    chosen = rest or known
    unknown = [n for n in chosen if n not in known]
    if unknown:
        print("unknown cases:", unknown)
        sys.exit(2)
    sys.exit(parent(plugin, chosen))
