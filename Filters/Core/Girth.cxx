#include "Girth.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mdcore
{
namespace
{
/// Shrinking stops at a point seen from the ball's centre within this angle (30 degrees) of
/// the tangent point.
const double CosSeparation = std::cos(30.0 * M_PI / 180.0);

/// Nodes one nearest-point query may visit (a few hundred in the typical case).
constexpr int SearchBudget = 4096;

/// A static 3-d tree over a point subset for nearest-point queries.
class KdTree
{
public:
  KdTree(const Points& V, std::vector<int> ids)
    : V(V)
    , Ids(std::move(ids))
  {
    this->Build(0, static_cast<int>(this->Ids.size()), 0);
  }

  /// Nearest point to q other than `exclude` closer than sqrt(bound2); -1 if there is none.
  /// Visits at most `budget` nodes: when many points are almost equally far from q (q near
  /// the centre of a sphere) an exact answer costs a visit of the whole tree, and the caller
  /// then takes the best point found so far (or none).
  int Nearest(const Eigen::Vector3d& q, int exclude, double bound2, int budget, double& distance2) const
  {
    int best = -1;
    distance2 = bound2;
    this->Search(0, static_cast<int>(this->Ids.size()), 0, q, exclude, best, distance2, budget);
    return best;
  }

private:
  // Median split: the middle element of [begin, end) is the node, axis = depth % 3.
  void Build(int begin, int end, int depth)
  {
    if (end - begin <= 1)
    {
      return;
    }
    const int mid = (begin + end) / 2, axis = depth % 3;
    std::nth_element(this->Ids.begin() + begin,
      this->Ids.begin() + mid,
      this->Ids.begin() + end,
      [&](int a, int b) { return this->V(a, axis) < this->V(b, axis); });
    this->Build(begin, mid, depth + 1);
    this->Build(mid + 1, end, depth + 1);
  }

  void Search(int begin, int end, int depth, const Eigen::Vector3d& q, int exclude, int& best, double& d2, int& budget)
    const
  {
    if (begin >= end || --budget < 0)
    {
      return;
    }
    const int mid = (begin + end) / 2, axis = depth % 3;
    const int id = this->Ids[mid];
    if (id != exclude)
    {
      const double d = (this->V.row(id).transpose() - q).squaredNorm();
      if (d < d2)
      {
        d2 = d;
        best = id;
      }
    }
    const double delta = q[axis] - this->V(id, axis);
    const bool left = delta < 0;
    this->Search(left ? begin : mid + 1, left ? mid : end, depth + 1, q, exclude, best, d2, budget);
    if (delta * delta < d2)
    {
      this->Search(left ? mid + 1 : begin, left ? end : mid, depth + 1, q, exclude, best, d2, budget);
    }
  }

  const Points& V;
  std::vector<int> Ids;
};
} // namespace

Report girth(const Points& V,
  const Faces& F,
  Eigen::VectorXd& radius,
  const GirthOptions& options,
  const ProgressFunction& progress)
{
  Report report;
  const Eigen::Index n = V.rows();
  radius = Eigen::VectorXd::Zero(n);
  if (n == 0 || F.rows() == 0)
  {
    return report.fail("girth needs a mesh with triangles");
  }
  // Area-weighted point normals; orientation from the signed volume.
  Points normal = Points::Zero(n, 3);
  std::vector<char> used(static_cast<size_t>(n), 0);
  const Eigen::RowVector3d apex = V.colwise().mean();
  double volume = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::RowVector3d area2 = (b - a).cross(c - a);
    volume += (a - apex).dot((b - apex).cross(c - apex));
    for (int k = 0; k < 3; ++k)
    {
      normal.row(F(f, k)) += area2;
      used[F(f, k)] = 1;
    }
  }
  const double inward = volume < 0 ? 1.0 : -1.0;
  std::vector<int> ids;
  for (Eigen::Index p = 0; p < n; ++p)
  {
    if (used[p] && normal.row(p).norm() > 0)
    {
      ids.push_back(static_cast<int>(p));
    }
  }
  if (ids.empty())
  {
    return report.fail("girth: every triangle is degenerate (zero area)");
  }
  Eigen::RowVector3d lo = V.row(ids[0]), hi = lo;
  for (int p : ids)
  {
    lo = lo.cwiseMin(V.row(p));
    hi = hi.cwiseMax(V.row(p));
  }
  const double diagonal = (hi - lo).norm();
  const double cap = 0.5 * diagonal, tiny = 1e-12 * diagonal;
  const KdTree tree(V, ids);
  const size_t interval = std::max<size_t>(1, ids.size() / 50);
  for (size_t i = 0; i < ids.size(); ++i)
  {
    if (i % interval == 0 && progress && !progress(0.95 * static_cast<double>(i) / ids.size()))
    {
      report.aborted = true;
      return report.fail("aborted");
    }
    const int p = ids[i];
    const Eigen::Vector3d x = V.row(p).transpose();
    const Eigen::Vector3d m = inward * normal.row(p).transpose().normalized();
    double r = cap;
    for (int iteration = 0; iteration < 100; ++iteration)
    {
      const Eigen::Vector3d centre = x + r * m;
      // Only points inside the ball matter, and a bounded search keeps a near-spherical
      // shape (all points about equally far from the centre) from costing O(n) per query.
      double d2 = 0;
      const double inside = std::max(r - tiny, 0.0);
      const int q = tree.Nearest(centre, p, inside * inside, SearchBudget, d2);
      if (q < 0)
      {
        break; // no point inside the ball
      }
      const Eigen::Vector3d pq = V.row(q).transpose() - x;
      const double along = m.dot(pq); // > 0 since q is inside a ball tangent at x
      if (!(along > tiny) || pq.squaredNorm() < tiny * tiny)
      {
        break; // q coincides with p
      }
      // The ball tangent at x through q: |x + r m − q| = r.
      const double shrunk = pq.squaredNorm() / (2.0 * along);
      if (!(shrunk < r))
      {
        break;
      }
      // Denoising (Ma et al.): a point seen from the new centre at a small angle from x is
      // a neighbour on the same wall whose offset comes from the normal's error, not from
      // the opposite side; the ball stays as it is.
      const Eigen::Vector3d centreNew = x + shrunk * m;
      const Eigen::Vector3d toX = x - centreNew, toQ = V.row(q).transpose() - centreNew;
      if (toX.dot(toQ) > CosSeparation * toX.norm() * toQ.norm())
      {
        break;
      }
      r = shrunk;
    }
    radius[p] = std::max(r, tiny);
  }
  // Smooth over the mesh neighbours (points used by no triangle are left out).
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      neighbours[F(f, k)].push_back(F(f, (k + 1) % 3));
      neighbours[F(f, k)].push_back(F(f, (k + 2) % 3));
    }
  }
  for (int it = 0; it < options.smoothingIterations; ++it)
  {
    Eigen::VectorXd next = radius;
    for (int p : ids)
    {
      double sum = radius[p];
      int count = 1;
      for (int q : neighbours[p])
      {
        if (radius[q] > 0)
        {
          sum += radius[q];
          ++count;
        }
      }
      next[p] = sum / count;
    }
    radius = next;
  }
  double mean = 0.0;
  for (int p : ids)
  {
    mean += radius[p];
  }
  mean /= static_cast<double>(ids.size());
  for (Eigen::Index p = 0; p < n; ++p)
  {
    if (!(radius[p] > 0))
    {
      radius[p] = mean;
    }
  }
  if (progress)
  {
    progress(1.0);
  }
  return report;
}

double spearman_correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b)
{
  const auto ranks = [](const Eigen::VectorXd& v)
  {
    std::vector<Eigen::Index> order(static_cast<size_t>(v.size()));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](Eigen::Index i, Eigen::Index j) { return v[i] < v[j]; });
    Eigen::VectorXd r(v.size());
    for (size_t i = 0; i < order.size();)
    {
      size_t j = i;
      while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]])
      {
        ++j;
      }
      for (size_t k = i; k <= j; ++k)
      {
        r[order[k]] = 0.5 * static_cast<double>(i + j);
      }
      i = j + 1;
    }
    return r;
  };
  const Eigen::VectorXd ra = ranks(a), rb = ranks(b);
  const Eigen::ArrayXd da = ra.array() - ra.mean(), db = rb.array() - rb.mean();
  return (da * db).sum() / std::sqrt((da * da).sum() * (db * db).sum());
}
} // namespace mdcore
