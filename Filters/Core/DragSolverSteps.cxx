#include "DragSolverSteps.h"

#include "Messages.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <utility>

namespace mdcore
{
namespace drag_steps
{
namespace
{
std::string vec(const Eigen::Vector3d& v)
{
  return cat("(", v.x(), ", ", v.y(), ", ", v.z(), ")");
}

/// Sample i of n evenly spaced over [lo, hi], the last one exactly hi.
double evenly_spaced(double lo, double hi, int i, int n)
{
  return i == n - 1 ? hi : lo + (hi - lo) * (static_cast<double>(i) / (n - 1));
}

/// Which drag anchor, which target, how much of the functional: the checks that need the
/// deformer's problem.
std::string validate_anchor_and_target(const MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  const DragOptions& options)
{
  const DeformProblem& P = deformer.problem();
  const int k = P.numAnchors, d = options.dragAnchor;
  if (static_cast<int>(transforms.size()) != k)
  {
    return cat("drag: ", transforms.size(), " transforms for ", k, " anchors");
  }
  if (d < 0 || d >= k)
  {
    return cat("drag anchor ", d, " is out of range: there are ", k, " anchors (0 to ", k - 1, ")");
  }
  if (!P.pinned[d])
  {
    return cat(
      "drag anchor ", d, " is not pinned: mark it pinned (before prepare()) so that its points follow the target");
  }
  if (!anchor_is_active(P, d))
  {
    return cat("drag anchor ", d, " has no cells inside the region of interest");
  }
  if (!options.target.allFinite())
  {
    return cat("drag target ", vec(options.target), " is not finite");
  }
  return {};
}

/// The functional's weights and the searches' settings.
std::string validate_search_options(const DragOptions& options)
{
  for (int t = 0; t < 4; ++t)
  {
    if (!(std::isfinite(options.functional[t]) && options.functional[t] >= 0.0))
    {
      return cat("functional weight ",
        drag_term_name(t),
        " is ",
        options.functional[t],
        ": weights must be finite numbers >= 0");
    }
  }
  if (!(options.functional.maxCoeff() > 0.0))
  {
    return "all functional weights are 0: give at least one of Area, Volume, Shape, Angle a weight > 0";
  }
  if (!(std::isfinite(options.angleMin) && std::isfinite(options.angleMax) && options.angleMin < options.angleMax))
  {
    return cat("angle range [",
      options.angleMin,
      ", ",
      options.angleMax,
      "] is not valid: need finite angleMin < angleMax (radians)");
  }
  if (options.bruteForceSamples < 2)
  {
    return cat("brute-force samples ", options.bruteForceSamples, " < 2: both ends need a sample");
  }
  if (options.coarseSamples < 2)
  {
    return cat("coarse samples ", options.coarseSamples, " < 2: both ends need a sample");
  }
  // Every sample is a blend and a solve: an absurd count would hang the filter (and the coarse
  // grid would allocate it).
  constexpr int maxSamples = 100000;
  const bool brute = options.solver == AngleSolver::BruteForce;
  if ((brute ? options.bruteForceSamples : options.coarseSamples) > maxSamples)
  {
    return cat(brute ? "brute-force samples " : "coarse samples ",
      brute ? options.bruteForceSamples : options.coarseSamples,
      " > ",
      maxSamples,
      ": too many (each sample is one solve); use at most ",
      maxSamples);
  }
  if (!(std::isfinite(options.tolerance) && options.tolerance > 0.0))
  {
    return cat("angle tolerance ", options.tolerance, " is not a finite number > 0");
  }
  if (options.maxFreeEvaluations < 0)
  {
    return cat("free-rotation evaluation budget ", options.maxFreeEvaluations, " < 0");
  }
  return {};
}

/// The anchors' transforms; the drag anchor's rotation is the unknown and its translation
/// follows the target, so only its scale is checked.
std::string validate_transforms(const std::vector<AnchorTransform>& transforms, int dragAnchor)
{
  for (size_t a = 0; a < transforms.size(); ++a)
  {
    AnchorTransform t = transforms[a];
    if (static_cast<int>(a) == dragAnchor)
    {
      t.axis = Eigen::Vector3d::UnitZ();
      t.angleDegrees = 0.0;
      t.translation.setZero();
    }
    if (const std::string why = validate_transform(t); !why.empty())
    {
      return cat("anchor ", a, ": ", why);
    }
  }
  return {};
}

/// The state of Brent's localmin: the bracket [a, b], the best point x, the second best w,
/// the previous w in v, with their energies; the last two steps.
struct BrentState
{
  double a, b, x, fx, w, fw, v, fv, step, previous;
};

/// The next point to evaluate: the parabola's vertex through x, w, v when it falls inside the
/// bracket and the step shrinks fast enough, else a golden-section step into the larger part.
double brent_next(BrentState& s, double tol1, double tol2)
{
  constexpr double golden = 0.3819660112501051;
  const double xm = 0.5 * (s.a + s.b);
  bool parabolic = false;
  if (std::abs(s.previous) > tol1)
  {
    double r = (s.x - s.w) * (s.fx - s.fv), q = (s.x - s.v) * (s.fx - s.fw);
    double p = (s.x - s.v) * q - (s.x - s.w) * r;
    q = 2.0 * (q - r);
    if (q > 0.0)
    {
      p = -p;
    }
    q = std::abs(q);
    const double older = s.previous;
    s.previous = s.step;
    if (q > 0.0 && std::abs(p) < std::abs(0.5 * q * older) && p > q * (s.a - s.x) && p < q * (s.b - s.x))
    {
      s.step = p / q;
      const double u = s.x + s.step;
      if (u - s.a < tol2 || s.b - u < tol2)
      {
        s.step = xm >= s.x ? tol1 : -tol1;
      }
      parabolic = true;
    }
  }
  if (!parabolic)
  {
    s.previous = (s.x >= xm ? s.a : s.b) - s.x;
    s.step = golden * s.previous;
  }
  return std::abs(s.step) >= tol1 ? s.x + s.step : s.x + (s.step >= 0.0 ? tol1 : -tol1);
}

/// Brent's bookkeeping after evaluating u: shrink the bracket, shift x, w, v.
void brent_update(BrentState& s, double u, double fu)
{
  if (fu <= s.fx)
  {
    (u >= s.x ? s.a : s.b) = s.x;
    s.v = s.w;
    s.fv = s.fw;
    s.w = s.x;
    s.fw = s.fx;
    s.x = u;
    s.fx = fu;
    return;
  }
  (u < s.x ? s.a : s.b) = u;
  if (fu <= s.fw || s.w == s.x)
  {
    s.v = s.w;
    s.fv = s.fw;
    s.w = u;
    s.fw = fu;
  }
  else if (fu <= s.fv || s.v == s.x || s.v == s.w)
  {
    s.v = u;
    s.fv = fu;
  }
}

/// Brent's start: x the grid's best sample, w the better of its neighbours, v the other (= w
/// at an end of the range).
BrentState brent_start(const CoarseGrid& grid)
{
  const int b = grid.best, ia = grid.lower(), ic = grid.upper();
  int iw = ia == b ? ic : ia, iv = ic == b ? ia : ic;
  if (iv != b && better({ grid.angle[iv], grid.energy[iv] }, { grid.angle[iw], grid.energy[iw] }))
  {
    std::swap(iw, iv);
  }
  iv = iv == b ? iw : iv;
  const double width = grid.angle[ic] - grid.angle[ia];
  return BrentState{ grid.angle[ia],
    grid.angle[ic],
    grid.angle[b],
    grid.energy[b],
    grid.angle[iw],
    grid.energy[iw],
    grid.angle[iv],
    grid.energy[iv],
    width,
    width };
}
} // namespace

bool anchor_is_active(const DeformProblem& P, int a)
{
  for (Eigen::Index f = 0; f < P.anchorOfFace.size(); ++f)
  {
    if (P.anchorOfFace[f] == a && P.active(static_cast<int>(f)))
    {
      return true;
    }
  }
  return false;
}

std::string validate_drag(const MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  const DragOptions& options)
{
  if (!deformer.prepared())
  {
    return "drag: the deformer is not prepared (prepare() must succeed first)";
  }
  if (std::string why = validate_anchor_and_target(deformer, transforms, options); !why.empty())
  {
    return why;
  }
  if (std::string why = validate_search_options(options); !why.empty())
  {
    return why;
  }
  return validate_transforms(transforms, options.dragAnchor);
}

Report rotation_axis(const MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  const DragOptions& options,
  Eigen::Vector3d& axis)
{
  Report report;
  const auto fixedAxis = [&](const char* why)
  {
    const double n = options.fixedAxis.norm();
    if (!(std::isfinite(n) && n > 0.0))
    {
      report.fail(
        cat(why, "fixed rotation axis ", vec(options.fixedAxis), " is zero or not finite: give a non-zero axis"));
      return false;
    }
    axis = options.fixedAxis / n;
    return true;
  };
  if (options.axisMode == RotationAxisMode::Fixed)
  {
    fixedAxis("");
    return report;
  }
  if (DragSolver::auto_axis(deformer, transforms, options.dragAnchor, options.target, axis) ||
      !fixedAxis("the drag is collinear (no automatic rotation axis) and the "))
  {
    return report;
  }
  // The target on the rest centroid is the handle's neutral position (where the GUI puts it
  // when a drag starts): no plane to speak of, nothing to warn about.
  if (options.target != deformer.anchorCentroids()[options.dragAnchor])
  {
    report.warnings.push_back(cat("drag: the target ",
      vec(options.target),
      " is collinear with the drag anchor's rest centroid and the pinned anchor (or equal to the centroid): "
      "rotating about the fixed axis ",
      vec(axis)));
  }
  return report;
}

bool better(const AngleSample& a, const AngleSample& b)
{
  if (a.energy != b.energy)
  {
    return a.energy < b.energy;
  }
  if (std::abs(a.angle) != std::abs(b.angle))
  {
    return std::abs(a.angle) < std::abs(b.angle);
  }
  return a.angle < b.angle;
}

AngleRecord::AngleRecord(AngleEnergy energy, std::function<void()> onBest)
  : Energy(std::move(energy))
  , OnBest(std::move(onBest))
{
}

bool AngleRecord::offer(const AngleSample& s)
{
  if (this->Evaluations++ == 0 || better(s, this->Best))
  {
    this->Best = s;
    return true;
  }
  return false;
}

double AngleRecord::operator()(double angle)
{
  const AngleSample s{ angle, this->Energy(angle) };
  if (this->offer(s) && this->OnBest)
  {
    this->OnBest();
  }
  return s.energy;
}

void AngleRecord::set_batch(int batchSize,
  std::function<void(const std::vector<double>&, std::vector<double>&)> batch,
  std::function<void(int)> onBestOf)
{
  this->BatchSize = std::max(1, batchSize);
  this->Batch = std::move(batch);
  this->OnBestOf = std::move(onBestOf);
}

std::vector<double> AngleRecord::many(const std::vector<double>& angles)
{
  std::vector<double> energies(angles.size());
  if (!this->Batch)
  {
    for (size_t i = 0; i < angles.size(); ++i)
    {
      energies[i] = (*this)(angles[i]);
    }
    return energies;
  }
  std::vector<double> group, groupEnergy;
  for (size_t first = 0; first < angles.size(); first += static_cast<size_t>(this->BatchSize))
  {
    const size_t last = std::min(angles.size(), first + static_cast<size_t>(this->BatchSize));
    group.assign(angles.begin() + first, angles.begin() + last);
    groupEnergy.assign(group.size(), 0.0);
    this->Batch(group, groupEnergy);
    for (size_t j = 0; j < group.size(); ++j)
    {
      energies[first + j] = groupEnergy[j];
      if (this->offer({ group[j], groupEnergy[j] }) && this->OnBestOf)
      {
        this->OnBestOf(static_cast<int>(j));
      }
    }
  }
  return energies;
}

void brute_force_search(AngleRecord& record, double lo, double hi, int samples)
{
  std::vector<double> angles(samples);
  for (int i = 0; i < samples; ++i)
  {
    angles[i] = evenly_spaced(lo, hi, i, samples);
  }
  record.many(angles);
}

int CoarseGrid::lower() const
{
  return std::max(this->best - 1, 0);
}

int CoarseGrid::upper() const
{
  return std::min(this->best + 1, static_cast<int>(this->angle.size()) - 1);
}

CoarseGrid coarse_grid(AngleRecord& record, double lo, double hi, int samples)
{
  CoarseGrid grid;
  grid.angle.resize(samples);
  for (int i = 0; i < samples; ++i)
  {
    grid.angle[i] = evenly_spaced(lo, hi, i, samples);
  }
  grid.energy = record.many(grid.angle);
  for (int i = 0; i < samples; ++i)
  {
    if (better({ grid.angle[i], grid.energy[i] }, { grid.angle[grid.best], grid.energy[grid.best] }))
    {
      grid.best = i;
    }
  }
  return grid;
}

void bisection_search(AngleRecord& record, const CoarseGrid& grid, double tolerance)
{
  double a = grid.angle[grid.lower()], b = grid.angle[grid.upper()];
  // The forward difference at mid is the derivative at mid + h/2: that point splits the bracket.
  const double h = tolerance / 8.0;
  for (int it = 0; it < 200 && b - a > tolerance; ++it)
  {
    const double mid = 0.5 * (a + b);
    const std::vector<double> f = record.many({ mid, mid + h }); // independent: one batch
    const double f0 = f[0], f1 = f[1];
    (f1 > f0 ? b : a) = mid + 0.5 * h;
  }
}

void brent_search(AngleRecord& record, const CoarseGrid& grid, double tolerance)
{
  BrentState s = brent_start(grid);
  const double tol1 = 0.25 * tolerance + 1e-12, tol2 = 2.0 * tol1;
  for (int it = 0; it < 200; ++it)
  {
    if (std::abs(s.x - 0.5 * (s.a + s.b)) <= tol2 - 0.5 * (s.b - s.a))
    {
      break;
    }
    const double u = brent_next(s, tol1, tol2);
    brent_update(s, u, record(u));
  }
}

void angle_search(AngleRecord& record, const DragOptions& options)
{
  if (options.solver == AngleSolver::BruteForce)
  {
    brute_force_search(record, options.angleMin, options.angleMax, options.bruteForceSamples);
    return;
  }
  const CoarseGrid grid = coarse_grid(record, options.angleMin, options.angleMax, options.coarseSamples);
  if (options.solver == AngleSolver::BinarySearch)
  {
    bisection_search(record, grid, options.tolerance);
  }
  else
  {
    brent_search(record, grid, options.tolerance);
  }
}

RotationSearch::RotationSearch(const Eigen::Vector3d& start, double startEnergy, Eigen::VectorXd startResidual)
  : x(start)
  , energy(startEnergy)
  , residual(std::move(startResidual))
  , trial(this->residual.size())
  , jacobian(this->residual.size(), 3)
{
}

Eigen::Matrix3d bfgs_update(const Eigen::Matrix3d& H, const Eigen::Vector3d& s, const Eigen::Vector3d& y)
{
  const Eigen::Vector3d Hs = H * s;
  const double ys = y.dot(s), sHs = s.dot(Hs);
  if (ys > 1e-12 * std::sqrt(y.squaredNorm() * s.squaredNorm()) && sHs > 0.0)
  {
    return H + (y * y.transpose() / ys - Hs * Hs.transpose() / sHs);
  }
  return H;
}

Eigen::Vector3d damped_step(const Eigen::Matrix3d& H, const Eigen::Vector3d& g, double lambda)
{
  Eigen::Matrix3d damped = H;
  damped.diagonal() += lambda * H.diagonal() + Eigen::Vector3d::Constant(1e-15 * H.trace());
  return -damped.ldlt().solve(g);
}

void forward_jacobian(const ResidualEnergy& f, double h, RotationSearch& s)
{
  for (int j = 0; j < 3; ++j)
  {
    f(s.x + h * Eigen::Vector3d::Unit(j), s.trial);
    ++s.evaluations;
    s.jacobian.col(j) = (s.trial - s.residual) / h;
  }
}

bool descend(const ResidualEnergy& f,
  const std::function<void()>& accepted,
  int budget,
  double tolerance,
  RotationSearch& s)
{
  while (s.evaluations < budget && s.damping < 1e12)
  {
    s.step = damped_step(s.hessian, s.gradient, s.damping);
    if (!s.step.allFinite() || s.step.norm() < 0.01 * tolerance)
    {
      return false;
    }
    const double e = f(s.x + s.step, s.trial);
    ++s.evaluations;
    if (e < s.energy)
    {
      const bool converged = s.energy - e <= 1e-10 * s.energy || s.step.norm() < tolerance;
      s.x += s.step;
      s.energy = e;
      std::swap(s.residual, s.trial);
      accepted();
      s.damping = std::max(s.damping * 0.3, 1e-9);
      return !converged;
    }
    s.damping *= 10.0;
  }
  return false;
}

void quasi_newton_search(const ResidualEnergy& f,
  const std::function<void()>& accepted,
  int budget,
  double tolerance,
  RotationSearch& s)
{
  constexpr double h = 1e-6;
  for (int iteration = 0; s.evaluations + 4 <= budget; ++iteration)
  {
    forward_jacobian(f, h, s);
    const Eigen::Vector3d g = s.jacobian.transpose() * s.residual;
    s.hessian = iteration == 0 ? Eigen::Matrix3d(s.jacobian.transpose() * s.jacobian)
                               : bfgs_update(s.hessian, s.step, g - s.gradient);
    s.gradient = g;
    if (!descend(f, accepted, budget, tolerance, s))
    {
      break;
    }
  }
}
} // namespace drag_steps
} // namespace mdcore
