// The material-aware deformation of docs/method.md (steps 1 and 2) as a
// precompute/solve pair: prepare() factors both systems once per anchor selection,
// deform() is a blend plus back-substitution.
#pragma once

#include "Attachment.h"
#include "BlendWeights.h"
#include "RhsKernels.h"
#include "Transforms.h"

#include <cstdint>

namespace mdcore
{
/// Everything a factorization depends on (docs/method.md, What a factorization depends on).
struct DeformProblem
{
  Points rest;                       ///< #V by 3 rest positions
  Faces faces;                       ///< #F by 3 triangles
  std::vector<DualEdge> duals;       ///< dual_edges(faces, #V)
  Eigen::VectorXd shear;             ///< #F, psi_i > 0
  Eigen::VectorXd bending;           ///< #duals, phi_ij > 0
  Eigen::VectorXi anchorOfFace;      ///< #F, -1 free, else anchor index in [0, numAnchors)
  int numAnchors = 0;                ///< k >= 1
  std::vector<char> pinned;          ///< k flags: the anchor's points are fixed
  std::vector<char> region;          ///< #F flags (region of interest), or empty for all faces
  std::vector<long long> faceLabel;  ///< #F ids used in messages (VTK cell ids), or empty
  std::vector<long long> pointLabel; ///< #V ids used in messages (VTK point ids), or empty
  /// Anisotropic bending (docs/method.md, Anisotropic bending): empty, or three #duals fields phi^1..3 > 0
  /// against rotation about the three axes of the frame given to deform().
  std::vector<Eigen::VectorXd> axisBending;

  int num_points() const { return static_cast<int>(this->rest.rows()); }
  int num_faces() const { return static_cast<int>(this->faces.rows()); }
  /// Whether face f is in the region of interest.
  bool active(int f) const { return this->region.empty() || this->region[f] != 0; }
  /// The id that messages use for point p (pointLabel's entry, else p).
  long long point_label(int p) const
  {
    return this->pointLabel.size() == static_cast<size_t>(this->rest.rows()) ? this->pointLabel[p] : p;
  }
  /// The id that messages use for face f (faceLabel's entry, else f).
  long long face_label(int f) const
  {
    return this->faceLabel.size() == static_cast<size_t>(this->faces.rows()) ? this->faceLabel[f] : f;
  }
};

/// Counters that make cache behaviour observable.
struct DeformerStatistics
{
  int factorizations = 0; ///< successful prepare() calls (each factors two matrices)
  int solves = 0;         ///< deform() calls
  Eigen::Index freePoints = 0;
  Eigen::Index freeFaces = 0;
  Eigen::Index factorNonZeros = 0; ///< of the position system's L
  int degenerateFaces = 0;
  /// Step 1 of the last prepare(): symbolic analyses and numeric factorizations of the
  /// blend-weight Laplacian (1 and 1 isotropic; 1 and 3 anisotropic: the axes share it).
  int weightAnalyses = 0;
  int weightFactorizations = 0;
};

class MaterialDeformer
{
public:
  MaterialDeformer() = default;

  /// Validates the problem, computes the blend weights and factors the position system.
  /// On failure the deformer is left unprepared and the report names the culprit.
  Report prepare(DeformProblem problem, const ProgressFunction& progress = {});

  /// transforms: k anchor transforms (validated). out: #V by 3 deformed positions.
  /// axes: rows are the orthonormal axes the rotations are decomposed in; used only with
  /// anisotropic bending. Reuses the factorizations; fails only on invalid transforms, or on
  /// transforms whose result overflows (a non-finite deformed point; out is then unspecified).
  Report deform(const std::vector<AnchorTransform>& transforms,
    Points& out,
    const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity());

  /// deform() for several sets of transforms (transforms[i] gives out[i]), concurrently on
  /// thread_count() threads (Parallel.h; one after the other with a Mumps solver), each with
  /// its own scratch: out[i] is what deform() would give. then(i), if given, runs on the task
  /// that solved out[i], right after (for work on each result that should run concurrently
  /// too). statistics().solves grows by the count of solves. Returns the first failure in
  /// index order (invalid transforms: nothing is solved).
  Report deform_batch(const std::vector<std::vector<AnchorTransform>>& transforms,
    std::vector<Points>& out,
    const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity(),
    const std::function<void(int)>& then = {});

  /// Like deform, from already blended per-face transforms (#F log transforms) and explicit
  /// targets for the pinned anchors' transforms; the core of deform() and of drag solves.
  void solve_positions(const std::vector<LogTransform>& faceLog,
    const std::vector<AnchorTransform>& transforms,
    Points& out);

  /// Per-face log transforms blended from the anchors' (docs/method.md, Log-domain blending;
  /// with anisotropic bending the rotations are decomposed along the rows of axes, as in
  /// docs/method.md, Anisotropic bending).
  void blend(const std::vector<LogTransform>& anchorLog,
    std::vector<LogTransform>& faceLog,
    const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity()) const;

  bool prepared() const { return this->IsPrepared; }
  /// Process-wide unique id of the current successful preparation (0 when unprepared), so a
  /// cache of data derived from the problem (e.g. DragSolver's rest data) can tell whether it
  /// is stale even when another deformer reuses this one's address.
  std::uint64_t preparation() const { return this->PreparationId; }
  const DeformProblem& problem() const { return this->Problem; }
  /// #F by k weights; with anisotropic bending the mean of the three axes' weights.
  const Weights& weights() const { return this->W; }
  bool anisotropic() const { return !this->AxisW.empty(); }
  /// #F by k weights of axis c (anisotropic bending only).
  const Weights& axisWeights(int c) const { return this->AxisW[c]; }
  const DeformerStatistics& statistics() const { return this->Stats; }
  /// Rest centroid c_a of each anchor (mean of its distinct points).
  const std::vector<Eigen::Vector3d>& anchorCentroids() const { return this->AnchorCentroid; }
  /// Free points that lie only on degenerate faces, each carried by a face of positive area.
  const std::vector<Attachment>& carried() const { return this->Carried; }
  /// Faces left out of step 2 (area <= 1e-14 diagonal^2).
  const std::vector<char>& degenerate() const { return this->Degenerate; }
  /// The factored position system (free points by free points), e.g. to time its bare
  /// back-substitution.
  const SparseSPDSolver& positionSolver() const { return this->Solver; }
  /// Lower triangle of the position system's normal matrix as prepare() factored it,
  /// re-assembled from the rest geometry (for tests and the benchmark; not cached).
  SparseMatrix positionMatrix() const;

private:
  /// Steps 1 and 2 of prepare(): first both systems' analyses (assembly, ordering, symbolic
  /// analysis; mostly serial work), side by side when there is a second core; then the numeric work of step 1 and of
  /// step 2, one after the other, each on all threads, so that one numeric factorization's workspace is alive at a
  /// time. The outcome is that of running step 1, then step 2.
  Report prepare_weights_and_positions(const ProgressFunction& progress, BlendSolveCounts& weightCounts);
  /// The same with a solver whose calls are collective (Mumps): step 1 whole (analysis, solve,
  /// its factor freed), then step 2, on this thread; at(fraction) returns false to abort.
  Report prepare_weights_then_positions(const std::function<bool(double)>& at, BlendSolveCounts& weightCounts);
  /// Step 1 (docs/method.md, Step 1), first half: the weight system's unknowns and analysis.
  Report analyze_weights(BlendWeightSystem& S, BlendSolveCounts& counts) const;
  /// Step 1, second half: W, and AxisW with anisotropic bending. step(fraction of this half)
  /// returns false to abort.
  Report solve_weights(BlendWeightSystem& S, const std::function<bool(double)>& step, BlendSolveCounts& counts);
  /// The stiffness fields of the weight solve: the bending, or the three axes' bendings.
  std::vector<Eigen::Ref<const Eigen::VectorXd>> weight_fields() const;
  /// EnergyWeight and AxisEnergyWeight from W and AxisW.
  void gather_energy_weights();

  /// Step 2 of prepare() (docs/method.md, Step 2), first half: point roles and the normal
  /// matrix (PositionMatrix), analyzed by Solver. Its steps, in order:
  Report analyze_positions();
  /// Degenerate and EnergyFace; warns of degenerate faces in the region.
  void find_energy_faces(Report& report);
  /// PointFix from the faces' use of each point: Free inside the region, Rest on its boundary,
  /// Unused outside.
  void assign_point_roles();
  /// Pinned points and their owning anchors (PinnedPoint, PinnedStart, PinnedAnchor); warns of
  /// pinned points on the region boundary, which stay at rest.
  void pin_points(const std::vector<std::vector<int>>& anchorPoints, Report& report);
  /// Carried: free points on degenerate faces only, each carried by a face of positive area.
  void carry_degenerate_only_points(Report& report);
  /// Gauges for the energy's components without a fixed point (one Dirichlet point each);
  /// components with no anchor either keep their rest positions, with a warning.
  void fix_gauges(const std::vector<std::vector<int>>& anchorPoints, Report& report);
  /// Unknown, FreePoint, FixedPoint, LFixed, Gradient, EnergyUnknown, PositionMatrix and its
  /// analysis in Solver; false (report failed) if the analysis fails.
  bool assemble_position_system(Report& report);
  /// Step 2, second half: the numeric factorization of PositionMatrix (then freed) and the
  /// statistics; step(fraction) returns false to abort.
  Report factor_positions(const std::function<bool(double)>& step);
  /// solve_positions with logOf(faces, count, rx, ry, rz, logScale): the log transforms of
  /// faces[0, count) (rotation vector components and log scale).
  /// Buffers of one solve: the right-hand side (then the solution) in unknown order, and the
  /// partial right-hand sides of the face chunks after the first (each chunk adds its faces into
  /// its own, then they are summed in chunk order: the same bits on every run).
  struct SolveScratch
  {
    Points rhs;
    std::vector<Points> partial;
  };
  template<typename LogOfFace>
  void solve_positions_with(const LogOfFace& logOf,
    const std::vector<AnchorTransform>& transforms,
    Points& out,
    SolveScratch& scratch) const;
  /// The anchors' log transforms of validated transforms; fails naming the first invalid one.
  Report anchor_logs(const std::vector<AnchorTransform>& transforms, std::vector<LogTransform>& anchorLog) const;
  /// deform() after validation, into out with scratch (no statistics).
  void deform_with(const std::vector<LogTransform>& anchorLog,
    const std::vector<AnchorTransform>& transforms,
    Points& out,
    const Eigen::Matrix3d& axes,
    SolveScratch& scratch) const;
  /// Fails naming the first point deform() wrote that is not finite.
  Report check_finite(const Points& out) const;
  /// face_rhs's per-face inputs of the energy faces [e0, e0 + count), count <= FaceChunk:
  /// pointers into Gradient and EnergyUnknown, or, if they are not stored, computed into the
  /// block's own arrays.
  struct EnergyBlock
  {
    const double* gradient[6];
    const int* unknowns;
    alignas(32) double computedGradient[6][kernels::FaceChunk];
    int computedUnknowns[3 * kernels::FaceChunk];
  };
  void energy_block(int e0, int count, EnergyBlock& block) const;

  DeformProblem Problem;
  bool IsPrepared = false;
  std::uint64_t PreparationId = 0;
  DeformerStatistics Stats;
  Weights W;
  std::vector<Weights> AxisW; ///< anisotropic bending: the three axes' weights
  std::vector<Eigen::Vector3d> AnchorCentroid;
  std::vector<char> Degenerate;

  // Step 2: per energy face, its points and psi-scaled hat gradients g1, g2 (rows of E+).
  std::vector<int> EnergyFace;
  std::vector<double> Gradient;            ///< planes g1x, g1y, g1z, g2x, g2y, g2z of #energy faces
  std::vector<double> EnergyWeight;        ///< planes (one per anchor) of the energy faces' weights
  std::vector<double> AxisEnergyWeight[3]; ///< the same per axis (anisotropic bending)
  std::vector<int> EnergyUnknown;          ///< per energy face, Unknown of its three points
  /// Whether Gradient and EnergyUnknown are stored (else energy_block() computes them per
  /// update: with a distributed solver), and psi's unit in Gradient.
  bool StoreEnergyPlanes = true;
  double ShearUnit = 1.0;
  std::vector<int> Unknown;   ///< #V: index among free points, or -1
  std::vector<int> FreePoint; ///< free point ids in unknown order
  enum class Fix : char
  {
    Unused, ///< in no active face: keeps its rest position
    Free,
    Rest, ///< region boundary, unanchored component, gauge point
    Pinned
  };
  std::vector<Fix> PointFix;
  std::vector<int> FixedPoint; ///< fixed point ids in column order of LFixed
  SparseMatrix LFixed;         ///< free rows by fixed columns of the normal matrix
  // Pinned points: CSR of the pinned anchors that own each pinned point.
  std::vector<int> PinnedPoint, PinnedStart, PinnedAnchor;
  // Translation gauge per component without a fixed point.
  struct Gauge
  {
    std::vector<int> points;       ///< every point of the component
    std::vector<int> anchorPoints; ///< the lowest-numbered anchor's points in it
    Eigen::Vector3d restCentroid;
  };
  std::vector<Gauge> Gauges;
  std::vector<Attachment> Carried; ///< free points on degenerate faces only, each with its face
  SparseSPDSolver Solver;
  SparseMatrix PositionMatrix;            ///< between analyze_positions() and factor_positions()
  SolveScratch Scratch;                   ///< deform() and solve_positions()
  std::vector<SolveScratch> BatchScratch; ///< deform_batch(), one per concurrent solve
};
} // namespace mdcore
