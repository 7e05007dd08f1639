// The steps of DragSolver::solve (docs/method.md, Drag), each with its own contract: input
// validation, the choice of the rotation axis, the 1-D searches over the angle and the
// quasi-Newton search over the full rotation vector. The searches know nothing of meshes: they
// minimize the function they are given, so they can be checked on functions with known minima.
#pragma once

#include "DragSolver.h"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace mdcore
{
namespace drag_steps
{
/// Whether anchor a has a face inside the region of interest.
bool anchor_is_active(const DeformProblem& P, int a);

/// Empty if a drag of the prepared deformer with these transforms and options can run, else the
/// error naming the culprit and what to do. Evaluates nothing.
std::string validate_drag(const MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  const DragOptions& options);

/// The unit axis of the 1-D angle search: options.fixedAxis normalized for Fixed; else the Auto
/// rule (DragSolver::auto_axis), falling back to the fixed axis when the drag is collinear, with a
/// warning unless the target is the drag anchor's rest centroid (no drag yet). Fails if the fixed
/// axis is needed and zero or not finite. Expects validated input.
Report rotation_axis(const MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  const DragOptions& options,
  Eigen::Vector3d& axis);

/// One evaluated angle (radians) and its energy.
struct AngleSample
{
  double angle = 0.0;
  double energy = std::numeric_limits<double>::infinity();
};

/// The tie rule (docs/method.md, Drag): lower energy; on a tie the smaller |θ|, then the smaller θ.
bool better(const AngleSample& a, const AngleSample& b);

/// The energy of one angle (radians).
using AngleEnergy = std::function<double(double)>;

/// Evaluates an energy and keeps the best sample so far by the tie rule. onBest (if given) is
/// called right after an evaluation that became the best, e.g. to keep its deformation.
class AngleRecord
{
public:
  explicit AngleRecord(AngleEnergy energy, std::function<void()> onBest = {});
  /// The energy at angle, recorded.
  double operator()(double angle);
  /// Evaluates angles with batch(angles, energies) instead of one by one, at most batchSize at a
  /// time (e.g. concurrently); onBestOf(i) replaces onBest for sample i of the last batch.
  void set_batch(int batchSize,
    std::function<void(const std::vector<double>&, std::vector<double>&)> batch,
    std::function<void(int)> onBestOf);
  /// The energies of angles, recorded in their order (the same record as calling operator()
  /// for each in turn).
  std::vector<double> many(const std::vector<double>& angles);
  /// The best sample; angle 0 at infinite energy before any evaluation.
  const AngleSample& best() const { return this->Best; }
  int evaluations() const { return this->Evaluations; }

private:
  /// Records an evaluated sample; true if it became the best.
  bool offer(const AngleSample& s);

  AngleEnergy Energy;
  std::function<void()> OnBest;
  int BatchSize = 0;
  std::function<void(const std::vector<double>&, std::vector<double>&)> Batch;
  std::function<void(int)> OnBestOf;
  AngleSample Best;
  int Evaluations = 0;
};

/// Evaluates samples >= 2 evenly spaced angles over [lo, hi], both ends included.
void brute_force_search(AngleRecord& record, double lo, double hi, int samples);

/// The coarse grid that brackets the bisection and Brent searches: samples >= 2 evenly spaced
/// angles over [lo, hi] with their energies, and the best of them by the tie rule.
struct CoarseGrid
{
  std::vector<double> angle, energy;
  int best = 0;
  /// The bracket: the best sample's neighbours (the best itself at an end of the range).
  int lower() const;
  int upper() const;
};
CoarseGrid coarse_grid(AngleRecord& record, double lo, double hi, int samples);

/// Bisection on the sign of a forward difference (step tolerance / 8) inside the grid's
/// bracket, until the bracket is narrower than tolerance (200 halvings at most). For an energy
/// unimodal in the bracket the best recorded angle is then within tolerance of its minimum.
void bisection_search(AngleRecord& record, const CoarseGrid& grid, double tolerance);

/// Brent's localmin (safeguarded successive parabolic interpolation with golden-section steps)
/// inside the grid's bracket, started from the grid's best sample and its neighbours, so the
/// first step fits the coarse parabola. Locates a minimum of an energy unimodal in the bracket
/// to about tolerance (200 steps at most).
void brent_search(AngleRecord& record, const CoarseGrid& grid, double tolerance);

/// The 1-D search that options.solver names, over [options.angleMin, options.angleMax].
void angle_search(AngleRecord& record, const DragOptions& options);

/// The energy at rotation vector r; residual (sized by the caller) gets the residuals whose
/// squares sum to the energy.
using ResidualEnergy = std::function<double(const Eigen::Vector3d& r, Eigen::VectorXd& residual)>;

/// The state of the quasi-Newton search over the rotation vector.
struct RotationSearch
{
  Eigen::Vector3d x = Eigen::Vector3d::Zero(); ///< the current (best) rotation vector
  double energy = 0.0;                         ///< at x
  Eigen::VectorXd residual;                    ///< at x
  Eigen::VectorXd trial;                       ///< scratch, the residual's size
  Eigen::Matrix<double, Eigen::Dynamic, 3> jacobian;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero(); ///< Jᵀ residual at x (half the energy's gradient)
  Eigen::Vector3d step = Eigen::Vector3d::Zero();     ///< the last step tried
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();  ///< the model Hessian (of half the energy)
  double damping = 1e-3;                              ///< Levenberg–Marquardt λ
  int evaluations = 0;

  /// The state at x with its energy and residual; the scratch buffers sized alike.
  RotationSearch(const Eigen::Vector3d& x, double energy, Eigen::VectorXd residual);
};

/// H updated by BFGS for a step s that changed the gradient by y, so that H' s = y; H itself
/// when the curvature yᵀs is not clearly positive or sᵀH s <= 0 (the update would lose
/// positive definiteness).
Eigen::Matrix3d bfgs_update(const Eigen::Matrix3d& H, const Eigen::Vector3d& s, const Eigen::Vector3d& y);

/// The Levenberg–Marquardt step −(H + λ diag H + ε I)⁻¹ g, ε = 1e-15 trace H.
Eigen::Vector3d damped_step(const Eigen::Matrix3d& H, const Eigen::Vector3d& g, double lambda);

/// The columns of the residual's Jacobian at s.x by forward differences of step h (3 evaluations).
void forward_jacobian(const ResidualEnergy& f, double h, RotationSearch& s);

/// One damped step from s.x: grows the damping until a step decreases the energy, then moves
/// there (calls accepted()) and relaxes the damping. False when the search is over: converged
/// (a step shorter than tolerance, or no relative decrease), or no decrease within the budget.
bool descend(const ResidualEnergy& f,
  const std::function<void()>& accepted,
  int budget,
  double tolerance,
  RotationSearch& s);

/// The damped quasi-Newton search from s: per iteration a forward-difference Jacobian, the model
/// Hessian (Gauss–Newton's JᵀJ first, then BFGS updates, since the residuals are not small)
/// and one descend(). Only decreases are accepted, so s.energy never grows; at most budget
/// evaluations of f.
void quasi_newton_search(const ResidualEnergy& f,
  const std::function<void()>& accepted,
  int budget,
  double tolerance,
  RotationSearch& s);
} // namespace drag_steps
} // namespace mdcore
