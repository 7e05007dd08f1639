#include "DragSolver.h"

#include "LearnStiffness.h" // face_frame

#include <Eigen/Dense>

#include <algorithm>
#include <limits>
#include <sstream>

namespace mdcore
{
namespace
{
template<typename... Parts>
std::string cat(const Parts&... parts)
{
  std::ostringstream s;
  s.precision(10);
  (s << ... << parts);
  return s.str();
}

std::string vec(const Eigen::Vector3d& v)
{
  return cat("(", v.x(), ", ", v.y(), ", ", v.z(), ")");
}

constexpr double Infinity = std::numeric_limits<double>::infinity();

/// The tie rule (docs/method.md, Drag): lower energy; on a tie the smaller |θ|, then the smaller θ.
bool better(double energy, double theta, double bestEnergy, double bestTheta)
{
  if (energy != bestEnergy)
  {
    return energy < bestEnergy;
  }
  if (std::abs(theta) != std::abs(bestTheta))
  {
    return std::abs(theta) < std::abs(bestTheta);
  }
  return theta < bestTheta;
}

/// Sample i of n evenly spaced over [lo, hi], the last one exactly hi.
double sample(double lo, double hi, int i, int n)
{
  return i == n - 1 ? hi : lo + (hi - lo) * (static_cast<double>(i) / (n - 1));
}

/// Signed dihedral angle across the edge e between faces with (unnormalised) normals ni, nj:
/// atan2 of sine and cosine, both scaled by |ni| |nj| |e|.
double dihedral(const Eigen::Vector3d& ni, const Eigen::Vector3d& nj, const Eigen::Vector3d& e)
{
  return std::atan2(ni.cross(nj).dot(e), ni.dot(nj) * e.norm());
}

Eigen::Vector3d face_normal(const Points& X, const Faces& F, int f)
{
  const Eigen::Vector3d a = X.row(F(f, 0));
  return (X.row(F(f, 1)).transpose() - a).cross(X.row(F(f, 2)).transpose() - a);
}

double tetra_volume(const Points& X, const Faces& F, int f, const Eigen::Vector3d& apex)
{
  const Eigen::Vector3d a = X.row(F(f, 0)).transpose() - apex, b = X.row(F(f, 1)).transpose() - apex,
                        c = X.row(F(f, 2)).transpose() - apex;
  return a.dot(b.cross(c)) / 6.0;
}

/// ||S − I||²_F for the left polar decomposition T = S Q (Q a proper rotation), from the
/// singular values σ0 <= σ1 <= σ2 of T: S has eigenvalues σ2, σ1 and ±σ0 (− when det T < 0:
/// the reflection goes to the smallest singular direction, as polar_decomposition does).
/// Cheaper than forming S (no eigenvectors).
double polar_stretch_distance2(const Eigen::Matrix3d& T)
{
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(T.transpose() * T, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d& lambda = eigen.eigenvalues(); // increasing
  const double s0 = std::sqrt(std::max(lambda[0], 0.0)) * (T.determinant() < 0.0 ? -1.0 : 1.0);
  const double s1 = std::sqrt(std::max(lambda[1], 0.0)), s2 = std::sqrt(std::max(lambda[2], 0.0));
  return (s0 - 1.0) * (s0 - 1.0) + (s1 - 1.0) * (s1 - 1.0) + (s2 - 1.0) * (s2 - 1.0);
}

bool anchor_is_active(const DeformProblem& P, int a)
{
  for (Eigen::Index f = 0; f < P.anchorOfFace.size(); ++f)
  {
    if (P.anchorOfFace[f] == a && (P.region.empty() || P.region[f]))
    {
      return true;
    }
  }
  return false;
}
} // namespace

const char* drag_term_name(int term)
{
  static const char* names[4] = { "Area", "Volume", "Shape", "Angle" };
  return term >= 0 && term < 4 ? names[term] : "?";
}

bool DragSolver::auto_axis(const MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  int d,
  const Eigen::Vector3d& target,
  Eigen::Vector3d& axis)
{
  const DeformProblem& P = deformer.problem();
  const Eigen::Vector3d c = deformer.anchorCentroids()[d];
  // p: where the lowest-numbered other pinned anchor's centroid is held (c_a + t_a).
  Eigen::Vector3d p = P.rest.colwise().mean().transpose();
  for (int a = 0; a < P.numAnchors; ++a)
  {
    if (a != d && P.pinned[a] && anchor_is_active(P, a))
    {
      p = deformer.anchorCentroids()[a] + transforms[a].translation;
      break;
    }
  }
  const Eigen::Vector3d n = (p - c).cross(target - c);
  const double length = n.norm();
  if (!(length > 1e-9 * (p - c).norm() * (target - c).norm()))
  {
    return false;
  }
  axis = n / length;
  return true;
}

void DragSolver::precompute(const MaterialDeformer& deformer)
{
  const DeformProblem& P = deformer.problem();
  const int m = static_cast<int>(P.faces.rows());
  const std::vector<char>& degenerate = deformer.degenerate();
  this->Face.clear();
  this->Slot.assign(m, -1);
  for (int f = 0; f < m; ++f)
  {
    if ((P.region.empty() || P.region[f]) && !degenerate[f])
    {
      this->Slot[f] = static_cast<int>(this->Face.size());
      this->Face.push_back(f);
    }
  }
  const size_t numFaces = this->Face.size();
  this->Shear.resize(numFaces);
  this->RestArea.resize(numFaces);
  this->RestFrameInverse.resize(numFaces);
  this->Normal.resize(numFaces);
  this->Apex = P.rest.colwise().mean().transpose();
  this->RestVolume = 0.0;
  for (size_t s = 0; s < numFaces; ++s)
  {
    const int f = this->Face[s];
    this->Shear[s] = P.shear[f];
    this->RestArea[s] = 0.5 * face_normal(P.rest, P.faces, f).norm();
    const Eigen::Vector3d a = P.rest.row(P.faces(f, 0)), b = P.rest.row(P.faces(f, 1)), c = P.rest.row(P.faces(f, 2));
    this->RestFrameInverse[s] = face_frame(a, b, c).inverse();
    this->RestVolume += tetra_volume(P.rest, P.faces, f, this->Apex);
  }
  // The dual edges E (docs/method.md, Notation) among the active non-degenerate faces.
  this->AngleEdge.clear();
  this->AngleBending.clear();
  this->RestAngle.clear();
  const bool anisotropic = !P.axisBending.empty();
  for (size_t e = 0; e < P.duals.size(); ++e)
  {
    const DualEdge& de = P.duals[e];
    if (this->Slot[de.face[0]] < 0 || this->Slot[de.face[1]] < 0 ||
        (P.anchorOfFace[de.face[0]] >= 0 && P.anchorOfFace[de.face[1]] >= 0))
    {
      continue;
    }
    this->AngleEdge.push_back(static_cast<int>(e));
    // Anisotropic bending: the mean of the three axes' stiffness (as the scales' weights).
    this->AngleBending.push_back(
      anisotropic ? (P.axisBending[0][e] + P.axisBending[1][e] + P.axisBending[2][e]) / 3.0 : P.bending[e]);
    const Eigen::Vector3d edge = (P.rest.row(de.point[1]) - P.rest.row(de.point[0])).transpose();
    this->RestAngle.push_back(
      dihedral(face_normal(P.rest, P.faces, de.face[0]), face_normal(P.rest, P.faces, de.face[1]), edge));
  }
  this->Preparation = deformer.preparation();
}

Eigen::Index DragSolver::residual_size(const bool need[4]) const
{
  return (need[DragArea] ? static_cast<Eigen::Index>(this->Face.size()) : 0) + (need[DragVolume] ? 1 : 0) +
         (need[DragShape] ? static_cast<Eigen::Index>(this->Face.size()) : 0) +
         (need[DragAngle] ? static_cast<Eigen::Index>(this->AngleEdge.size()) : 0);
}

Eigen::Vector4d DragSolver::evaluate_terms(const DeformProblem& P,
  const Points& X,
  const bool need[4],
  const Eigen::Vector4d& sqrtWeight,
  double* residual)
{
  // Only the terms asked for are computed; sums run in a fixed order (deterministic).
  Eigen::Vector4d terms = Eigen::Vector4d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Faces& F = P.faces;
  const size_t numFaces = this->Face.size();
  if (need[DragArea] || need[DragAngle])
  {
    for (size_t s = 0; s < numFaces; ++s)
    {
      this->Normal[s] = face_normal(X, F, this->Face[s]);
    }
  }
  if (need[DragArea])
  {
    double sum = 0.0;
    for (size_t s = 0; s < numFaces; ++s)
    {
      const double r = this->Shear[s] * (this->RestArea[s] - 0.5 * this->Normal[s].norm());
      sum += r * r;
      if (residual)
      {
        *residual++ = sqrtWeight[DragArea] * r;
      }
    }
    terms[DragArea] = sum;
  }
  if (need[DragVolume])
  {
    double volume = 0.0;
    for (size_t s = 0; s < numFaces; ++s)
    {
      volume += tetra_volume(X, F, this->Face[s], this->Apex);
    }
    const double r = this->RestVolume - volume;
    terms[DragVolume] = r * r;
    if (residual)
    {
      *residual++ = sqrtWeight[DragVolume] * r;
    }
  }
  if (need[DragShape])
  {
    double sum = 0.0;
    for (size_t s = 0; s < numFaces; ++s)
    {
      const int f = this->Face[s];
      const Eigen::Vector3d a = X.row(F(f, 0)), b = X.row(F(f, 1)), c = X.row(F(f, 2));
      const Eigen::Matrix3d T = face_frame(a, b, c) * this->RestFrameInverse[s];
      const double r = this->Shear[s] * std::sqrt(polar_stretch_distance2(T));
      sum += r * r;
      if (residual)
      {
        *residual++ = sqrtWeight[DragShape] * r;
      }
    }
    terms[DragShape] = sum;
  }
  if (need[DragAngle])
  {
    const std::vector<DualEdge>& duals = P.duals;
    double sum = 0.0;
    for (size_t i = 0; i < this->AngleEdge.size(); ++i)
    {
      const DualEdge& de = duals[this->AngleEdge[i]];
      const Eigen::Vector3d edge = (X.row(de.point[1]) - X.row(de.point[0])).transpose();
      const double alpha = dihedral(this->Normal[this->Slot[de.face[0]]], this->Normal[this->Slot[de.face[1]]], edge);
      // A change of the angle, not of its representative: wrapped into [-pi, pi] (both angles
      // are in [-pi, pi], so one turn at most).
      double change = this->RestAngle[i] - alpha;
      change += change > M_PI ? -2.0 * M_PI : change < -M_PI ? 2.0 * M_PI : 0.0;
      const double r = this->AngleBending[i] * change;
      sum += r * r;
      if (residual)
      {
        *residual++ = sqrtWeight[DragAngle] * r;
      }
    }
    terms[DragAngle] = sum;
  }
  return terms;
}
Eigen::Vector4d DragSolver::terms(const MaterialDeformer& deformer, const Points& X)
{
  if (!deformer.prepared() || X.rows() != deformer.problem().rest.rows())
  {
    return Eigen::Vector4d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  if (this->Preparation == 0 || this->Preparation != deformer.preparation())
  {
    this->precompute(deformer);
  }
  const bool all[4] = { true, true, true, true };
  return this->evaluate_terms(deformer.problem(), X, all, Eigen::Vector4d::Ones(), nullptr);
}

Report DragSolver::solve(MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  const DragOptions& options,
  DragResult& result,
  const Eigen::Matrix3d& axes)
{
  Report report;
  // ---- validation: every message names the culprit and what to do
  if (!deformer.prepared())
  {
    return report.fail("drag: the deformer is not prepared (prepare() must succeed first)");
  }
  const DeformProblem& P = deformer.problem();
  const int k = P.numAnchors, d = options.dragAnchor;
  if (static_cast<int>(transforms.size()) != k)
  {
    return report.fail(cat("drag: ", transforms.size(), " transforms for ", k, " anchors"));
  }
  if (d < 0 || d >= k)
  {
    return report.fail(cat("drag anchor ", d, " is out of range: there are ", k, " anchors (0 to ", k - 1, ")"));
  }
  if (!P.pinned[d])
  {
    return report.fail(
      cat("drag anchor ", d, " is not pinned: mark it pinned (before prepare()) so that its points follow the target"));
  }
  if (!anchor_is_active(P, d))
  {
    return report.fail(cat("drag anchor ", d, " has no cells inside the region of interest"));
  }
  if (!options.target.allFinite())
  {
    return report.fail(cat("drag target ", vec(options.target), " is not finite"));
  }
  for (int t = 0; t < 4; ++t)
  {
    if (!(std::isfinite(options.functional[t]) && options.functional[t] >= 0.0))
    {
      return report.fail(cat("functional weight ",
        drag_term_name(t),
        " is ",
        options.functional[t],
        ": weights must be finite numbers >= 0"));
    }
  }
  if (!(options.functional.maxCoeff() > 0.0))
  {
    return report.fail("all functional weights are 0: give at least one of Area, Volume, Shape, Angle a weight > 0");
  }
  if (!(std::isfinite(options.angleMin) && std::isfinite(options.angleMax) && options.angleMin < options.angleMax))
  {
    return report.fail(cat("angle range [",
      options.angleMin,
      ", ",
      options.angleMax,
      "] is not valid: need finite angleMin < angleMax (radians)"));
  }
  if (options.bruteForceSamples < 2)
  {
    return report.fail(cat("brute-force samples ", options.bruteForceSamples, " < 2: both ends need a sample"));
  }
  if (options.coarseSamples < 2)
  {
    return report.fail(cat("coarse samples ", options.coarseSamples, " < 2: both ends need a sample"));
  }
  // Every sample is a blend and a solve: an absurd count would hang the filter (and the coarse
  // grid would allocate it).
  constexpr int maxSamples = 100000;
  const bool brute = options.solver == AngleSolver::BruteForce;
  if ((brute ? options.bruteForceSamples : options.coarseSamples) > maxSamples)
  {
    return report.fail(cat(brute ? "brute-force samples " : "coarse samples ",
      brute ? options.bruteForceSamples : options.coarseSamples,
      " > ",
      maxSamples,
      ": too many (each sample is one solve); use at most ",
      maxSamples));
  }
  if (!(std::isfinite(options.tolerance) && options.tolerance > 0.0))
  {
    return report.fail(cat("angle tolerance ", options.tolerance, " is not a finite number > 0"));
  }
  if (options.maxFreeEvaluations < 0)
  {
    return report.fail(cat("free-rotation evaluation budget ", options.maxFreeEvaluations, " < 0"));
  }
  for (int a = 0; a < k; ++a)
  {
    // The drag anchor's rotation is the unknown and its translation follows the target.
    AnchorTransform t = transforms[a];
    if (a == d)
    {
      t.axis = Eigen::Vector3d::UnitZ();
      t.angleDegrees = 0.0;
      t.translation.setZero();
    }
    if (const std::string why = validate_transform(t); !why.empty())
    {
      return report.fail(cat("anchor ", a, ": ", why));
    }
  }
  Eigen::Vector3d axis;
  const auto fixedAxis = [&](const char* why) -> bool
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
    if (!fixedAxis(""))
    {
      return report;
    }
  }
  else if (!auto_axis(deformer, transforms, d, options.target, axis))
  {
    if (!fixedAxis("the drag is collinear (no automatic rotation axis) and the "))
    {
      return report;
    }
    // The target on the rest centroid is the handle's neutral position (where the GUI puts it
    // when a drag starts): no plane to speak of, nothing to warn about.
    if (options.target != deformer.anchorCentroids()[d])
    {
      report.warnings.push_back(cat("drag: the target ",
        vec(options.target),
        " is collinear with the drag anchor's rest centroid and the pinned anchor (or equal to the centroid): "
        "rotating about the fixed axis ",
        vec(axis)));
    }
  }

  // ---- set-up (rest data once per preparation; buffers reused)
  if (this->Preparation == 0 || this->Preparation != deformer.preparation())
  {
    this->precompute(deformer);
  }
  const Eigen::Vector4d& w = options.functional;
  const Eigen::Vector4d sqrtW = w.cwiseSqrt();
  const bool need[4] = { w[0] > 0.0, w[1] > 0.0, w[2] > 0.0, w[3] > 0.0 };
  const Eigen::Vector3d c = deformer.anchorCentroids()[d];
  this->Work = transforms;
  this->Work[d].translation = options.target - c;
  int evaluations = 0;
  // One evaluation: the drag anchor at scale s_d · R(axisOf, angle), blend + back-substitution
  // into Current, then the functional (and its residuals if asked).
  const auto evaluate = [&](const Eigen::Vector3d& axisOf, double angle, double* residual)
  {
    this->Work[d].axis = axisOf;
    this->Work[d].angleDegrees = angle * (180.0 / M_PI);
    deformer.deform(this->Work, this->Current, axes); // inputs validated above: cannot fail
    ++evaluations;
    const Eigen::Vector4d t = this->evaluate_terms(P, this->Current, need, sqrtW, residual);
    double e = 0.0;
    for (int i = 0; i < 4; ++i)
    {
      e += need[i] ? w[i] * t[i] : 0.0;
    }
    return std::isfinite(e) ? e : Infinity;
  };

  // ---- 1-D search over θ about axis; Best holds the best evaluated deformation
  double bestTheta = 0.0, bestEnergy = Infinity;
  bool haveBest = false;
  const auto consider = [&](double theta)
  {
    const double e = evaluate(axis, theta, nullptr);
    if (!haveBest || better(e, theta, bestEnergy, bestTheta))
    {
      haveBest = true;
      bestTheta = theta;
      bestEnergy = e;
      std::swap(this->Current, this->Best);
    }
    return e;
  };
  const double lo = options.angleMin, hi = options.angleMax;
  if (options.solver == AngleSolver::BruteForce)
  {
    for (int i = 0; i < options.bruteForceSamples; ++i)
    {
      consider(sample(lo, hi, i, options.bruteForceSamples));
    }
  }
  else
  {
    // Bracket: the best coarse sample and its neighbours (one-sided at an end of the range).
    const int n = options.coarseSamples;
    std::vector<double> grid(n), energy(n);
    int b = 0;
    for (int i = 0; i < n; ++i)
    {
      grid[i] = sample(lo, hi, i, n);
      energy[i] = consider(grid[i]);
      b = better(energy[i], grid[i], energy[b], grid[b]) ? i : b;
    }
    const int ia = std::max(b - 1, 0), ic = std::min(b + 1, n - 1);
    double a = grid[ia], cc = grid[ic];
    const double tol = options.tolerance;
    if (options.solver == AngleSolver::BinarySearch)
    {
      // Bisection on the sign of the forward difference at m (the derivative at m + h/2).
      const double h = tol / 8.0;
      for (int it = 0; it < 200 && cc - a > tol; ++it)
      {
        const double mid = 0.5 * (a + cc);
        const double f0 = consider(mid), f1 = consider(mid + h);
        (f1 > f0 ? cc : a) = mid + 0.5 * h;
      }
    }
    else
    {
      // Brent's localmin on [a, cc] started from the coarse minimum x, with the two coarse
      // neighbours as the other parabola points: the first step fits the coarse parabola.
      constexpr double golden = 0.3819660112501051;
      double x = grid[b], fx = energy[b];
      // w: the better neighbour distinct from x, v: the other (= w at an end of the range).
      int iw = ia == b ? ic : ia, iv = ic == b ? ia : ic;
      if (iv != b && better(energy[iv], grid[iv], energy[iw], grid[iw]))
      {
        std::swap(iw, iv);
      }
      iv = iv == b ? iw : iv;
      double wv = grid[iw], fw = energy[iw], v = grid[iv], fv = energy[iv];
      double step = cc - a, previous = cc - a;
      const double tol1 = 0.25 * tol + 1e-12, tol2 = 2.0 * tol1;
      for (int it = 0; it < 200; ++it)
      {
        const double xm = 0.5 * (a + cc);
        if (std::abs(x - xm) <= tol2 - 0.5 * (cc - a))
        {
          break;
        }
        bool parabolic = false;
        if (std::abs(previous) > tol1)
        {
          double r = (x - wv) * (fx - fv), q = (x - v) * (fx - fw);
          double p = (x - v) * q - (x - wv) * r;
          q = 2.0 * (q - r);
          if (q > 0.0)
          {
            p = -p;
          }
          q = std::abs(q);
          const double older = previous;
          previous = step;
          if (q > 0.0 && std::abs(p) < std::abs(0.5 * q * older) && p > q * (a - x) && p < q * (cc - x))
          {
            step = p / q;
            const double u = x + step;
            if (u - a < tol2 || cc - u < tol2)
            {
              step = xm >= x ? tol1 : -tol1;
            }
            parabolic = true;
          }
        }
        if (!parabolic)
        {
          previous = (x >= xm ? a : cc) - x;
          step = golden * previous;
        }
        const double u = std::abs(step) >= tol1 ? x + step : x + (step >= 0.0 ? tol1 : -tol1);
        const double fu = consider(u);
        if (fu <= fx)
        {
          (u >= x ? a : cc) = x;
          v = wv;
          fv = fw;
          wv = x;
          fw = fx;
          x = u;
          fx = fu;
        }
        else
        {
          (u < x ? a : cc) = u;
          if (fu <= fw || wv == x)
          {
            v = wv;
            fv = fw;
            wv = u;
            fw = fu;
          }
          else if (fu <= fv || v == x || v == wv)
          {
            v = u;
            fv = fu;
          }
        }
      }
    }
  }
  result.searchEvaluations = evaluations;
  Eigen::Vector3d rotation = bestTheta * axis;

  // ---- Free: a damped quasi-Newton search on the full rotation vector r from the 1-D result.
  // The model Hessian starts as Gauss–Newton's JᵀJ (the functionals are sums of squares) and
  // is corrected by BFGS updates from the gradients Jᵀ res, since the residuals are not small
  // (J by forward differences, 3 evaluations per iteration). Only decreases are accepted, so
  // it never ends worse than the 1-D search.
  if (options.axisMode == RotationAxisMode::Free && options.maxFreeEvaluations > 0)
  {
    const Eigen::Index size = this->residual_size(need);
    this->Residual.resize(size);
    this->TrialResidual.resize(size);
    this->Jacobian.resize(size, 3);
    this->evaluate_terms(P, this->Best, need, sqrtW, this->Residual.data()); // no solve: Best is there
    const int budget = evaluations + options.maxFreeEvaluations;
    const auto evaluateVector = [&](const Eigen::Vector3d& r, Eigen::VectorXd& residual)
    {
      const double length = r.norm();
      return evaluate(length > 0.0 ? Eigen::Vector3d(r / length) : axis, length, residual.data());
    };
    Eigen::Vector3d x = rotation, gradient = Eigen::Vector3d::Zero(), step = Eigen::Vector3d::Zero();
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    double energy = bestEnergy, lambda = 1e-3;
    constexpr double h = 1e-6;
    for (int iteration = 0; evaluations + 4 <= budget; ++iteration)
    {
      for (int j = 0; j < 3; ++j)
      {
        evaluateVector(x + h * Eigen::Vector3d::Unit(j), this->TrialResidual);
        this->Jacobian.col(j) = (this->TrialResidual - this->Residual) / h;
      }
      const Eigen::Vector3d g = this->Jacobian.transpose() * this->Residual; // half the gradient of E
      if (iteration == 0)
      {
        H = this->Jacobian.transpose() * this->Jacobian;
      }
      else
      {
        const Eigen::Vector3d y = g - gradient, Hs = H * step;
        const double ys = y.dot(step), sHs = step.dot(Hs);
        if (ys > 1e-12 * std::sqrt(y.squaredNorm() * step.squaredNorm()) && sHs > 0.0)
        {
          H += y * y.transpose() / ys - Hs * Hs.transpose() / sHs;
        }
      }
      gradient = g;
      bool accepted = false, converged = false;
      while (!accepted && !converged && evaluations < budget && lambda < 1e12)
      {
        Eigen::Matrix3d damped = H;
        damped.diagonal() += lambda * H.diagonal() + Eigen::Vector3d::Constant(1e-15 * H.trace());
        step = -damped.ldlt().solve(g);
        if (!step.allFinite() || step.norm() < 0.01 * options.tolerance)
        {
          converged = true;
          break;
        }
        const double e = evaluateVector(x + step, this->TrialResidual);
        if (e < energy)
        {
          accepted = true;
          converged = energy - e <= 1e-10 * energy || step.norm() < options.tolerance;
          x += step;
          energy = e;
          std::swap(this->Residual, this->TrialResidual);
          std::swap(this->Current, this->Best);
          lambda = std::max(lambda * 0.3, 1e-9);
        }
        else
        {
          lambda *= 10.0;
        }
      }
      if (converged || !accepted)
      {
        break;
      }
    }
    if (energy < bestEnergy)
    {
      bestEnergy = energy;
      rotation = x;
    }
  }

  // ---- result
  const double length = rotation.norm();
  if (options.axisMode == RotationAxisMode::Free && length > 0.0)
  {
    // Report the axis on the 1-D axis' side so that θ stays comparable with Auto's.
    const double sign = rotation.dot(axis) < 0.0 ? -1.0 : 1.0;
    result.axis = sign * rotation / length;
    result.angle = sign * length;
  }
  else
  {
    result.axis = axis;
    result.angle = options.axisMode == RotationAxisMode::Free ? 0.0 : bestTheta;
  }
  result.rotationVector = rotation;
  result.transform = this->Work[d];
  result.transform.axis = result.axis;
  result.transform.angleDegrees = result.angle * (180.0 / M_PI);
  result.energy = bestEnergy;
  result.evaluations = evaluations;
  std::swap(result.positions, this->Best);
  result.terms = this->evaluate_terms(P, result.positions, need, sqrtW, nullptr);
  if (!std::isfinite(bestEnergy))
  {
    report.warnings.push_back("drag: every evaluated deformation was non-finite");
  }
  return report;
}

Report drag(MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  const DragOptions& options,
  DragResult& result,
  const Eigen::Matrix3d& axes)
{
  DragSolver solver;
  return solver.solve(deformer, transforms, options, result, axes);
}
} // namespace mdcore
