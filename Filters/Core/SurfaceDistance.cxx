#include "SurfaceDistance.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <unordered_set>
#include <utility>

namespace mdcore
{
namespace
{
constexpr double Infinity = std::numeric_limits<double>::infinity();

/// Faces incident to each point, compressed (start[p] .. start[p + 1] in faces).
struct PointFaces
{
  std::vector<int> start, faces;

  PointFaces(const Faces& F, Eigen::Index numPoints)
    : start(static_cast<size_t>(numPoints) + 1, 0)
  {
    for (Eigen::Index f = 0; f < F.rows(); ++f)
    {
      for (int c = 0; c < 3; ++c)
      {
        ++start[F(f, c) + 1];
      }
    }
    for (size_t p = 1; p < start.size(); ++p)
    {
      start[p] += start[p - 1];
    }
    faces.resize(static_cast<size_t>(start.back()));
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
    {
      for (int c = 0; c < 3; ++c)
      {
        faces[fill[F(f, c)]++] = static_cast<int>(f);
      }
    }
  }
};

/// Distance at C from accepted corners A and B (distances dA, dB) by a planar wavefront
/// d(X) = dC + g·(X − C), |g| = 1, g in the triangle's plane. Valid only if the front
/// reaches C from inside the triangle (upwind: −g = α e1 + β e2 with α, β >= 0); otherwise
/// the best path runs along an edge.
double TriangleUpdate(const Eigen::Vector3d& A,
  const Eigen::Vector3d& B,
  const Eigen::Vector3d& C,
  double dA,
  double dB)
{
  const Eigen::Vector3d e1 = A - C, e2 = B - C;
  const double edges = std::min(dA + e1.norm(), dB + e2.norm());
  Eigen::Matrix2d G;
  G << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
  const double det = G.determinant();
  if (!(det > 1e-12 * G(0, 0) * G(1, 1)))
  {
    return edges; // degenerate triangle
  }
  const Eigen::Matrix2d Q = G.inverse();
  const Eigen::Vector2d d(dA, dB), one(1.0, 1.0);
  const double a = one.dot(Q * one), b = one.dot(Q * d), c = d.dot(Q * d) - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0.0)
  {
    return edges;
  }
  const double dC = (b + std::sqrt(disc)) / a;
  const Eigen::Vector2d coefficients = Q * (d - dC * one); // = −(α, β)
  if (coefficients[0] > 0.0 || coefficients[1] > 0.0 || dC < std::max(dA, dB))
  {
    return edges;
  }
  return std::min(dC, edges);
}

/// Local frame of the triangle (A, B, C) for the updates from edge AB: x along AB, y in
/// the plane towards C. False for a degenerate triangle.
struct EdgeFrame
{
  Eigen::Vector3d A, x, y;
  double L = 0, cx = 0, cy = 0; // |AB| and C's coordinates

  bool Set(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
  {
    this->A = a;
    const Eigen::Vector3d ab = b - a, ac = c - a;
    this->L = ab.norm();
    if (!(this->L > 0.0))
    {
      return false;
    }
    this->x = ab / this->L;
    this->cx = ac.dot(this->x);
    const Eigen::Vector3d perpendicular = ac - this->cx * this->x;
    this->cy = perpendicular.norm();
    if (!(this->cy > 1e-12 * this->L))
    {
      return false;
    }
    this->y = perpendicular / this->cy;
    return true;
  }

  /// |C − S| for a source S = (sx, sy) (sy <= 0: beyond AB) if the straight line S -> C
  /// crosses the segment AB (so it runs inside the unfolded triangles), else NaN.
  double Through(double sx, double sy) const
  {
    if (sy > 1e-9 * this->L)
    {
      return std::numeric_limits<double>::quiet_NaN();
    }
    const double crossing = sx + (this->cx - sx) * (-sy) / (this->cy - sy);
    if (crossing < -1e-9 * this->L || crossing > this->L * (1.0 + 1e-9))
    {
      return std::numeric_limits<double>::quiet_NaN();
    }
    return std::hypot(this->cx - sx, this->cy - sy);
  }

  Eigen::Vector3d Point(double sx, double sy) const { return this->A + sx * this->x + sy * this->y; }
};

/// A source point seen from a point: its index, the unfolded straight-line distance, and the
/// unit direction towards it in the plane (unit normal) of the triangle it was found through.
struct PointSource
{
  int origin = -1;
  double distance = 0.0;
  Eigen::Vector3d direction, plane;
};
constexpr int NumPointSources = 3;

/// Keeps the NumPointSources nearest distinct origins, sorted by distance.
void Insert(std::array<PointSource, NumPointSources>& list, const PointSource& s)
{
  int at = 0;
  for (; at < NumPointSources && list[at].origin >= 0; ++at)
  {
    if (list[at].origin == s.origin)
    {
      if (s.distance >= list[at].distance)
      {
        return;
      }
      for (int j = at; j + 1 < NumPointSources; ++j) // drop the old entry
      {
        list[j] = list[j + 1];
      }
      list[NumPointSources - 1].origin = -1;
      break;
    }
  }
  int pos = 0;
  while (pos < NumPointSources && list[pos].origin >= 0 && list[pos].distance <= s.distance)
  {
    ++pos;
  }
  if (pos == NumPointSources)
  {
    return;
  }
  for (int j = NumPointSources - 1; j > pos; --j)
  {
    list[j] = list[j - 1];
  }
  list[pos] = s;
}

/// u (a tangent vector of a triangle with unit normal from) rotated into the plane with
/// unit normal to by the smallest rotation; for two triangles that share an edge that is
/// the rotation about the edge, i.e. the exact unfolding.
Eigen::Vector3d Transport(const Eigen::Vector3d& u, Eigen::Vector3d from, const Eigen::Vector3d& to)
{
  if (from.dot(to) < 0.0)
  {
    from = -from; // a plane's normal has either sign (the faces need not be oriented alike)
  }
  const Eigen::Vector3d k = from.cross(to);
  const double s = k.norm(), c = from.dot(to);
  if (s < 1e-12)
  {
    return u;
  }
  const Eigen::Vector3d axis = k / s;
  return u * c + axis.cross(u) * s + axis * axis.dot(u) * (1.0 - c);
}
} // namespace

namespace
{
/// The index of face f's point other than a and b, or -1 if it repeats one of them.
int third_point(const Faces& F, int f, int a, int b)
{
  int w = -1;
  for (int j = 0; j < 3; ++j)
  {
    if (F(f, j) != a && F(f, j) != b)
    {
      w = F(f, j);
    }
  }
  return w;
}

/// One fast-marching sweep: points accepted in order of distance, each acceptance relaxing the
/// other points of its faces. sourceEdges holds the edges (a < b, as a * #V + b) along which
/// the source is a line (the edges of source faces); other pairs of source points are two
/// point sources.
class FastMarch
{
public:
  /// D: #V, all infinite; the sweep writes the distances into it.
  FastMarch(const Points& V, const Faces& F, const std::unordered_set<long long>& sourceEdges, Eigen::VectorXd& D)
    : V(V)
    , F(F)
    , SourceEdges(sourceEdges)
    , D(D)
    , Incident(F, V.rows())
    , Accepted(static_cast<size_t>(V.rows()), 0)
    , Near(static_cast<size_t>(V.rows()))
  {
  }

  /// Sweeps from sources (valid point indices) up to maxDistance; false if progress aborted.
  bool run(const std::vector<int>& sources, double maxDistance, const ProgressFunction& progress);

private:
  /// Lowers target's tentative distance (and queues it) by the paths across face f from v,
  /// which was just accepted.
  void relax(int v, int f, int target);
  /// Lowers best by the paths through the triangle (v, w, target), v and w accepted.
  void through_triangle(int v, int w, int target, double& best);
  /// Lowers best by the straight lines from the point sources of v and w that reach target
  /// across the edge vw in the unfolded triangles (a common source placed from its two
  /// distances, each one's own carried over by unfolding its direction), and keeps them in
  /// target's list. Whether any did.
  bool point_sources_through(int v, int w, int target, const Eigen::Vector3d& normal, double& best);
  /// Whether x's distance is that of its nearest point source (a circular front).
  bool explained(int x) const
  {
    return this->Near[x][0].origin >= 0 && this->Near[x][0].distance <= this->D[x] * (1.0 + 1e-9);
  }

  const Points& V;
  const Faces& F;
  const std::unordered_set<long long>& SourceEdges;
  Eigen::VectorXd& D;
  const PointFaces Incident;
  std::vector<char> Accepted;
  // Point sources: around convex corners of the source the fronts are circular and the planar
  // update is only first order. Every point keeps the nearest few source points reached by a
  // straight line (unfolded), with their distances, so each update can try the corners of
  // both accepted neighbours: a staircase boundary (a patch of faces) has many corners, and
  // the nearest one is often not the nearest of either neighbour.
  std::vector<std::array<PointSource, NumPointSources>> Near;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> Heap; // lazy deletion
  EdgeFrame Frame;
};

bool FastMarch::run(const std::vector<int>& sources, double maxDistance, const ProgressFunction& progress)
{
  const Eigen::Index n = this->V.rows();
  for (int s : sources)
  {
    this->D[s] = 0.0;
    this->Near[s][0] = PointSource{ s, 0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero() };
    this->Heap.emplace(0.0, s);
  }
  const Eigen::Index interval = std::max<Eigen::Index>(1, n / 50);
  Eigen::Index numAccepted = 0;
  while (!this->Heap.empty())
  {
    const auto [dv, v] = this->Heap.top();
    this->Heap.pop();
    if (this->Accepted[v] || dv > this->D[v])
    {
      continue;
    }
    if (dv > maxDistance)
    {
      break;
    }
    this->Accepted[v] = 1;
    if (++numAccepted % interval == 0 && progress && !progress(static_cast<double>(numAccepted) / n))
    {
      return false;
    }
    for (int k = this->Incident.start[v]; k < this->Incident.start[v + 1]; ++k)
    {
      const int f = this->Incident.faces[k];
      for (int c = 0; c < 3; ++c)
      {
        if (!this->Accepted[this->F(f, c)])
        {
          this->relax(v, f, this->F(f, c));
        }
      }
    }
  }
  // Tentative values of points never accepted are upper bounds beyond maxDistance.
  for (Eigen::Index p = 0; p < n; ++p)
  {
    if (!this->Accepted[p])
    {
      this->D[p] = Infinity;
    }
  }
  if (progress)
  {
    progress(1.0);
  }
  return true;
}

void FastMarch::relax(int v, int f, int target)
{
  const Eigen::Vector3d Pv = this->V.row(v).transpose(), Pt = this->V.row(target).transpose();
  double best = this->D[v] + (Pt - Pv).norm();
  if (this->D[v] == 0.0) // a straight edge from a source point
  {
    const Eigen::Vector3d e = (this->V.row(this->F(f, 1)) - this->V.row(this->F(f, 0)))
                                .cross(this->V.row(this->F(f, 2)) - this->V.row(this->F(f, 0)));
    Insert(this->Near[target],
      PointSource{
        v, best, (Pv - Pt).normalized(), e.norm() > 0 ? Eigen::Vector3d(e.normalized()) : Eigen::Vector3d::UnitZ() });
  }
  const int w = third_point(this->F, f, v, target);
  if (w >= 0 && this->Accepted[w])
  {
    this->through_triangle(v, w, target, best);
  }
  if (best < this->D[target])
  {
    this->D[target] = best;
    this->Heap.emplace(best, target);
  }
}

void FastMarch::through_triangle(int v, int w, int target, double& best)
{
  const Eigen::Vector3d Pv = this->V.row(v).transpose(), Pw = this->V.row(w).transpose(),
                        Pt = this->V.row(target).transpose();
  Eigen::Vector3d normal = (Pw - Pv).cross(Pt - Pv);
  if (!(normal.norm() > 0.0 && this->Frame.Set(Pv, Pw, Pt)))
  {
    return;
  }
  normal.normalize();
  // A plane wave through two values is only right if both lie on it: from a source edge (a
  // line), or from fronts of line sources. Where both values come from point sources, or one
  // is a source point off a source edge, the plane cuts the corner between two circles and
  // underestimates: point sources only, then.
  const double dv = this->D[v], dw = this->D[w];
  const bool lineSource =
    dv == 0.0 && dw == 0.0 &&
    this->SourceEdges.count(std::min(v, w) * static_cast<long long>(this->V.rows()) + std::max(v, w)) > 0;
  const double planar = TriangleUpdate(Pv, Pw, Pt, dv, dw);
  const bool seed = dv == 0.0 || dw == 0.0;
  const bool planarFront = lineSource || (!seed && !(this->explained(v) && this->explained(w)));
  const bool found = this->point_sources_through(v, w, target, normal, best);
  if (planarFront || !found)
  {
    best = std::min(best, planar);
  }
}

bool FastMarch::point_sources_through(int v, int w, int target, const Eigen::Vector3d& normal, double& best)
{
  const EdgeFrame& frame = this->Frame;
  const Eigen::Vector3d Pt = this->V.row(target).transpose();
  bool found = false;
  const auto consider = [&](double sx, double sy, int o)
  {
    const double d = frame.Through(sx, sy);
    if (d == d) // not NaN
    {
      found = true;
      best = std::min(best, d);
      Insert(this->Near[target], PointSource{ o, d, (frame.Point(sx, sy) - Pt).normalized(), normal });
    }
  };
  for (const PointSource& a : this->Near[v])
  {
    if (a.origin < 0)
    {
      break;
    }
    for (const PointSource& b : this->Near[w])
    {
      if (b.origin == a.origin) // a common source, placed by unfolding
      {
        const double sx = (a.distance * a.distance - b.distance * b.distance + frame.L * frame.L) / (2.0 * frame.L);
        const double h2 = a.distance * a.distance - sx * sx;
        if (h2 > -1e-12 * frame.L * frame.L)
        {
          consider(sx, -std::sqrt(std::max(h2, 0.0)), a.origin);
        }
      }
    }
  }
  for (const int x : { v, w })
  {
    for (const PointSource& a : this->Near[x])
    {
      if (a.origin < 0)
      {
        break;
      }
      const Eigen::Vector3d S = this->V.row(x).transpose() + a.distance * Transport(a.direction, a.plane, normal);
      consider((S - frame.A).dot(frame.x), (S - frame.A).dot(frame.y), a.origin);
    }
  }
  return found;
}

Report Sweep(const Points& V,
  const Faces& F,
  const std::vector<int>& sources,
  const std::unordered_set<long long>& sourceEdges,
  double maxDistance,
  Eigen::VectorXd& D,
  const ProgressFunction& progress)
{
  Report report;
  const Eigen::Index n = V.rows();
  D = Eigen::VectorXd::Constant(n, Infinity);
  for (int s : sources)
  {
    if (s < 0 || s >= n)
    {
      return report.fail(
        "source point " + std::to_string(s) + " is not a point of the mesh (it has " + std::to_string(n) + " points)");
    }
  }
  FastMarch march(V, F, sourceEdges, D);
  if (!march.run(sources, maxDistance, progress))
  {
    report.aborted = true;
    return report.fail("aborted");
  }
  return report;
}
} // namespace

Report surface_distance(const Points& V,
  const Faces& F,
  const std::vector<int>& sources,
  double maxDistance,
  Eigen::VectorXd& D,
  const ProgressFunction& progress)
{
  return Sweep(V, F, sources, {}, maxDistance, D, progress);
}

Report surface_distance_from_faces(const Points& V,
  const Faces& F,
  const std::vector<char>& sourceFaces,
  double maxDistance,
  Eigen::VectorXd& D,
  const ProgressFunction& progress)
{
  if (sourceFaces.size() != static_cast<size_t>(F.rows()))
  {
    Report report;
    return report.fail("the source face flags have " + std::to_string(sourceFaces.size()) + " entries for " +
                       std::to_string(F.rows()) + " faces");
  }
  std::unordered_set<long long> edges;
  const long long n = V.rows();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    if (sourceFaces[static_cast<size_t>(f)])
    {
      for (int c = 0; c < 3; ++c)
      {
        const int a = F(f, c), b = F(f, (c + 1) % 3);
        edges.insert(std::min(a, b) * n + std::max(a, b));
      }
    }
  }
  return Sweep(V, F, points_of_faces(F, sourceFaces), edges, maxDistance, D, progress);
}

Eigen::VectorXd edge_distance(const Points& V, const Faces& F, const std::vector<int>& sources)
{
  const Eigen::Index n = V.rows();
  const PointFaces incident(F, n);
  Eigen::VectorXd D = Eigen::VectorXd::Constant(n, Infinity);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  for (int s : sources)
  {
    D[s] = 0.0;
    heap.emplace(0.0, s);
  }
  while (!heap.empty())
  {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv > D[v])
    {
      continue;
    }
    for (int k = incident.start[v]; k < incident.start[v + 1]; ++k)
    {
      for (int c = 0; c < 3; ++c)
      {
        const int t = F(incident.faces[k], c);
        const double candidate = dv + (V.row(t) - V.row(v)).norm();
        if (candidate < D[t])
        {
          D[t] = candidate;
          heap.emplace(candidate, t);
        }
      }
    }
  }
  return D;
}

std::vector<int> points_of_faces(const Faces& F, const std::vector<char>& faceFlags)
{
  std::vector<int> points;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    if (faceFlags[static_cast<size_t>(f)])
    {
      points.insert(points.end(), { F(f, 0), F(f, 1), F(f, 2) });
    }
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

Eigen::VectorXd face_distance(const Faces& F, const Eigen::VectorXd& D)
{
  Eigen::VectorXd out(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    out[f] = (D[F(f, 0)] + D[F(f, 1)] + D[F(f, 2)]) / 3.0;
  }
  return out;
}
} // namespace mdcore
