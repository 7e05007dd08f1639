// Stiffness fields read by the stiffness rules of docs/method.md: bending per dual edge, shear per face.
#pragma once

#include "DualGraph.h"

namespace mdcore
{
/// Index of the first value that is not a finite number > 0, or -1 if all are valid.
Eigen::Index first_invalid_stiffness(const Eigen::Ref<const Eigen::ArrayXd>& values);

/// Rule 1: perFaceEdge #F by 3, component c of face i is the value of its edge
/// (v_c, v_(c+1) mod 3); phi_ij = mean of the two faces' values for the shared edge.
/// Output: #duals values.
Eigen::VectorXd bending_from_face_edges(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::MatrixX3d>& perFaceEdge);

/// Rule 2: pointValues #V; phi_ij = (p_a + p_b) / 2 over the shared edge (a, b).
Eigen::VectorXd bending_from_points(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& pointValues);

/// Rule 3: faceValues #F; phi_ij = (c_i + c_j) / 2.
Eigen::VectorXd bending_from_faces(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& faceValues);

/// Shear from a point scalar: psi_i = mean of the face's three point values. Output #F.
Eigen::VectorXd shear_from_points(const Faces& F, const Eigen::Ref<const Eigen::VectorXd>& pointValues);

/// Inverse of rule 1 (what LearnStiffness writes): #F by 3 per-face-edge values, each slot
/// the mean of the dual edges its face takes part in across that edge, 1 on boundary slots.
Eigen::MatrixX3d face_edges_from_bending(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& bending,
  int numFaces);
} // namespace mdcore
