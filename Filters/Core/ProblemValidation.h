// The checks a DeformProblem passes before MaterialDeformer::prepare uses it.
#pragma once

#include "MaterialDeformer.h"

namespace mdcore
{
/// Fails, naming the culprit (through the problem's face and point labels), for: no faces or
/// no anchors; arrays of inconsistent sizes; a face index beyond the points; a non-finite point
/// (used or not: the output copies every point); faces whose points coincide or whose size is
/// outside 1e-50 to 1e50; shear or bending stiffness (isotropic or per axis) that is not a
/// finite number > 0; an anchor id beyond numAnchors; an anchor with no face. Warns for an
/// anchor with no face inside the region of interest.
Report validate_problem(const DeformProblem& P);
} // namespace mdcore
