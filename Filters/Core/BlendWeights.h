// Step 1 (docs/method.md, Step 1: blend weights): bending-weighted harmonic blending weights on
// the dual graph.
#pragma once

#include "DualGraph.h"
#include "SparseSPDSolver.h"

namespace mdcore
{
/// Factorization work done by blend_weights (added to the counters, for tests and statistics).
struct BlendSolveCounts
{
  int analyses = 0;              ///< symbolic analyses of a Laplacian's pattern
  int numericFactorizations = 0; ///< numeric factorizations
};

/// Inputs:
///   numFaces      #F
///   duals         dual edges of the mesh
///   bending       #duals stiffness phi_ij > 0
///   anchorOfFace  #F, -1 for a free face, else its anchor in [0, numAnchors)
///   numAnchors    k >= 1
///   activeFace    #F flags (region of interest), or empty for all faces
///   faceLabel     #F ids used in messages (e.g. VTK cell ids), or empty for face indices
///                 (any other size is ignored: messages then use face indices)
/// Output:
///   W             #F by k: row i = omega_i. One-hot on anchor faces, barycentric on free
///                 faces, all zero on faces of a component with no anchor (identity), and
///                 on inactive faces.
/// Dual edges with both faces in anchors, or with an inactive face, are left out.
/// Returns warnings for components without an anchor; fails if the factorization fails.
Report blend_weights(int numFaces,
  const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& bending,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace,
  const std::vector<long long>& faceLabel,
  Weights& W,
  const ProgressFunction& progress = {},
  BlendSolveCounts* counts = nullptr);

/// blend_weights for several stiffness fields on the same dual graph and anchors (the three
/// axes of anisotropic bending): the components, the unknowns and the symbolic analysis of the
/// Laplacian are computed once, then one numeric factorization and solve per field.
/// W[c] are the weights of bendings[c]; on failure the error names the field (1-based).
Report blend_weights(int numFaces,
  const std::vector<DualEdge>& duals,
  const std::vector<Eigen::Ref<const Eigen::VectorXd>>& bendings,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace,
  const std::vector<long long>& faceLabel,
  std::vector<Weights>& W,
  const ProgressFunction& progress = {},
  BlendSolveCounts* counts = nullptr);

/// The multi-field blend_weights in its two steps, for a caller that schedules the symbolic
/// analysis apart from the numeric work (MaterialDeformer analyses both of its systems
/// together, then factors them one after the other: one numeric factorization's workspace at
/// a time). Between the steps this holds the analysis and field 0's Laplacian.
struct BlendWeightSystem
{
  std::vector<Weights> W;   ///< per field, once known: after step one if nothing is solved, else after step two
  std::vector<int> unknown; ///< #F: the face's unknown, or -1
  int numUnknowns = 0;
  SparseSPDSolver solver; ///< analyzed (if numUnknowns > 0)
  SparseMatrix firstL;    ///< field 0's Laplacian (the analyzed pattern)
  Eigen::MatrixXd firstRhs;
};

/// Step one (inputs as in blend_weights): the unknowns and the symbolic analysis (S.W if there
/// is nothing to solve). Warnings as blend_weights; fails if the analysis does.
Report analyze_blend_weights(int numFaces,
  const std::vector<DualEdge>& duals,
  const std::vector<Eigen::Ref<const Eigen::VectorXd>>& bendings,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace,
  const std::vector<long long>& faceLabel,
  BlendWeightSystem& S,
  BlendSolveCounts* counts = nullptr);

/// Step two (the same inputs as step one): per field, the numeric factorization and the
/// solve; then S.W are the weights. Frees the factor and the Laplacians.
Report solve_blend_weights(const std::vector<DualEdge>& duals,
  const std::vector<Eigen::Ref<const Eigen::VectorXd>>& bendings,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace,
  BlendWeightSystem& S,
  const ProgressFunction& progress = {},
  BlendSolveCounts* counts = nullptr);
} // namespace mdcore
