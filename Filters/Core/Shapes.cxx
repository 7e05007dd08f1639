#include "Shapes.h"

#include <cmath>
#include <map>
#include <tuple>

namespace mdcore
{
namespace
{
struct Builder
{
  std::vector<Eigen::RowVector3d> points;
  std::vector<Eigen::RowVector3i> faces;
  std::map<std::tuple<int, int, int>, int> lattice;

  int latticePoint(int i, int j, int k, const Eigen::RowVector3d& x)
  {
    auto [it, inserted] = this->lattice.emplace(std::make_tuple(i, j, k), static_cast<int>(this->points.size()));
    if (inserted)
    {
      this->points.push_back(x);
    }
    return it->second;
  }
  // Quad a b c d (counter-clockwise seen from outside) as two triangles.
  void quad(int a, int b, int c, int d)
  {
    this->faces.emplace_back(a, b, c);
    this->faces.emplace_back(a, c, d);
  }
  TriangleMesh finish() const
  {
    TriangleMesh mesh;
    mesh.V.resize(static_cast<Eigen::Index>(this->points.size()), 3);
    mesh.F.resize(static_cast<Eigen::Index>(this->faces.size()), 3);
    for (size_t i = 0; i < this->points.size(); ++i)
    {
      mesh.V.row(static_cast<Eigen::Index>(i)) = this->points[i];
    }
    for (size_t i = 0; i < this->faces.size(); ++i)
    {
      mesh.F.row(static_cast<Eigen::Index>(i)) = this->faces[i];
    }
    return mesh;
  }
};
} // namespace

TriangleMesh make_box(double lx, double ly, double lz, int nx, int ny, int nz)
{
  Builder b;
  const int n[3] = { nx, ny, nz };
  const double l[3] = { lx, ly, lz };
  // For each axis d and side s (0 = min, 1 = max) a grid over the two other axes (u, v),
  // ordered so that u x v points along the outward normal.
  for (int d = 0; d < 3; ++d)
  {
    for (int s = 0; s < 2; ++s)
    {
      int u = (d + 1) % 3, v = (d + 2) % 3;
      if (s == 0)
      {
        std::swap(u, v);
      }
      auto id = [&](int iu, int iv)
      {
        int idx[3];
        idx[d] = s * n[d];
        idx[u] = iu;
        idx[v] = iv;
        Eigen::RowVector3d x;
        for (int c = 0; c < 3; ++c)
        {
          x[c] = l[c] * idx[c] / n[c];
        }
        return b.latticePoint(idx[0], idx[1], idx[2], x);
      };
      for (int iu = 0; iu < n[u]; ++iu)
      {
        for (int iv = 0; iv < n[v]; ++iv)
        {
          b.quad(id(iu, iv), id(iu + 1, iv), id(iu + 1, iv + 1), id(iu, iv + 1));
        }
      }
    }
  }
  return b.finish();
}

TriangleMesh make_tube(double length, const Eigen::VectorXd& radius, int nAround, int nAlong, bool capped)
{
  Builder b;
  for (int i = 0; i <= nAlong; ++i)
  {
    for (int j = 0; j < nAround; ++j)
    {
      const double t = 2.0 * M_PI * j / nAround;
      b.points.emplace_back(length * i / nAlong, radius[i] * std::cos(t), radius[i] * std::sin(t));
    }
  }
  const auto ring = [&](int i, int j) { return i * nAround + (j % nAround); };
  for (int i = 0; i < nAlong; ++i)
  {
    for (int j = 0; j < nAround; ++j)
    {
      b.quad(ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j));
    }
  }
  if (capped)
  {
    const int start = static_cast<int>(b.points.size());
    b.points.emplace_back(0.0, 0.0, 0.0);
    b.points.emplace_back(length, 0.0, 0.0);
    for (int j = 0; j < nAround; ++j)
    {
      b.faces.emplace_back(start, ring(0, j + 1), ring(0, j));
      b.faces.emplace_back(start + 1, ring(nAlong, j), ring(nAlong, j + 1));
    }
  }
  return b.finish();
}

TriangleMesh make_torus(double R, double r, int nu, int nv)
{
  Builder b;
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      const double u = 2.0 * M_PI * i / nu, v = 2.0 * M_PI * j / nv;
      b.points.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  }
  const auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      b.quad(id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return b.finish();
}

TriangleMesh make_grid(double lx, double ly, int nx, int ny)
{
  Builder b;
  for (int j = 0; j <= ny; ++j)
  {
    for (int i = 0; i <= nx; ++i)
    {
      b.points.emplace_back(lx * i / nx, ly * j / ny, 0.0);
    }
  }
  const auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      b.quad(id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return b.finish();
}
} // namespace mdcore
