#include "Attachment.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace mdcore
{
namespace
{
// Closest point of the segment (a, b) to x, as the parameter t of a + t (b - a).
double segment_parameter(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  return length2 > 0.0 ? std::clamp((x - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
}

// The face normal scaled to length sqrt(|e1 x e2|), a length like the edges; zero for a
// face of zero area.
Eigen::Vector3d scaled_normal(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2)
{
  const Eigen::Vector3d n = e1.cross(e2);
  const double norm = n.norm();
  return norm > 0.0 ? Eigen::Vector3d(n / std::sqrt(norm)) : Eigen::Vector3d::Zero();
}
} // namespace

std::vector<char> positive_area_faces(const Points& rest, const Faces& faces)
{
  const Eigen::Index m = faces.rows();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (Eigen::Index f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      lo = lo.cwiseMin(rest.row(faces(f, c)).transpose());
      hi = hi.cwiseMax(rest.row(faces(f, c)).transpose());
    }
  }
  const double diagonal2 = (hi - lo).squaredNorm();
  std::vector<char> positive(static_cast<size_t>(m), 0);
  for (Eigen::Index f = 0; f < m; ++f)
  {
    const Eigen::Vector3d a = rest.row(faces(f, 0)), b = rest.row(faces(f, 1)), c = rest.row(faces(f, 2));
    positive[f] = 0.5 * (b - a).cross(c - a).norm() > 1e-14 * diagonal2 ? 1 : 0;
  }
  return positive;
}

Eigen::Vector3d closest_point_barycentric(const Eigen::Vector3d& x,
  const Eigen::Vector3d& a,
  const Eigen::Vector3d& b,
  const Eigen::Vector3d& c)
{
  // Ericson, Real-Time Collision Detection 5.1.5: the Voronoi regions of the vertices, then
  // of the edges, else the interior.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = x - a;
  if (ab.cross(ac).squaredNorm() == 0.0)
  {
    // No interior: the closest point of the longest edge.
    const Eigen::Vector3d corner[3] = { a, b, c };
    int longest = 0;
    double length2 = -1.0;
    for (int e = 0; e < 3; ++e)
    {
      const double l = (corner[(e + 1) % 3] - corner[e]).squaredNorm();
      if (l > length2)
      {
        length2 = l;
        longest = e;
      }
    }
    const double t = segment_parameter(x, corner[longest], corner[(longest + 1) % 3]);
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    w[longest] = 1.0 - t;
    w[(longest + 1) % 3] = t;
    return w;
  }
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    return { 1.0, 0.0, 0.0 };
  }
  const Eigen::Vector3d bp = x - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    return { 0.0, 1.0, 0.0 };
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    const double v = d1 / (d1 - d3);
    return { 1.0 - v, v, 0.0 };
  }
  const Eigen::Vector3d cp = x - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    return { 0.0, 0.0, 1.0 };
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    const double w = d2 / (d2 - d6);
    return { 1.0 - w, 0.0, w };
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return { 0.0, 1.0 - w, w };
  }
  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator, w = vc * denominator;
  return { 1.0 - v - w, v, w };
}

Eigen::Matrix3d face_similarity(const Eigen::Matrix3d& rest, const Eigen::Matrix3d& deformed)
{
  // Columns of each matrix: the points a, b, c.
  const auto frame = [](const Eigen::Matrix3d& t)
  {
    Eigen::Matrix3d F;
    F.col(0) = t.col(1) - t.col(0);
    F.col(1) = t.col(2) - t.col(0);
    F.col(2) = scaled_normal(F.col(0), F.col(1));
    return F;
  };
  const Eigen::Matrix3d D = frame(deformed) * frame(rest).inverse();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(D, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0)
  {
    U.col(2) = -U.col(2); // the nearest rotation, not a reflection
  }
  const Eigen::Vector3d sigma = svd.singularValues();
  return std::cbrt(sigma[0] * sigma[1] * sigma[2]) * (U * V.transpose());
}

std::vector<Attachment> attach_to_nearest_faces(const Points& rest,
  const Faces& faces,
  const std::vector<char>& usable,
  const std::vector<char>& walkable,
  const std::vector<int>& points,
  std::vector<int>& unplaced)
{
  const int n = static_cast<int>(rest.rows());
  const int m = static_cast<int>(faces.rows());
  // The walkable faces of each point (CSR).
  std::vector<int> start(n + 1, 0), faceOf;
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; walkable[f] && c < 3; ++c)
    {
      ++start[faces(f, c) + 1];
    }
  }
  for (int p = 0; p < n; ++p)
  {
    start[p + 1] += start[p];
  }
  faceOf.resize(start[n]);
  {
    std::vector<int> next(start.begin(), start.end() - 1);
    for (int f = 0; f < m; ++f)
    {
      for (int c = 0; walkable[f] && c < 3; ++c)
      {
        faceOf[next[faces(f, c)]++] = f;
      }
    }
  }
  // Breadth-first from the points of usable faces (level 0) out to the points to carry.
  std::vector<char> wanted(n, 0);
  for (const int p : points)
  {
    wanted[p] = 1;
  }
  // settled: on a usable face (level 0) or given a face on an earlier level.
  std::vector<int> faceOfPoint(n, -1), frontier;
  std::vector<double> distance(n, INFINITY);
  std::vector<char> settled(n, 0);
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; usable[f] && c < 3; ++c)
    {
      if (!settled[faces(f, c)])
      {
        settled[faces(f, c)] = 1;
        frontier.push_back(faces(f, c));
      }
    }
  }
  const auto corner = [&](int f, int c) -> Eigen::Vector3d { return rest.row(faces(f, c)).transpose(); };
  std::vector<int> reached;
  const auto offer = [&](int p, int f)
  {
    const Eigen::Vector3d x = rest.row(p).transpose();
    const Eigen::Vector3d w = closest_point_barycentric(x, corner(f, 0), corner(f, 1), corner(f, 2));
    const double d = (x - (w[0] * corner(f, 0) + w[1] * corner(f, 1) + w[2] * corner(f, 2))).squaredNorm();
    if (faceOfPoint[p] < 0)
    {
      reached.push_back(p);
    }
    if (d < distance[p] || (d == distance[p] && f < faceOfPoint[p]))
    {
      distance[p] = d;
      faceOfPoint[p] = f;
    }
  };
  for (bool firstLevel = true; !frontier.empty(); firstLevel = false)
  {
    reached.clear();
    for (const int p : frontier)
    {
      for (int i = start[p]; i < start[p + 1]; ++i)
      {
        for (int c = 0; c < 3; ++c)
        {
          const int v = faces(faceOf[i], c);
          if (!wanted[v] || settled[v])
          {
            continue;
          }
          if (!firstLevel)
          {
            offer(v, faceOfPoint[p]);
            continue;
          }
          for (int j = start[p]; j < start[p + 1]; ++j)
          {
            if (usable[faceOf[j]])
            {
              offer(v, faceOf[j]);
            }
          }
        }
      }
    }
    for (const int v : reached)
    {
      settled[v] = 1;
    }
    frontier = reached;
  }
  std::vector<Attachment> attachments;
  unplaced.clear();
  for (const int p : points)
  {
    const int f = faceOfPoint[p];
    if (f < 0)
    {
      unplaced.push_back(p);
      continue;
    }
    Attachment a;
    a.face = f;
    a.barycentric = closest_point_barycentric(rest.row(p).transpose(),
      rest.row(faces(f, 0)).transpose(),
      rest.row(faces(f, 1)).transpose(),
      rest.row(faces(f, 2)).transpose());
    a.points.push_back(p);
    attachments.push_back(std::move(a));
  }
  return attachments;
}

void carry_points(const Points& rest, const Faces& faces, const std::vector<Attachment>& attachments, Points& positions)
{
  for (const Attachment& a : attachments)
  {
    Eigen::Matrix3d restFace, deformedFace;
    for (int c = 0; c < 3; ++c)
    {
      restFace.col(c) = rest.row(faces(a.face, c)).transpose();
      deformedFace.col(c) = positions.row(faces(a.face, c)).transpose();
    }
    const Eigen::Matrix3d sR = face_similarity(restFace, deformedFace);
    const Eigen::Vector3d q = restFace * a.barycentric, qDeformed = deformedFace * a.barycentric;
    for (const int p : a.points)
    {
      positions.row(p) = (qDeformed + sR * (rest.row(p).transpose() - q)).transpose();
    }
  }
}
} // namespace mdcore
