#include "LearnStiffness.h"

#include "Messages.h"
#include "Parallel.h"
#include "Stiffness.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace mdcore
{
namespace
{
std::string PointText(const Eigen::RowVector3d& p)
{
  return cat("(", p[0], ", ", p[1], ", ", p[2], ")");
}

/// Higham's scaled Newton iteration X <- (g X + (g X)^-T) / 2, g = det(X)^(-1/3), for the
/// orthogonal polar factor of a well-conditioned T with det T > 0. False if it did not converge.
bool PolarNewton(const Eigen::Matrix3d& T, Eigen::Matrix3d& Q)
{
  // Quadratic convergence: once a step changes X by <= 1e-9, one more step reaches round-off.
  // The scaling g only speeds up the first steps; it is switched off once X is close (Higham).
  Eigen::Matrix3d X = T;
  bool last = false, scaled = true;
  for (int iteration = 0; iteration < 40; ++iteration)
  {
    // X^-T = cofactor(X) / det, det = x0 . (x1 x x2).
    Eigen::Matrix3d cof;
    cof.col(0) = X.col(1).cross(X.col(2));
    cof.col(1) = X.col(2).cross(X.col(0));
    cof.col(2) = X.col(0).cross(X.col(1));
    const double det = X.col(0).dot(cof.col(0));
    if (!(det > 0.0) || !std::isfinite(det))
    {
      return false;
    }
    const double g = scaled ? 1.0 / std::cbrt(det) : 1.0;
    const Eigen::Matrix3d next = 0.5 * (g * X + cof / (g * det));
    const double change = (next - X).lpNorm<Eigen::Infinity>();
    X = next;
    if (last)
    {
      Q = X;
      return true;
    }
    last = change <= 1e-9;
    scaled = scaled && change > 1e-2;
  }
  return false;
}
} // namespace

Eigen::Matrix3d face_frame(const Eigen::Vector3d& v1, const Eigen::Vector3d& v2, const Eigen::Vector3d& v3)
{
  Eigen::Matrix3d V;
  V.col(0) = v2 - v1;
  V.col(1) = v3 - v1;
  const Eigen::Vector3d n = V.col(0).cross(V.col(1));
  const double len = n.norm();
  V.col(2) = len > 0.0 ? Eigen::Vector3d(n / std::sqrt(len)) : Eigen::Vector3d::Zero();
  return V;
}

void polar_decomposition_svd(const Eigen::Matrix3d& T, Eigen::Matrix3d& S, Eigen::Matrix3d& Q)
{
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(T, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d& W = svd.matrixV();
  Eigen::Vector3d sigma = svd.singularValues(); // descending
  if ((U * W.transpose()).determinant() < 0.0)
  {
    U.col(2) = -U.col(2);
    sigma[2] = -sigma[2];
  }
  Q = U * W.transpose();
  S = U * sigma.asDiagonal() * U.transpose();
  S = 0.5 * (S + S.transpose()).eval();
}

void polar_decomposition(const Eigen::Matrix3d& T, Eigen::Matrix3d& S, Eigen::Matrix3d& Q)
{
  const double norm = T.norm();
  // det T / |T|_F^3 is 3^(-3/2) for a rotation and ~ 1/condition^2 for an ill-conditioned T.
  if (norm > 0.0 && std::isfinite(norm) && T.determinant() > 1e-6 * norm * norm * norm && PolarNewton(T, Q))
  {
    S = T * Q.transpose();
    S = 0.5 * (S + S.transpose()).eval();
    return;
  }
  polar_decomposition_svd(T, S, Q);
}

double percentile(Eigen::VectorXd values, double q)
{
  const Eigen::Index n = values.size();
  if (n == 0)
  {
    return 0.0;
  }
  // numpy: quantile = q / 100, virtual index (n - 1) * quantile, clipped to [0, n - 1].
  const double index = static_cast<double>(n - 1) * (q / 100.0);
  Eigen::Index below, above;
  double gamma;
  if (!(index < static_cast<double>(n - 1)))
  {
    below = above = n - 1;
    gamma = 0.0;
  }
  else if (index < 0.0)
  {
    below = above = 0;
    gamma = 0.0;
  }
  else
  {
    below = static_cast<Eigen::Index>(std::floor(index));
    above = below + 1;
    gamma = index - static_cast<double>(below);
  }
  double* data = values.data();
  std::nth_element(data, data + below, data + n);
  const double a = data[below];
  const double b = above == below ? a : *std::min_element(data + below + 1, data + n);
  // numpy's _lerp: a + (b - a) t, or b - (b - a) (1 - t) when t >= 0.5.
  const double diff = b - a;
  return gamma >= 0.5 ? b - diff * (1.0 - gamma) : a + diff * gamma;
}

double clamped_max(const Eigen::Ref<const Eigen::VectorXd>& raw, double p)
{
  if (raw.size() == 0)
  {
    return 0.0;
  }
  const Eigen::VectorXd r = (raw.array() <= LearnRawZero).select(0.0, raw);
  return std::min(percentile(r, 100.0 - p), r.maxCoeff());
}

Eigen::VectorXd scale_stiffness(const Eigen::Ref<const Eigen::VectorXd>& raw, double top, double epsilon)
{
  Eigen::VectorXd phi(raw.size());
  for (Eigen::Index e = 0; e < raw.size(); ++e)
  {
    const double r = raw[e] <= LearnRawZero ? 0.0 : std::min(raw[e], top);
    // 1 - (1 - eps) r / top, with both ends exact (r = 0 gives 1, r = top gives eps).
    phi[e] = !(top > 0.0) || r == 0.0 ? 1.0 : r == top ? epsilon : std::max(epsilon, 1.0 - (1.0 - epsilon) * (r / top));
  }
  return phi;
}

Eigen::VectorXd stiffness_from_raw(const Eigen::Ref<const Eigen::VectorXd>& raw, double p, double epsilon)
{
  return scale_stiffness(raw, clamped_max(raw, p), epsilon);
}

Eigen::VectorXd point_bending(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& bending,
  int numPoints)
{
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(numPoints);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(numPoints);
  for (size_t e = 0; e < duals.size(); ++e)
  {
    for (int s = 0; s < 2; ++s)
    {
      sum[duals[e].point[s]] += bending[static_cast<Eigen::Index>(e)];
      count[duals[e].point[s]] += 1.0;
    }
  }
  return (count.array() > 0).select(sum.array() / count.array().max(1.0), 1.0).matrix();
}

Report StiffnessLearner::begin(const Points& V,
  const Faces& F,
  const LearnOptions& options,
  const std::vector<long long>& faceLabel)
{
  Report report;
  const auto label = [&](Eigen::Index f)
  { return faceLabel.size() == static_cast<size_t>(F.rows()) ? faceLabel[f] : static_cast<long long>(f); };
  if (V.rows() == 0 || F.rows() == 0)
  {
    return report.fail(cat("the reference mesh is empty (", V.rows(), " points, ", F.rows(), " triangles)"));
  }
  if (!(options.percentile >= 0.0 && options.percentile <= 100.0))
  {
    return report.fail(cat("Percentile must be in [0, 100] (it is ", options.percentile, ")"));
  }
  if (!(options.epsilon > 0.0 && options.epsilon <= 1.0))
  {
    return report.fail(cat("Epsilon must be in (0, 1] (it is ", options.epsilon, ")"));
  }
  const int n = static_cast<int>(V.rows());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int p = 0; p < n; ++p) // unused points too: the output copies them
  {
    if (!V.row(p).allFinite())
    {
      return report.fail(cat("reference point ", p, " is not finite ", PointText(V.row(p))));
    }
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int p = F(f, c);
      if (p < 0 || p >= n)
      {
        return report.fail(
          cat("reference cell ", label(f), " uses point ", p, ", which does not exist (", n, " points)"));
      }
      if (!V.row(p).allFinite())
      {
        return report.fail(cat("reference point ", p, " is not finite ", PointText(V.row(p))));
      }
      lo = lo.cwiseMin(V.row(p).transpose());
      hi = hi.cwiseMax(V.row(p).transpose());
    }
  }
  const double diagonal2 = (hi - lo).squaredNorm();
  if (F.rows() > 0 && !((hi - lo).stableNorm() >= 1e-50 && (hi - lo).stableNorm() <= 1e50))
  {
    return report.fail(cat("the reference mesh's size (bounding-box diagonal ",
      (hi - lo).stableNorm(),
      ") is outside 1e-50 to 1e50, where squared lengths overflow or underflow double precision: scale the "
      "coordinates (e.g. with a Transform filter)"));
  }
  std::vector<Eigen::Matrix3d> inverse(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (!(area > 1e-14 * diagonal2))
    {
      return report.fail(cat("reference cell ",
        label(f),
        " is degenerate (area ",
        area,
        ", points ",
        F(f, 0),
        ", ",
        F(f, 1),
        ", ",
        F(f, 2),
        "): its deformation gradient is undefined; remove it or fix the mesh"));
    }
    inverse[f] = face_frame(a, b, c).inverse();
  }
  this->Options = options;
  this->F = F;
  this->FaceLabel = faceLabel;
  this->NumPoints = n;
  this->Duals = dual_edges(F, n);
  this->FrameInverse = std::move(inverse);
  this->Q.assign(static_cast<size_t>(F.rows()), Eigen::Matrix3d::Identity());
  this->RawShear = Eigen::VectorXd::Zero(F.rows());
  const auto numDuals = static_cast<Eigen::Index>(this->Duals.size());
  this->RawBending = Eigen::VectorXd::Zero(numDuals);
  for (Eigen::VectorXd& r : this->RawAxis)
  {
    r = options.anisotropic ? Eigen::VectorXd::Zero(numDuals) : Eigen::VectorXd();
  }
  this->NumPoses = 0;
  this->Begun = true;
  return report;
}

Report StiffnessLearner::add_pose(const Points& pose, const std::string& poseName, const ProgressFunction& progress)
{
  Report report;
  if (!this->Begun)
  {
    return report.fail(cat(poseName, ": no reference mesh (call begin first)"));
  }
  if (pose.rows() != this->NumPoints)
  {
    const Eigen::Index first = std::min<Eigen::Index>(pose.rows(), this->NumPoints);
    return report.fail(cat(poseName,
      " has ",
      pose.rows(),
      " points; the reference has ",
      this->NumPoints,
      " (point ",
      first,
      pose.rows() < this->NumPoints ? " is the first one missing" : " is the first extra one",
      "): poses need the reference's points and triangles"));
  }
  for (Eigen::Index p = 0; p < pose.rows(); ++p)
  {
    if (!pose.row(p).allFinite())
    {
      return report.fail(cat(poseName, ": point ", p, " is not finite ", PointText(pose.row(p))));
    }
  }
  // Every element of the loops below is written by one chunk: the result does not depend on
  // the thread count.
  const auto runFor = [](Eigen::Index count, const std::function<void(Eigen::Index, Eigen::Index)>& body)
  { parallel_for(0, count, 2048, body); };

  // Per face: T = Ṽ V⁻¹ = S Q; keep Q, and the pose's shear ||S − I||².
  const Eigen::Index m = this->F.rows();
  Eigen::VectorXd shear(m);
  runFor(m,
    [&](Eigen::Index begin, Eigen::Index end)
    {
      Eigen::Matrix3d S;
      for (Eigen::Index f = begin; f < end; ++f)
      {
        const Eigen::Vector3d a = pose.row(this->F(f, 0)), b = pose.row(this->F(f, 1)), c = pose.row(this->F(f, 2));
        const Eigen::Matrix3d T = face_frame(a, b, c) * this->FrameInverse[f];
        polar_decomposition(T, S, this->Q[f]);
        shear[f] = (S - Eigen::Matrix3d::Identity()).squaredNorm();
      }
    });
  // A non-finite gradient (a pose scaled far beyond the reference) would be dropped silently by
  // the max over poses below (std::max ignores NaN).
  for (Eigen::Index f = 0; f < m; ++f)
  {
    if (!std::isfinite(shear[f]) || !this->Q[f].allFinite())
    {
      return report.fail(cat(poseName,
        ": the deformation of cell ",
        this->FaceLabel.size() == static_cast<size_t>(m) ? this->FaceLabel[f] : static_cast<long long>(f),
        " overflows double precision (shear ",
        shear[f],
        "); the pose may be scaled far from the reference"));
    }
  }
  if (progress && !progress(0.6))
  {
    report.aborted = true;
    return report.fail(cat(poseName, ": aborted"));
  }

  // Per dual edge: ||Q_i − Q_j||², and with anisotropy its split over the axes by the rotation
  // vector of Q_i Q_jᵀ (the squared components of its unit axis).
  const bool anisotropic = this->Options.anisotropic;
  runFor(static_cast<Eigen::Index>(this->Duals.size()),
    [&](Eigen::Index begin, Eigen::Index end)
    {
      for (Eigen::Index e = begin; e < end; ++e)
      {
        const DualEdge& d = this->Duals[e];
        const Eigen::Matrix3d& Qi = this->Q[d.face[0]];
        const Eigen::Matrix3d& Qj = this->Q[d.face[1]];
        const double value = (Qi - Qj).squaredNorm();
        this->RawBending[e] = std::max(this->RawBending[e], value);
        if (anisotropic)
        {
          const Eigen::Quaterniond q(Eigen::Matrix3d(Qi * Qj.transpose()));
          const Eigen::Vector3d v = q.vec();
          const double v2 = v.squaredNorm();
          for (int axis = 0; axis < 3; ++axis)
          {
            const double part = v2 > 0.0 ? value * (v[axis] * v[axis] / v2) : 0.0;
            this->RawAxis[axis][e] = std::max(this->RawAxis[axis][e], part);
          }
        }
      }
    });
  this->RawShear = this->RawShear.cwiseMax(shear);
  ++this->NumPoses;
  if (progress)
  {
    progress(1.0);
  }
  return report;
}

Report StiffnessLearner::finish(LearnedStiffness& out) const
{
  Report report;
  if (!this->Begun)
  {
    return report.fail("no reference mesh");
  }
  if (this->NumPoses == 0)
  {
    return report.fail("no poses: at least one pose is needed to learn stiffness");
  }
  const double p = this->Options.percentile, eps = this->Options.epsilon;
  const int m = static_cast<int>(this->F.rows());
  LearnedStiffness r;
  r.duals = this->Duals;
  r.numPoses = this->NumPoses;
  r.rawShear = this->RawShear;
  r.rawBending = this->RawBending;
  r.shear = stiffness_from_raw(this->RawShear, p, eps);
  r.bending = stiffness_from_raw(this->RawBending, p, eps);
  r.bendingFaceEdges = face_edges_from_bending(r.duals, r.bending, m);
  r.pointBending = point_bending(r.duals, r.bending, this->NumPoints);
  if (this->Options.anisotropic)
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      // The isotropic rule per axis (its own clamp and max): a uniform factor on one axis' field
      // would not change that axis' weights anyway; what the rule fixes is the pattern.
      r.rawBendingAxis[axis] = this->RawAxis[axis];
      r.bendingAxis[axis] = stiffness_from_raw(this->RawAxis[axis], p, eps);
      r.bendingAxisFaceEdges[axis] = face_edges_from_bending(r.duals, r.bendingAxis[axis], m);
    }
  }
  const bool finite = r.shear.allFinite() && r.bending.allFinite() && r.bendingAxis[0].allFinite() &&
                      r.bendingAxis[1].allFinite() && r.bendingAxis[2].allFinite();
  if (!finite)
  {
    return report.fail("the poses' deformation overflows double precision (non-finite stiffness); no output");
  }
  out = std::move(r);
  return report;
}

Report learn_stiffness(const Points& V,
  const Faces& F,
  const std::vector<Points>& poses,
  const LearnOptions& options,
  LearnedStiffness& out,
  const ProgressFunction& progress)
{
  StiffnessLearner learner;
  Report report = learner.begin(V, F, options);
  if (!report.ok)
  {
    return report;
  }
  const double count = static_cast<double>(std::max<size_t>(poses.size(), 1));
  for (size_t s = 0; s < poses.size(); ++s)
  {
    const auto within = [&](double f) { return !progress || progress((static_cast<double>(s) + f) / count); };
    report = learner.add_pose(poses[s], cat("pose ", s), within);
    if (!report.ok)
    {
      return report;
    }
  }
  return learner.finish(out);
}
} // namespace mdcore
