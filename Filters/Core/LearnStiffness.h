// Learning bending and shear stiffness from example poses (docs/method.md, Learning stiffness
// from poses).
//
// Given a reference mesh and l >= 1 poses with the same triangles:
//   T_si = Ṽ_si V_i⁻¹ (Sumner–Popović frames), T_si = S_si Q_si (left polar decomposition),
//   raw bending per dual edge  φ̃_ij = max_s ||Q_si − Q_sj||²_F,
//   raw shear per face         ψ̃_i  = max_s ||S_si − I||²_F,
// then outliers clamped at the (100 − p)-th percentile and the values scaled to [ε, 1]
// (stiffness_from_raw). Cost: O(l (#F + #duals)); poses are streamed one at a time.
#pragma once

#include "DualGraph.h"

#include <Eigen/Dense>

#include <array>
#include <string>

namespace mdcore
{
/// Raw values at or below this count as 0 (rigid motions leave round-off of ~1e-28).
constexpr double LearnRawZero = 1e-12;

/// Sumner–Popović frame of the triangle (v1, v2, v3): the 3 by 3 matrix with columns
/// v2 − v1, v3 − v1, v4 − v1, where v4 = v1 + n / sqrt(|n|), n = (v2 − v1) × (v3 − v1).
/// det V = |n|^(3/2) > 0 for any non-degenerate triangle. A zero-area triangle (n = 0)
/// gets a zero third column (V singular).
Eigen::Matrix3d face_frame(const Eigen::Vector3d& v1, const Eigen::Vector3d& v2, const Eigen::Vector3d& v3);

/// Left polar decomposition T = S Q with Q a proper rotation (QᵀQ = I, det Q = +1) and S
/// symmetric (positive semi-definite when det T >= 0). Fast path: Higham's Newton iteration
/// with determinant scaling when T is well conditioned and det T > 0 (machine precision in
/// a few iterations; one for a rotation); otherwise polar_decomposition_svd.
void polar_decomposition(const Eigen::Matrix3d& T, Eigen::Matrix3d& S, Eigen::Matrix3d& Q);

/// The same by Eigen::JacobiSVD, T = U Σ Vᵀ: Q = U D Vᵀ, S = U D Σ D Uᵀ with
/// D = diag(1, 1, det(U Vᵀ)) (a reflection moves to the smallest singular direction).
/// Robust for any T (singular, reflected); the reference the fast path is tested against.
void polar_decomposition_svd(const Eigen::Matrix3d& T, Eigen::Matrix3d& S, Eigen::Matrix3d& Q);

/// numpy.percentile(values, q) with numpy's default "linear" method, bit for bit: i = (n − 1) q / 100,
/// x sorted, result = lerp(x[floor i], x[floor i + 1], i − floor i). values non-empty, q in [0, 100].
/// O(n) (selection, not a full sort).
double percentile(Eigen::VectorXd values, double q);

/// Raw values to stiffness (docs/method.md, Learning stiffness from poses): raw <= LearnRawZero
/// counts as 0; values above the
/// (100 − p)-th percentile are clamped to it; φ = 1 − (1 − ε) raw / max (max after clamping), so
/// the result is in [ε, 1]; all 1 if every value is 0. p in [0, 100], ε in (0, 1].
/// Same as scale_stiffness(raw, clamped_max(raw, p), epsilon).
Eigen::VectorXd stiffness_from_raw(const Eigen::Ref<const Eigen::VectorXd>& raw, double p, double epsilon);

/// The max of raw after the round-off rule and the clamp at the (100 − p)-th percentile.
double clamped_max(const Eigen::Ref<const Eigen::VectorXd>& raw, double p);

/// φ = 1 − (1 − ε) min(raw, top) / top, raw <= LearnRawZero counting as 0; exactly 1 at raw 0
/// and exactly ε at raw >= top; all 1 if top is 0.
Eigen::VectorXd scale_stiffness(const Eigen::Ref<const Eigen::VectorXd>& raw, double top, double epsilon);

/// Per-point value: the mean over the dual edges incident to the point (the dual edge across mesh
/// edge (a, b) counts for a and b); 1 for points on no dual edge. Output #V.
Eigen::VectorXd point_bending(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& bending,
  int numPoints);

struct LearnOptions
{
  double percentile = 1.0;  ///< p: clamp raw values above their (100 − p)-th percentile, in [0, 100]
  double epsilon = 0.01;    ///< ε: the smallest stiffness, in (0, 1]
  bool anisotropic = false; ///< also learn per-axis bending (bendingAxis)
};

/// The learned fields. Index spaces: faces #F, duals #D (dual_edges order), points #V.
struct LearnedStiffness
{
  std::vector<DualEdge> duals; ///< dual_edges(F, #V)
  int numPoses = 0;
  Eigen::VectorXd rawShear;          ///< #F, max_s ||S_si − I||²_F
  Eigen::VectorXd rawBending;        ///< #D, max_s ||Q_si − Q_sj||²_F
  Eigen::VectorXd shear;             ///< #F, ψ in [ε, 1]
  Eigen::VectorXd bending;           ///< #D, φ in [ε, 1]
  Eigen::MatrixX3d bendingFaceEdges; ///< #F by 3, face_edges_from_bending(duals, bending)
  Eigen::VectorXd pointBending;      ///< #V, point_bending(duals, bending)
  /// Anisotropic only (else empty): per axis a = X, Y, Z, raw
  /// max_s ||Q_si − Q_sj||²_F (r_a / |r|)² with r the rotation vector of Q_si Q_sjᵀ (so the three
  /// parts of one pose sum to its isotropic value), its stiffness by the isotropic rule applied to
  /// that axis alone (stiffness_from_raw: its own clamp and max), and its per-face-edge layout.
  std::array<Eigen::VectorXd, 3> rawBendingAxis;
  std::array<Eigen::VectorXd, 3> bendingAxis;
  std::array<Eigen::MatrixX3d, 3> bendingAxisFaceEdges;
};

/// Streaming learner: begin() with the reference, add_pose() once per pose (any order; the
/// result does not depend on it), finish(). Failures leave the learner as it was.
class StiffnessLearner
{
public:
  /// Reference mesh: V #V by 3, F #F by 3. Fails on an empty mesh, an index out of range, a
  /// non-finite point, or a degenerate face (area <= 1e-14 · bounding-box diagonal²), naming
  /// the first (as faceLabel[f] when given, else the face index).
  Report begin(const Points& V,
    const Faces& F,
    const LearnOptions& options = {},
    const std::vector<long long>& faceLabel = {});

  /// One pose, #V by 3 with the reference's faces. Fails on another point count or a non-finite
  /// coordinate, the message starting with poseName ("pose 3", "time 0.5") and naming the first
  /// point. progress (optional) gets fractions within the pose; returning false aborts.
  Report add_pose(const Points& pose, const std::string& poseName, const ProgressFunction& progress = {});

  /// The fields from the poses added so far; fails with no pose.
  Report finish(LearnedStiffness& out) const;

  int numPoses() const { return this->NumPoses; }
  const std::vector<DualEdge>& duals() const { return this->Duals; }
  bool begun() const { return this->Begun; }

private:
  LearnOptions Options;
  bool Begun = false;
  int NumPoints = 0;
  int NumPoses = 0;
  Faces F;
  std::vector<long long> FaceLabel; ///< begin()'s faceLabel (messages)
  std::vector<DualEdge> Duals;
  std::vector<Eigen::Matrix3d> FrameInverse; ///< #F, V_i⁻¹ of the reference
  std::vector<Eigen::Matrix3d> Q;            ///< #F, the current pose's rotations (scratch)
  Eigen::VectorXd RawShear, RawBending;
  std::array<Eigen::VectorXd, 3> RawAxis;
};

/// One call: begin, add_pose for each pose ("pose 0", "pose 1", ... in messages), finish.
/// progress gets the fraction over all poses; returning false aborts (report.aborted).
Report learn_stiffness(const Points& V,
  const Faces& F,
  const std::vector<Points>& poses,
  const LearnOptions& options,
  LearnedStiffness& out,
  const ProgressFunction& progress = {});

} // namespace mdcore
