#include "DragSolver.h"
#include "DragSolverSteps.h"
#include "Parallel.h"

#include "LearnStiffness.h" // face_frame

#include <Eigen/Dense>

#include <algorithm>
#include <limits>

namespace mdcore
{
namespace
{
constexpr double Infinity = std::numeric_limits<double>::infinity();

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

/// The functional: the needed terms weighted; infinity for an overflowed deformation.
double weighted_energy(const Eigen::Vector4d& terms, const Eigen::Vector4d& weight, const bool need[4])
{
  double e = 0.0;
  for (int i = 0; i < 4; ++i)
  {
    e += need[i] ? weight[i] * terms[i] : 0.0;
  }
  return std::isfinite(e) ? e : Infinity;
}

/// The axis and angle reported for the drag anchor's rotation vector: the search's, except in
/// Free mode, where they come from the vector itself with the axis on the search axis' side
/// so that θ stays comparable with Auto's (angle 0 for no rotation).
void reported_rotation(const Eigen::Vector3d& rotation,
  const Eigen::Vector3d& searchAxis,
  double searchAngle,
  bool free,
  Eigen::Vector3d& axis,
  double& angle)
{
  const double length = rotation.norm();
  if (free && length > 0.0)
  {
    const double sign = rotation.dot(searchAxis) < 0.0 ? -1.0 : 1.0;
    axis = sign * rotation / length;
    angle = sign * length;
    return;
  }
  axis = searchAxis;
  angle = free ? 0.0 : searchAngle;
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
    if (a != d && P.pinned[a] && drag_steps::anchor_is_active(P, a))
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
    if (P.active(f) && !degenerate[f])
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
  double* residual,
  std::vector<Eigen::Vector3d>& normal) const
{
  // Only the terms asked for are computed; sums run in a fixed order (deterministic).
  Eigen::Vector4d terms = Eigen::Vector4d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Faces& F = P.faces;
  const size_t numFaces = this->Face.size();
  if (need[DragArea] || need[DragAngle])
  {
    for (size_t s = 0; s < numFaces; ++s)
    {
      normal[s] = face_normal(X, F, this->Face[s]);
    }
  }
  if (need[DragArea])
  {
    double sum = 0.0;
    for (size_t s = 0; s < numFaces; ++s)
    {
      const double r = this->Shear[s] * (this->RestArea[s] - 0.5 * normal[s].norm());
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
      const double alpha = dihedral(normal[this->Slot[de.face[0]]], normal[this->Slot[de.face[1]]], edge);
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
  return this->evaluate_terms(deformer.problem(), X, all, Eigen::Vector4d::Ones(), nullptr, this->Normal);
}

Report DragSolver::solve(MaterialDeformer& deformer,
  const std::vector<AnchorTransform>& transforms,
  const DragOptions& options,
  DragResult& result,
  const Eigen::Matrix3d& axes)
{
  Report report;
  if (const std::string why = drag_steps::validate_drag(deformer, transforms, options); !why.empty())
  {
    return report.fail(why);
  }
  Eigen::Vector3d axis;
  report = drag_steps::rotation_axis(deformer, transforms, options, axis);
  if (!report.ok)
  {
    return report;
  }
  if (this->Preparation == 0 || this->Preparation != deformer.preparation())
  {
    this->precompute(deformer);
  }
  const DeformProblem& P = deformer.problem();
  const int d = options.dragAnchor;
  const Eigen::Vector4d& w = options.functional;
  const Eigen::Vector4d sqrtW = w.cwiseSqrt();
  const bool need[4] = { w[0] > 0.0, w[1] > 0.0, w[2] > 0.0, w[3] > 0.0 };
  this->Work = transforms;
  this->Work[d].translation = options.target - deformer.anchorCentroids()[d];
  int evaluations = 0;
  // One evaluation: the drag anchor at scale s_d · R(axisOf, angle), blend + back-substitution
  // into Current, then the functional (and its residuals if asked).
  const auto evaluate = [&](const Eigen::Vector3d& axisOf, double angle, double* residual)
  {
    this->Work[d].axis = axisOf;
    this->Work[d].angleDegrees = angle * (180.0 / M_PI);
    deformer.deform(this->Work, this->Current, axes); // inputs validated above: cannot fail
    ++evaluations;
    return weighted_energy(this->evaluate_terms(P, this->Current, need, sqrtW, residual, this->Normal), w, need);
  };
  const auto keepCurrent = [&] { std::swap(this->Current, this->Best); }; // Best: the best deformation so far

  drag_steps::AngleRecord record([&](double angle) { return evaluate(axis, angle, nullptr); }, keepCurrent);
  // The grid and brute-force samples are independent: with several threads, deform_batch
  // solves them concurrently, each into its own buffer (the same positions as one by one), and
  // each sample's functional is evaluated on the task that solved it. A batch holds 8 samples
  // per thread (a coarse grid is one batch, and the tasks balance), fewer if they would not fit
  // in BatchBytes (at least one per thread): every sample of a batch has its own buffers, which
  // the first drag faults in (the cat's BruteForce: 200 ms more with 129-sample batches).
  const int threads = thread_count();
  if (threads > 1)
  {
    constexpr double BatchBytes = 64.0 * 1024 * 1024;
    const double bytesPerSample = 3.0 * sizeof(double) * 3.0 * static_cast<double>(P.rest.rows()); // positions, scratch
    const int batchSize =
      static_cast<int>(std::clamp(BatchBytes / bytesPerSample, double(threads), 8.0 * static_cast<double>(threads)));
    record.set_batch(
      batchSize,
      [&](const std::vector<double>& angles, std::vector<double>& energies)
      {
        std::vector<std::vector<AnchorTransform>> sets(angles.size(), this->Work);
        for (size_t i = 0; i < angles.size(); ++i)
        {
          sets[i][d].axis = axis;
          sets[i][d].angleDegrees = angles[i] * (180.0 / M_PI);
        }
        this->BatchNormal.resize(std::max(this->BatchNormal.size(), angles.size()), this->Normal);
        deformer.deform_batch(sets,
          this->Batch,
          axes,
          [&](int i)
          {
            const size_t s = static_cast<size_t>(i);
            energies[s] = weighted_energy(
              this->evaluate_terms(P, this->Batch[s], need, sqrtW, nullptr, this->BatchNormal[s]), w, need);
          }); // inputs validated above: cannot fail
        evaluations += static_cast<int>(angles.size());
      },
      [&](int i) { std::swap(this->Batch[static_cast<size_t>(i)], this->Best); });
  }
  drag_steps::angle_search(record, options);
  result.searchEvaluations = evaluations;
  Eigen::Vector3d rotation = record.best().angle * axis;
  double energy = record.best().energy;
  // Free: the full rotation vector from the 1-D result; it keeps only decreases, so it never
  // ends worse than the 1-D search.
  if (options.axisMode == RotationAxisMode::Free && options.maxFreeEvaluations > 0)
  {
    Eigen::VectorXd residual(this->residual_size(need));
    this->evaluate_terms(P, this->Best, need, sqrtW, residual.data(), this->Normal); // no solve: Best is there
    drag_steps::RotationSearch search(rotation, energy, std::move(residual));
    const auto residualEnergy = [&](const Eigen::Vector3d& r, Eigen::VectorXd& out)
    {
      const double length = r.norm();
      return evaluate(length > 0.0 ? Eigen::Vector3d(r / length) : axis, length, out.data());
    };
    drag_steps::quasi_newton_search(residualEnergy, keepCurrent, options.maxFreeEvaluations, options.tolerance, search);
    if (search.energy < energy)
    {
      energy = search.energy;
      rotation = search.x;
    }
  }
  const bool free = options.axisMode == RotationAxisMode::Free;
  reported_rotation(rotation, axis, record.best().angle, free, result.axis, result.angle);
  result.rotationVector = rotation;
  result.transform = this->Work[d];
  result.transform.axis = result.axis;
  result.transform.angleDegrees = result.angle * (180.0 / M_PI);
  result.energy = energy;
  result.evaluations = evaluations;
  std::swap(result.positions, this->Best);
  result.terms = this->evaluate_terms(P, result.positions, need, sqrtW, nullptr, this->Normal);
  if (!std::isfinite(energy))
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
