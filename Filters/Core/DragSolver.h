// Positional (drag) constraints, docs/method.md, Drag: the user moves one pinned anchor's
// centroid to a target and the solver picks the anchor's rotation that minimizes a functional
// of the deformed mesh. Every evaluation is one blend + back-substitution on the deformer's
// existing factorization: MaterialDeformer::deform with the drag anchor's transform set to
// s_d · R(n, θ) and translation g − c (deform is blend() fused into solve_positions(), without
// the #F per-face log array); nothing is refactored.
//
//   MaterialDeformer deformer;      // problem.pinned[d] = 1 for the drag anchor d
//   deformer.prepare(problem);
//   DragSolver solver;              // keep it across drags: it caches the rest data
//   DragOptions o;  o.dragAnchor = d;  o.target = g;
//   DragResult r;
//   Report rep = solver.solve(deformer, transforms, o, r);   // r.positions, r.angle, ...
#pragma once

#include "MaterialDeformer.h"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace mdcore
{
/// How the 1-D search over the angle runs (docs/method.md, Drag).
enum class AngleSolver
{
  BruteForce,   ///< bruteForceSamples evenly spaced angles over [angleMin, angleMax], both ends
  BinarySearch, ///< coarse bracket, then bisection on the sign of a forward difference
  Parabolic     ///< coarse bracket, then Brent's safeguarded successive parabolic interpolation
};

/// Which rotation axis the drag anchor turns about.
enum class RotationAxisMode
{
  Auto,  ///< n = (p − c) × (g − c) (docs/method.md, Drag); the fixed axis, with a warning, if collinear
  Fixed, ///< fixedAxis
  Free   ///< the full rotation vector (3 DOF): damped quasi-Newton from Auto's result, never worse
};

/// Index of each functional in DragOptions::functional and DragResult::terms.
enum DragTerm : int
{
  DragArea = 0,   ///< Σ_i (ψ_i (A_i − A'_i))²
  DragVolume = 1, ///< (V − V')², V = Σ signed tetra volumes (faces + apex at the rest points' mean)
  DragShape = 2,  ///< Σ_i (ψ_i ||S_i − I||_F)², T_i' = S_i Q_i (Sumner–Popović frames)
  DragAngle = 3   ///< Σ_(i,j) (φ_ij wrap(α_ij − α'_ij))², α the signed dihedral angle
};

/// "Area", "Volume", "Shape", "Angle".
const char* drag_term_name(int term);

struct DragOptions
{
  int dragAnchor = 0;                               ///< d: a pinned anchor of the prepared problem
  Eigen::Vector3d target = Eigen::Vector3d::Zero(); ///< g: where the anchor's centroid goes
  RotationAxisMode axisMode = RotationAxisMode::Auto;
  Eigen::Vector3d fixedAxis = Eigen::Vector3d::UnitZ(); ///< any length > 0; used by Fixed and Auto's fallback
  /// Weights of (Area, Volume, Shape, Angle), each >= 0, not all 0. The terms have different
  /// units (length⁴, length⁶, 1, rad²): a mix is only meaningful with weights scaled to the mesh.
  Eigen::Vector4d functional = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  AngleSolver solver = AngleSolver::Parabolic;
  double angleMin = -M_PI, angleMax = M_PI; ///< radians, angleMin < angleMax; not periodic
  int bruteForceSamples = 360;              ///< 2 to 100000 (BruteForce)
  int coarseSamples = 13;                   ///< 2 to 100000 (bracketing grid of BinarySearch and Parabolic)
  /// Radians: BinarySearch stops when its bracket is narrower, Parabolic (Brent) when the
  /// minimum is located to about this width, Free when a step is shorter.
  double tolerance = 1e-3;
  int maxFreeEvaluations = 80; ///< budget of the Free search on top of the Auto search
};

struct DragResult
{
  double angle = 0.0;                                       ///< θ in radians about axis
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();          ///< unit axis (Free: direction of rotationVector,
                                                            ///< signed to agree with the Auto axis)
  Eigen::Vector3d rotationVector = Eigen::Vector3d::Zero(); ///< θ axis: the drag anchor's log rotation
  AnchorTransform transform; ///< the drag anchor's transform: scale · R(axis, θ), translation g − c
  double energy = 0.0;       ///< weighted functional at the result
  /// Each unweighted term at the result (DragTerm order); terms of weight 0 are not evaluated
  /// (NaN): DragSolver::terms gives all four.
  Eigen::Vector4d terms = Eigen::Vector4d::Zero();
  int evaluations = 0;       ///< blend + solve calls of this drag (deformer.statistics().solves grows by it)
  int searchEvaluations = 0; ///< of which in the 1-D angle search (the rest: Free mode)
  Points positions;          ///< #V by 3 deformed points at the result
};

/// The drag solver with its cache: the rest data of the functionals (active non-degenerate
/// faces, rest areas, volume, inverse Sumner–Popović frames, dihedral angles) is computed
/// once per preparation of the deformer (MaterialDeformer::preparation()) and reused by
/// every later drag; the evaluation buffers are reused too. The result never depends on
/// earlier calls. Not thread-safe: one DragSolver (and one deformer) per thread.
class DragSolver
{
public:
  /// deformer: prepared, with options.dragAnchor pinned. transforms: k anchor transforms;
  /// for the drag anchor only the scale is used (its rotation is the unknown, its translation
  /// is g − c). axes: as for MaterialDeformer::deform (anisotropic bending).
  /// Returns an error naming the culprit for invalid input (result untouched) and warnings
  /// (e.g. the collinear fallback of Auto). Never refactors: deformer.statistics().solves
  /// grows by result.evaluations, factorizations stays.
  Report solve(MaterialDeformer& deformer,
    const std::vector<AnchorTransform>& transforms,
    const DragOptions& options,
    DragResult& result,
    const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity());

  /// The four unweighted terms (DragTerm order) of deformed points X (#V by 3) of the
  /// deformer's mesh against its rest mesh. For tests and display; all NaN if the deformer is not
  /// prepared or X has the wrong size.
  Eigen::Vector4d terms(const MaterialDeformer& deformer, const Points& X);

  /// The Auto axis rule alone: n for drag anchor d and target g (unit), or false if
  /// collinear (|n| <= 1e-9 |p − c| |g − c|). transforms give the pinned anchors' translations.
  static bool auto_axis(const MaterialDeformer& deformer,
    const std::vector<AnchorTransform>& transforms,
    int d,
    const Eigen::Vector3d& target,
    Eigen::Vector3d& axis);

private:
  void precompute(const MaterialDeformer& deformer);
  /// Terms where need[t]; residual (if not null) gets the √w-scaled residuals of the needed
  /// terms, in the order area faces, volume, shape faces, angle edges. normal: a buffer for
  /// the face normals (several evaluations may run at once, each with its own).
  Eigen::Vector4d evaluate_terms(const DeformProblem& P,
    const Points& X,
    const bool need[4],
    const Eigen::Vector4d& sqrtWeight,
    double* residual,
    std::vector<Eigen::Vector3d>& normal) const;
  Eigen::Index residual_size(const bool need[4]) const;

  std::uint64_t Preparation = 0;
  // Rest data, per active non-degenerate face (in Face order) and per angle dual edge.
  std::vector<int> Face;
  std::vector<int> Slot;        ///< #F: index in Face, or -1
  std::vector<double> Shear;    ///< ψ_i
  std::vector<double> RestArea; ///< A_i
  std::vector<Eigen::Matrix3d> RestFrameInverse;
  Eigen::Vector3d Apex = Eigen::Vector3d::Zero();
  double RestVolume = 0.0;
  std::vector<int> AngleEdge;       ///< dual edge indices: both faces active, non-degenerate, not both anchors
  std::vector<double> AngleBending; ///< φ_ij
  std::vector<double> RestAngle;    ///< α_ij
  // Buffers reused across evaluations.
  std::vector<Eigen::Vector3d> Normal; ///< per Face entry, unnormalised
  std::vector<AnchorTransform> Work;
  Points Current, Best;
  std::vector<Points> Batch;                             ///< concurrently evaluated samples (see solve)
  std::vector<std::vector<Eigen::Vector3d>> BatchNormal; ///< their normal buffers
};

/// One-shot drag with a temporary DragSolver (no cache across calls).
Report drag(MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  const DragOptions& options,
  DragResult& result,
  const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity());
} // namespace mdcore
