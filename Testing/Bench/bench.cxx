// Benchmark of the VTK-free core: preparation (blend weights + both factorizations), interactive
// update (deform() with changed transforms only), the bare fused 3-column back-substitution on
// the same factor, Eigen's own SimplicialLDLT 3-column solve of the same matrix, and peak memory.
// Every (mesh, backend) case runs in a fresh child process so that VmHWM is that case's own.
// Each torus also runs as a triangle soup (3 points per face) that the filters' own welding
// code (vtkMaterialDeformAdapter.h) merges back into the torus before the same problem: the
// cost of MergePoints beside the indexed row, and a check that the weld reproduces the torus.
//
//   bench [--max-faces N] [--backend builtin|ldlt|cholmod|both] [--updates N] [--cat PATH] [--threads 1,2]
//
// --threads LIST: instead of the tables, each indexed row once per thread count (the child's
// MDCORE_NUM_THREADS), side by side, with the speedup of the last count over the first.

#include "IdenticalPoints.h"
#include "MaterialDeformer.h"
#include "ObjReader.h"
#include "Shapes.h"
#include "vtkMaterialDeformAdapter.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkMergePoints.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace
{
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? NAN : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

/// VmHWM (peak resident set) of this process in MiB, or -1.
double peak_rss_mb()
{
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
  {
    if (line.rfind("VmHWM:", 0) == 0)
    {
      return std::atof(line.c_str() + 6) / 1024.0; // kB
    }
  }
  return -1.0;
}

/// The `count` faces whose centroids are nearest to face `seed`'s centroid get anchor id `a`.
void grow_patch(const Eigen::MatrixX3d& centroid, int seed, int count, int a, Eigen::VectorXi& anchorOfFace)
{
  std::vector<std::pair<double, int>> d;
  d.reserve(static_cast<size_t>(centroid.rows()));
  for (int f = 0; f < centroid.rows(); ++f)
  {
    if (anchorOfFace[f] < 0)
    {
      d.emplace_back((centroid.row(f) - centroid.row(seed)).squaredNorm(), f);
    }
  }
  count = std::min<int>(count, static_cast<int>(d.size()));
  std::nth_element(d.begin(), d.begin() + (count - 1), d.end());
  for (int i = 0; i < count; ++i)
  {
    anchorOfFace[d[i].second] = a;
  }
}

struct Row
{
  std::map<std::string, std::string> kv;
  std::string get(const std::string& key, const std::string& fallback = "-") const
  {
    auto it = kv.find(key);
    return it == kv.end() ? fallback : it->second;
  }
};

const char* backend_name(mdcore::SparseSPDSolver::Backend b)
{
  return b == mdcore::SparseSPDSolver::Backend::Cholmod ? "cholmod" : "builtin";
}

/// The torus of "torus:NV" (and "torus-soup:NV"): square quads, 2 pi R / nu = 2 pi r / nv.
mdcore::TriangleMesh bench_torus(int nv)
{
  return mdcore::make_torus(3.0, 1.0, 3 * nv, nv);
}

/// The mesh of an indexed spec: "torus:NV" or "obj:PATH".
bool read_bench_mesh(const std::string& spec, mdcore::TriangleMesh& mesh)
{
  if (spec.rfind("torus:", 0) == 0)
  {
    mesh = bench_torus(std::atoi(spec.c_str() + 6));
    return true;
  }
  if (spec.rfind("obj:", 0) == 0)
  {
    std::string why;
    if (!benchio::read_obj(spec.substr(4), mesh, why))
    {
      std::cout << "error=" << why << "\n";
      return false;
    }
    return true;
  }
  std::cout << "error=unknown mesh spec " << spec << "\n";
  return false;
}

/// The benchmark problem on a mesh: unit stiffness, two small opposite patches (around the
/// faces of smallest and largest centroid x), anchor 0 pinned, anchor 1 rotated. dualMs: time
/// of the dual graph.
void bench_problem_from_mesh(mdcore::TriangleMesh mesh, mdcore::DeformProblem& problem, double& dualMs)
{
  const int m = static_cast<int>(mesh.F.rows());
  Eigen::MatrixX3d centroid(m, 3);
  for (int f = 0; f < m; ++f)
  {
    centroid.row(f) = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0;
  }
  int lo = 0, hi = 0;
  for (int f = 0; f < m; ++f)
  {
    lo = centroid(f, 0) < centroid(lo, 0) ? f : lo;
    hi = centroid(f, 0) > centroid(hi, 0) ? f : hi;
  }
  const int patch = std::max(6, m / 200);
  problem = {};
  problem.anchorOfFace = Eigen::VectorXi::Constant(m, -1);
  grow_patch(centroid, lo, patch, 0, problem.anchorOfFace);
  grow_patch(centroid, hi, patch, 1, problem.anchorOfFace);
  problem.numAnchors = 2;
  problem.pinned = { 1, 0 }; // anchor 0 pinned, anchor 1 rotated
  auto t = Clock::now();
  problem.duals = mdcore::dual_edges(mesh.F, static_cast<int>(mesh.V.rows()));
  dualMs = ms_since(t);
  problem.rest = std::move(mesh.V);
  problem.faces = std::move(mesh.F);
  problem.shear = Eigen::VectorXd::Ones(m);
  problem.bending = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(problem.duals.size()));
}

/// The benchmark problem for an indexed mesh spec ("torus:NV" or "obj:PATH").
bool make_bench_problem(const std::string& spec, mdcore::DeformProblem& problem, double& dualMs)
{
  mdcore::TriangleMesh mesh;
  if (!read_bench_mesh(spec, mesh))
  {
    return false;
  }
  bench_problem_from_mesh(std::move(mesh), problem, dualMs);
  return true;
}

constexpr double MergeTolerance = 1e-6; // vtkMaterialDeform's default (x bounding-box diagonal)

/// The three steps of weld_input, timed.
struct WeldTimes
{
  double triangulateMs = 0.0, weldMs = 0.0, positionsMs = 0.0;
};

/// What the filter does with its input before building the problem: triangulates it, welds
/// its points (MergePoints on, the default MergeTolerance) and takes the vertices' rest
/// positions.
mdcore::Points weld_input(vtkPolyData* input, vtkMaterialDeformDetail::Triangulation& tris, WeldTimes& times)
{
  auto t = Clock::now();
  tris = vtkMaterialDeformDetail::Triangulate(input);
  times.triangulateMs = ms_since(t);
  t = Clock::now();
  vtkMaterialDeformDetail::WeldPoints(input, true, MergeTolerance, tris);
  times.weldMs = ms_since(t);
  t = Clock::now();
  mdcore::Points rest = vtkMaterialDeformDetail::VertexPositions(input->GetPoints(), tris.weld);
  times.positionsMs = ms_since(t);
  return rest;
}

/// A mesh as a triangle soup: 3 fresh points per face (point 3 f + c is corner c of face f),
/// so every face is its own component; double points, triangle polys.
vtkSmartPointer<vtkPolyData> make_soup(const mdcore::TriangleMesh& mesh)
{
  const vtkIdType m = static_cast<vtkIdType>(mesh.F.rows());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(3 * m);
  double* xyz = vtkDoubleArray::SafeDownCast(points->GetData())->GetPointer(0);
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(m + 1);
  connectivity->SetNumberOfValues(3 * m);
  for (vtkIdType f = 0; f < m; ++f)
  {
    offsets->SetValue(f, 3 * f);
    for (int c = 0; c < 3; ++c)
    {
      const vtkIdType p = 3 * f + c;
      for (int d = 0; d < 3; ++d)
      {
        xyz[3 * p + d] = mesh.V(mesh.F(f, c), d);
      }
      connectivity->SetValue(p, p);
    }
  }
  offsets->SetValue(m, 3 * m);
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  auto soup = vtkSmartPointer<vtkPolyData>::New();
  soup->SetPoints(points);
  soup->SetPolys(polys);
  return soup;
}

/// A "torus-soup:NV" case: the soup input (kept alive, as the filter's input is) and how its
/// weld compares with the torus.
struct Soup
{
  vtkSmartPointer<vtkPolyData> input;
  std::vector<int> torusVertex; ///< the torus vertex of every welded vertex (of its first point)
  int torusVertices = 0;
  long long collapsed = 0;  ///< triangles WeldPoints dropped
  long long mismatches = 0; ///< soup points not welded into exactly the vertex of their torus vertex
  double mergeMs = 0.0;     ///< Triangulate + WeldPoints + VertexPositions, cold
  WeldTimes times;          ///< the same, step by step
};

/// The benchmark problem of "torus-soup:NV": the torus of "torus:NV" exploded into a soup and
/// welded back as the filter welds its input (timed), then the same anchors and stiffness.
bool make_soup_problem(const std::string& spec, Soup& soup, mdcore::DeformProblem& problem, double& dualMs)
{
  std::vector<int> torusOfPoint; // the torus vertex of every soup point
  {
    const mdcore::TriangleMesh torus = bench_torus(std::atoi(spec.c_str() + 11));
    soup.input = make_soup(torus);
    soup.torusVertices = static_cast<int>(torus.V.rows());
    torusOfPoint.assign(torus.F.data(), torus.F.data() + torus.F.size()); // row-major: point 3 f + c
  }
  vtkMaterialDeformDetail::Triangulation tris;
  const auto t = Clock::now();
  mdcore::Points rest = weld_input(soup.input, tris, soup.times);
  soup.mergeMs = ms_since(t);
  const vtkMaterialDeformDetail::Welding& weld = tris.weld;
  soup.collapsed = tris.numCollapsed;
  soup.torusVertex.resize(static_cast<size_t>(weld.NumberOfVertices()));
  for (int v = 0; v < weld.NumberOfVertices(); ++v)
  {
    soup.torusVertex[v] = torusOfPoint[static_cast<size_t>(weld.firstPoint[v])];
  }
  // Right when every vertex holds the points of one torus vertex and all of them.
  std::vector<int> vertexOfTorus(static_cast<size_t>(soup.torusVertices), -1);
  soup.mismatches = 0;
  for (size_t p = 0; p < torusOfPoint.size(); ++p)
  {
    const int tv = torusOfPoint[p], v = weld.vertexOfPoint[p];
    vertexOfTorus[tv] = vertexOfTorus[tv] < 0 ? v : vertexOfTorus[tv];
    soup.mismatches += (soup.torusVertex[v] != tv || vertexOfTorus[tv] != v) ? 1 : 0;
  }
  if (tris.faces.rows() == 0)
  {
    std::cout << "error=the weld left no triangles (" << tris.numCollapsed << " collapsed)\n";
    return false;
  }
  bench_problem_from_mesh(mdcore::TriangleMesh{ std::move(rest), std::move(tris.faces) }, problem, dualMs);
  return true;
}

/// The "identical points" table: the weld's exact pass alone over the soup of "torus-soup:NV",
/// cold in a fresh process, by VTK's vtkMergePoints (one InsertUniquePoint per point, as
/// vtkCleanPolyData does) or by the hashed mdcore::group_identical_points the filters use.
int run_identical_case(const std::string& spec, const std::string& method)
{
  const vtkSmartPointer<vtkPolyData> soup = make_soup(bench_torus(std::atoi(spec.c_str() + 11)));
  vtkPoints* points = soup->GetPoints();
  const vtkIdType n = points->GetNumberOfPoints();
  long long groups = 0;
  const auto t = Clock::now();
  if (method == "identical-vtk")
  {
    double bounds[6];
    points->GetBounds(bounds);
    vtkNew<vtkPoints> distinct;
    distinct->SetDataTypeToDouble();
    vtkNew<vtkMergePoints> locator;
    locator->InitPointInsertion(distinct, bounds, n);
    std::vector<vtkIdType> groupOfPoint(static_cast<size_t>(n));
    for (vtkIdType p = 0; p < n; ++p)
    {
      locator->InsertUniquePoint(points->GetPoint(p), groupOfPoint[p]);
    }
    groups = distinct->GetNumberOfPoints();
  }
  else
  {
    mdcore::LargeVector<int> groupOfPoint;
    std::vector<long long> firstPoint;
    const double* xyz = vtkDoubleArray::SafeDownCast(points->GetData())->GetPointer(0);
    mdcore::group_identical_points(xyz, n, groupOfPoint, firstPoint);
    groups = static_cast<long long>(firstPoint.size());
  }
  std::cout << "ms=" << ms_since(t) << "\npoints=" << n << "\ngroups=" << groups << "\n"; // one key per line
  return 0;
}

/// The deformed positions of an indexed row, for its soup row to compare with: #rows, then
/// the rows (x y z doubles).
bool write_positions(const std::string& path, const mdcore::Points& positions)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const std::int64_t rows = positions.rows();
  out.write(reinterpret_cast<const char*>(&rows), sizeof rows);
  out.write(
    reinterpret_cast<const char*>(positions.data()), static_cast<std::streamsize>(positions.size() * sizeof(double)));
  return static_cast<bool>(out);
}

/// max |soup - indexed| / max |indexed| over the deformed positions, the soup's vertices
/// matched to the torus's through their first points; NaN without the indexed row's file.
double compare_positions(const std::string& path, const mdcore::Points& soup, const std::vector<int>& torusVertex)
{
  std::ifstream in(path, std::ios::binary);
  std::int64_t rows = 0;
  if (!in.read(reinterpret_cast<char*>(&rows), sizeof rows) || rows <= 0)
  {
    return NAN;
  }
  mdcore::Points indexed(rows, 3);
  if (!in.read(reinterpret_cast<char*>(indexed.data()), static_cast<std::streamsize>(indexed.size() * sizeof(double))))
  {
    return NAN;
  }
  double diff = 0.0;
  for (Eigen::Index v = 0; v < soup.rows(); ++v)
  {
    const int tv = torusVertex[static_cast<size_t>(v)];
    if (tv < 0 || tv >= rows)
    {
      return NAN;
    }
    diff = std::max(diff, (soup.row(v) - indexed.row(tv)).cwiseAbs().maxCoeff());
  }
  return diff / indexed.cwiseAbs().maxCoeff();
}

/// One case, in the child process: prints "key=value" lines on stdout. positions (if not
/// empty): an indexed row writes its deformed positions there, a soup row compares with them.
int run_case(const std::string& spec, const std::string& backend, int updates, const std::string& positions)
{
  using mdcore::SparseSPDSolver;
  const SparseSPDSolver::Backend kind =
    backend == "cholmod" ? SparseSPDSolver::Backend::Cholmod : SparseSPDSolver::Backend::Builtin;
  if (!SparseSPDSolver::set_default_backend(kind))
  {
    std::cout << "error=backend " << backend << " not in this build\n";
    return 1;
  }
  mdcore::DeformProblem problem;
  double dualMs = 0.0;
  const bool isSoup = spec.rfind("torus-soup:", 0) == 0;
  Soup soup;
  if (!(isSoup ? make_soup_problem(spec, soup, problem, dualMs) : make_bench_problem(spec, problem, dualMs)))
  {
    return 1;
  }
  const int m = static_cast<int>(problem.faces.rows());
  const Eigen::Index vertices = problem.rest.rows();
  auto t = Clock::now();

  // Preparation: blend weights and both factorizations (both analyses side by side, then the
  // numeric work on all threads, when the machine has more than one core); a soup's includes
  // its weld, as the filter's preparation does.
  mdcore::MaterialDeformer deformer;
  t = Clock::now();
  const mdcore::Report report = deformer.prepare(std::move(problem));
  const double prepareMs = ms_since(t) + (isSoup ? soup.mergeMs : 0.0);
  if (!report.ok)
  {
    std::cout << "error=prepare: " << report.error << "\n";
    return 1;
  }

  // Updates: only the rotated anchor's angle changes between calls.
  std::vector<mdcore::AnchorTransform> transforms(2);
  transforms[1].axis = Eigen::Vector3d(0.0, 1.0, 1.0);
  mdcore::Points out;
  std::vector<double> updateMs;
  for (int i = 0; i <= updates; ++i)
  {
    transforms[1].angleDegrees = 20.0 + 3.0 * i;
    t = Clock::now();
    const mdcore::Report r = deformer.deform(transforms, out);
    const double dt = ms_since(t);
    if (!r.ok || !out.allFinite())
    {
      std::cout << "error=deform: " << (r.ok ? "non-finite result" : r.error) << "\n";
      return 1;
    }
    if (i > 0) // the first call is a warm-up
    {
      updateMs.push_back(dt);
    }
  }

  // Bare fused 3-column back-substitution on the deformer's own factor.
  const SparseSPDSolver& solver = deformer.positionSolver();
  const Eigen::Index n = solver.size();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  mdcore::Points rhs(n, 3);
  for (Eigen::Index i = 0; i < rhs.size(); ++i)
  {
    rhs.data()[i] = uniform(rng);
  }
  mdcore::Points x;
  std::vector<double> bareMs;
  for (int i = 0; i <= updates; ++i)
  {
    x = rhs;
    t = Clock::now();
    solver.solve3(x);
    const double dt = ms_since(t);
    if (i > 0)
    {
      bareMs.push_back(dt);
    }
  }
  const double peak = peak_rss_mb(); // everything the deformer needs, before the comparison

  // Re-preparation in the now warm process (as when the anchor selection changes in a
  // session): the median of two more prepare() calls on the same deformer (a soup's after
  // welding its input again, as the filter does).
  std::vector<double> reprepareMs;
  for (int i = 0; i < 2; ++i)
  {
    double weldMs = 0.0;
    if (isSoup)
    {
      vtkMaterialDeformDetail::Triangulation tris;
      WeldTimes times;
      t = Clock::now();
      weld_input(soup.input, tris, times);
      weldMs = ms_since(t);
    }
    mdcore::DeformProblem again = deformer.problem();
    t = Clock::now();
    const mdcore::Report r = deformer.prepare(std::move(again));
    reprepareMs.push_back(weldMs + ms_since(t));
    if (!r.ok)
    {
      std::cout << "error=re-prepare: " << r.error << "\n";
      return 1;
    }
  }

  // Eigen's own SimplicialLDLT on the same matrix, 3 columns (column-major) per solve.
  double eigenMs = NAN, eigenFactorMs = NAN, relDiff = NAN;
  {
    const mdcore::SparseMatrix A = deformer.positionMatrix();
    t = Clock::now();
    Eigen::SimplicialLDLT<mdcore::SparseMatrix, Eigen::Lower> ldlt(A);
    eigenFactorMs = ms_since(t);
    if (ldlt.info() == Eigen::Success)
    {
      const Eigen::MatrixX3d b = rhs;
      Eigen::MatrixX3d y(n, 3);
      std::vector<double> ms;
      for (int i = 0; i <= updates; ++i)
      {
        t = Clock::now();
        y = ldlt.solve(b);
        const double dt = ms_since(t);
        if (i > 0)
        {
          ms.push_back(dt);
        }
      }
      eigenMs = median(ms);
      relDiff = (y - Eigen::MatrixX3d(x)).cwiseAbs().maxCoeff() / y.cwiseAbs().maxCoeff();
    }
  }

  // The soup row's deformed positions against its indexed row's (after the same updates).
  double positionDiff = NAN;
  if (!positions.empty() && isSoup)
  {
    positionDiff = compare_positions(positions, out, soup.torusVertex);
  }
  else if (!positions.empty() && !write_positions(positions, out))
  {
    std::cout << "error=cannot write " << positions << "\n";
    return 1;
  }

  const mdcore::DeformerStatistics& stats = deformer.statistics();
  int anchorFaces = 0;
  for (int f = 0; f < m; ++f)
  {
    anchorFaces += deformer.problem().anchorOfFace[f] >= 0 ? 1 : 0;
  }
  if (isSoup)
  {
    std::cout << "merge_ms=" << soup.mergeMs << "\n"
              << "triangulate_ms=" << soup.times.triangulateMs << "\n"
              << "weld_ms=" << soup.times.weldMs << "\n"
              << "positions_ms=" << soup.times.positionsMs << "\n"
              << "soup_points=" << soup.input->GetNumberOfPoints() << "\n"
              << "torus_vertices=" << soup.torusVertices << "\n"
              << "collapsed=" << soup.collapsed << "\n"
              << "weld_mismatches=" << soup.mismatches << "\n"
              << "position_diff=" << positionDiff << "\n";
  }
  std::cout << "faces=" << m << "\n"
            << "vertices=" << vertices << "\n"
            << "anchors=2x" << anchorFaces / 2 << "\n"
            << "unknowns=" << n << "\n"
            << "dual_ms=" << dualMs << "\n"
            << "prepare_ms=" << prepareMs << "\n"
            << "reprepare_ms=" << median(reprepareMs) << "\n"
            << "update_ms=" << median(updateMs) << "\n"
            << "bare_ms=" << median(bareMs) << "\n"
            << "eigen_ms=" << eigenMs << "\n"
            << "eigen_factor_ms=" << eigenFactorMs << "\n"
            << "rel_diff=" << relDiff << "\n"
            << "factor_nnz=" << stats.factorNonZeros << "\n"
            << "peak_mb=" << peak << "\n"
            << "backend=" << backend_name(solver.backend()) << "\n";
  return 0;
}

/// Isotropic against anisotropic bending (three random per-axis fields) on the same mesh and
/// anchors, in one process: prepare() alternating between the two (after one cold call of
/// each), then updates of each. Prints key=value lines like run_case.
int run_aniso_case(const std::string& spec, int updates)
{
  mdcore::DeformProblem iso;
  double dualMs = 0.0;
  if (!make_bench_problem(spec, iso, dualMs))
  {
    return 1;
  }
  mdcore::DeformProblem aniso = iso;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> stiffness(0.05, 1.0);
  aniso.axisBending.resize(3);
  for (Eigen::VectorXd& field : aniso.axisBending)
  {
    field.resize(iso.bending.size());
    for (Eigen::Index d = 0; d < field.size(); ++d)
    {
      field[d] = stiffness(rng);
    }
  }
  mdcore::MaterialDeformer isoDeformer, anisoDeformer;
  std::vector<double> isoPrepare, anisoPrepare;
  for (int round = 0; round < 3; ++round)
  {
    for (int which = 0; which < 2; ++which)
    {
      mdcore::DeformProblem p = which == 0 ? iso : aniso;
      mdcore::MaterialDeformer& d = which == 0 ? isoDeformer : anisoDeformer;
      const auto t = Clock::now();
      const mdcore::Report r = d.prepare(std::move(p));
      const double dt = ms_since(t);
      if (!r.ok)
      {
        std::cout << "error=prepare: " << r.error << "\n";
        return 1;
      }
      if (round > 0) // the first round is the cold one
      {
        (which == 0 ? isoPrepare : anisoPrepare).push_back(dt);
      }
    }
  }
  std::vector<mdcore::AnchorTransform> transforms(2);
  transforms[1].axis = Eigen::Vector3d(0.0, 1.0, 1.0);
  std::vector<double> isoUpdate, anisoUpdate;
  mdcore::Points out;
  for (int i = 0; i <= updates; ++i)
  {
    transforms[1].angleDegrees = 20.0 + 3.0 * i;
    for (int which = 0; which < 2; ++which)
    {
      mdcore::MaterialDeformer& d = which == 0 ? isoDeformer : anisoDeformer;
      const auto t = Clock::now();
      const mdcore::Report r = d.deform(transforms, out);
      const double dt = ms_since(t);
      if (!r.ok || !out.allFinite())
      {
        std::cout << "error=deform: " << (r.ok ? "non-finite result" : r.error) << "\n";
        return 1;
      }
      if (i > 0)
      {
        (which == 0 ? isoUpdate : anisoUpdate).push_back(dt);
      }
    }
  }
  const mdcore::DeformerStatistics& stats = anisoDeformer.statistics();
  std::cout << "faces=" << iso.faces.rows() << "\n"
            << "iso_prepare_ms=" << median(isoPrepare) << "\n"
            << "aniso_prepare_ms=" << median(anisoPrepare) << "\n"
            << "iso_update_ms=" << median(isoUpdate) << "\n"
            << "aniso_update_ms=" << median(anisoUpdate) << "\n"
            << "weight_solves=" << stats.weightAnalyses << "/" << stats.weightFactorizations << "\n";
  return 0;
}

/// Region of interest (docs/method.md, Region of interest): a compact patch of `percent` % of the faces
/// around the face of largest centroid x, with one anchor (a small patch at its centre,
/// rotated; the region's boundary holds the rest). Prints key=value lines like run_case.
int run_region_case(const std::string& spec, double percent, int updates)
{
  mdcore::DeformProblem problem;
  double dualMs = 0.0;
  if (!make_bench_problem(spec, problem, dualMs))
  {
    return 1;
  }
  const int m = static_cast<int>(problem.faces.rows());
  Eigen::MatrixX3d centroid(m, 3);
  for (int f = 0; f < m; ++f)
  {
    centroid.row(f) = (problem.rest.row(problem.faces(f, 0)) + problem.rest.row(problem.faces(f, 1)) +
                        problem.rest.row(problem.faces(f, 2))) /
                      3.0;
  }
  int hi = 0;
  for (int f = 0; f < m; ++f)
  {
    hi = centroid(f, 0) > centroid(hi, 0) ? f : hi;
  }
  const int regionFaces = std::max(20, static_cast<int>(m * percent / 100.0));
  Eigen::VectorXi mark = Eigen::VectorXi::Constant(m, -1);
  grow_patch(centroid, hi, regionFaces, 0, mark);
  problem.region.assign(static_cast<size_t>(m), 0);
  for (int f = 0; f < m; ++f)
  {
    problem.region[f] = mark[f] == 0 ? 1 : 0;
  }
  problem.anchorOfFace = Eigen::VectorXi::Constant(m, -1);
  grow_patch(centroid, hi, std::max(6, regionFaces / 50), 0, problem.anchorOfFace);
  problem.numAnchors = 1;
  problem.pinned = { 0 };
  centroid.resize(0, 3);
  mdcore::MaterialDeformer deformer;
  std::vector<double> prepareMs;
  for (int round = 0; round < 3; ++round)
  {
    mdcore::DeformProblem p = problem;
    const auto t = Clock::now();
    const mdcore::Report r = deformer.prepare(std::move(p));
    prepareMs.push_back(ms_since(t));
    if (!r.ok)
    {
      std::cout << "error=prepare: " << r.error << "\n";
      return 1;
    }
  }
  std::vector<mdcore::AnchorTransform> transforms(1);
  transforms[0].axis = Eigen::Vector3d(0.0, 1.0, 1.0);
  std::vector<double> updateMs;
  mdcore::Points out;
  for (int i = 0; i <= updates; ++i)
  {
    transforms[0].angleDegrees = 10.0 + 2.0 * i;
    const auto t = Clock::now();
    const mdcore::Report r = deformer.deform(transforms, out);
    const double dt = ms_since(t);
    if (!r.ok || !out.allFinite())
    {
      std::cout << "error=deform: " << (r.ok ? "non-finite result" : r.error) << "\n";
      return 1;
    }
    if (i > 0)
    {
      updateMs.push_back(dt);
    }
  }
  prepareMs.erase(prepareMs.begin()); // the cold call
  std::cout << "faces=" << m << "\n"
            << "region_faces=" << regionFaces << "\n"
            << "unknowns=" << deformer.statistics().freePoints << "\n"
            << "dual_ms=" << dualMs << "\n"
            << "prepare_ms=" << median(prepareMs) << "\n"
            << "update_ms=" << median(updateMs) << "\n"
            << "peak_mb=" << peak_rss_mb() << "\n";
  return 0;
}

/// Runs one case in a fresh process (fork + exec of this executable) and parses its output.
/// positions: passed on to run_case (empty: none).
Row run_child(const char* self,
  const std::string& spec,
  const std::string& backend,
  int updates,
  const std::string& positions = {})
{
  Row row;
  int fd[2];
  if (pipe(fd) != 0)
  {
    row.kv["error"] = "pipe failed";
    return row;
  }
  const std::string updatesArg = std::to_string(updates);
  const pid_t pid = fork();
  if (pid == 0)
  {
    dup2(fd[1], STDOUT_FILENO);
    close(fd[0]);
    close(fd[1]);
    if (positions.empty())
    {
      execl(self, self, "--child", spec.c_str(), backend.c_str(), updatesArg.c_str(), static_cast<char*>(nullptr));
    }
    else
    {
      execl(self,
        self,
        "--child",
        spec.c_str(),
        backend.c_str(),
        updatesArg.c_str(),
        positions.c_str(),
        static_cast<char*>(nullptr));
    }
    std::perror("exec");
    _exit(127);
  }
  close(fd[1]);
  std::string text;
  char buffer[4096];
  ssize_t got;
  while ((got = read(fd[0], buffer, sizeof buffer)) > 0)
  {
    text.append(buffer, static_cast<size_t>(got));
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line))
  {
    const size_t eq = line.find('=');
    if (eq != std::string::npos)
    {
      row.kv[line.substr(0, eq)] = line.substr(eq + 1);
    }
  }
  if (WIFSIGNALED(status))
  {
    row.kv["error"] = "killed by signal " + std::to_string(WTERMSIG(status));
  }
  else if (WEXITSTATUS(status) != 0 && !row.kv.count("error"))
  {
    row.kv["error"] = "exit status " + std::to_string(WEXITSTATUS(status));
  }
  return row;
}

std::string fixed(const std::string& value, int digits)
{
  if (value == "-" || value == "nan")
  {
    return value;
  }
  char s[64];
  std::snprintf(s, sizeof s, "%.*f", digits, std::atof(value.c_str()));
  return s;
}

/// A fresh empty file for one indexed row's deformed positions (empty string on failure).
std::string temp_path()
{
  const char* dir = std::getenv("TMPDIR");
  std::string path = std::string(dir && *dir ? dir : "/tmp") + "/bench-positions-XXXXXX";
  const int fd = mkstemp(&path[0]);
  if (fd < 0)
  {
    return {};
  }
  close(fd);
  return path;
}

std::string load()
{
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// bench --threads: each case's indexed row at every thread count (MDCORE_NUM_THREADS of the
/// child), one line per case, and the speedup of the last count over the first.
template<typename Cases>
int thread_table(const char* self,
  const Cases& cases,
  const std::vector<std::string>& backends,
  int updates,
  long long maxFaces,
  const std::vector<int>& threadCounts)
{
  std::cout << "MaterialDeform core benchmark by thread count (median of " << updates
            << " updates; each cell a fresh process with MDCORE_NUM_THREADS set)\n"
            << "load average at start: " << load() << "\n"
            << "per thread count T: prep = prepare() cold, upd = deform(), bare = fused solve3, peak = VmHWM; "
               "x = the first count's time / the last's\n\n";
  std::ostringstream head;
  char cell[128];
  std::snprintf(cell, sizeof cell, "%-15s %-8s %8s", "mesh", "backend", "faces");
  head << cell;
  for (const int t : threadCounts)
  {
    std::snprintf(cell, sizeof cell, " | T=%-2d %8s %8s %8s %6s", t, "prep ms", "upd ms", "bare ms", "MB");
    head << cell;
  }
  head << " | prep x  upd x bare x  upd/bare";
  std::cout << head.str() << "\n" << std::string(head.str().size(), '-') << std::endl;
  int failures = 0;
  for (const auto& c : cases)
  {
    if ((maxFaces >= 0 && c.faces > maxFaces) || (c.spec.rfind("obj:", 0) == 0 && !std::ifstream(c.spec.substr(4))))
    {
      continue;
    }
    for (const std::string& b : backends)
    {
      std::vector<Row> rows;
      for (const int t : threadCounts)
      {
        setenv("MDCORE_NUM_THREADS", std::to_string(t).c_str(), 1);
        rows.push_back(run_child(self, c.spec, b, updates));
      }
      unsetenv("MDCORE_NUM_THREADS");
      std::ostringstream line;
      std::snprintf(cell, sizeof cell, "%-15s %-8s %8s", c.name.c_str(), b.c_str(), rows[0].get("faces").c_str());
      line << cell;
      bool failed = false;
      for (size_t i = 0; i < rows.size(); ++i)
      {
        failed = failed || rows[i].kv.count("error");
        std::snprintf(cell,
          sizeof cell,
          " | %4s %8s %8s %8s %6s",
          "",
          fixed(rows[i].get("prepare_ms"), 1).c_str(),
          fixed(rows[i].get("update_ms"), 2).c_str(),
          fixed(rows[i].get("bare_ms"), 2).c_str(),
          fixed(rows[i].get("peak_mb"), 0).c_str());
        line << cell;
      }
      if (failed)
      {
        std::cout << c.name << " [" << b << "]: FAILED\n";
        ++failures;
        continue;
      }
      const auto ratio = [&](const char* key)
      { return std::atof(rows.front().get(key).c_str()) / std::atof(rows.back().get(key).c_str()); };
      std::snprintf(cell,
        sizeof cell,
        " | %6.2f %6.2f %6.2f %9.2f",
        ratio("prepare_ms"),
        ratio("update_ms"),
        ratio("bare_ms"),
        std::atof(rows.back().get("update_ms").c_str()) / std::atof(rows.back().get("bare_ms").c_str()));
      line << cell;
      std::cout << line.str() << std::endl;
    }
  }
  std::cout << "\nload average at end: " << load() << "\n";
  return failures ? 1 : 0;
}

int usage(const char* self)
{
  std::cerr << "usage: " << self
            << " [--max-faces N] [--backend builtin|ldlt|cholmod|both] [--updates N] [--cat PATH] [--threads 1,2]\n";
  return 2;
}
} // namespace

int main(int argc, char** argv)
{
  if ((argc == 5 || argc == 6) && std::strcmp(argv[1], "--child") == 0)
  {
    const int updates = std::max(1, std::atoi(argv[4]));
    if (std::strcmp(argv[3], "aniso") == 0)
    {
      return run_aniso_case(argv[2], updates);
    }
    if (std::strncmp(argv[3], "identical-", 10) == 0)
    {
      return run_identical_case(argv[2], argv[3]);
    }
    if (std::strcmp(argv[3], "region") == 0)
    {
      return run_region_case(argv[2], 5.0, updates);
    }
    return run_case(argv[2], argv[3], updates, argc == 6 ? argv[5] : "");
  }
  using mdcore::SparseSPDSolver;
  long long maxFaces = -1;
  int updates = 20;
  const bool haveCholmod = SparseSPDSolver::available(SparseSPDSolver::Backend::Cholmod);
  std::string backend = haveCholmod ? "both" : "builtin";
  std::string catPath = "/work/shared/data/sumner/cat-poses/cat-reference.obj";
  std::vector<int> threadCounts;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (i + 1 >= argc)
    {
      return usage(argv[0]);
    }
    if (arg == "--max-faces")
    {
      maxFaces = std::atoll(argv[++i]);
    }
    else if (arg == "--backend")
    {
      backend = argv[++i];
      backend = backend == "ldlt" ? "builtin" : backend; // the built-in backend's former name
      if (backend != "builtin" && backend != "cholmod" && backend != "both")
      {
        return usage(argv[0]);
      }
    }
    else if (arg == "--updates")
    {
      updates = std::max(1, std::atoi(argv[++i]));
    }
    else if (arg == "--cat")
    {
      catPath = argv[++i];
    }
    else if (arg == "--threads")
    {
      std::istringstream list(argv[++i]);
      std::string item;
      while (std::getline(list, item, ','))
      {
        const int t = std::atoi(item.c_str());
        if (t < 1)
        {
          return usage(argv[0]);
        }
        threadCounts.push_back(t);
      }
      if (threadCounts.empty())
      {
        return usage(argv[0]);
      }
    }
    else
    {
      return usage(argv[0]);
    }
  }
  std::vector<std::string> backends;
  if (backend == "both")
  {
    backends = haveCholmod ? std::vector<std::string>{ "builtin", "cholmod" } : std::vector<std::string>{ "builtin" };
    if (!haveCholmod)
    {
      std::cout << "note: this build has no CHOLMOD backend; --backend both runs ldlt only\n";
    }
  }
  else
  {
    backends = { backend };
  }

  struct Case
  {
    std::string name, spec;
    long long faces;                          // known in advance, for --max-faces
    std::string soupName = {}, soupSpec = {}; // the torus's soup row (main table only), same faces
  };
  std::vector<Case> cases;
  for (int nv : { 18, 50, 100, 196, 408 })
  {
    const long long faces = 6LL * nv * nv;
    std::ostringstream size;
    size << nv * 3 << "x" << nv;
    cases.push_back({ "torus " + size.str(),
      "torus:" + std::to_string(nv),
      faces,
      "torus soup " + size.str(),
      "torus-soup:" + std::to_string(nv) });
  }
  cases.insert(cases.begin() + 2, Case{ "cat-reference", "obj:" + catPath, 14410 });

  if (!threadCounts.empty())
  {
    return thread_table(argv[0], cases, backends, updates, maxFaces, threadCounts);
  }
  std::cout << "MaterialDeform core benchmark (median of " << updates << " updates; each row a fresh process)\n"
            << "load average at start: " << load() << "\n"
            << "prep = prepare(): blend weights + both factorizations, the first (cold) call in a fresh process;"
               " re-prep = median of two more calls in the same process\n"
            << "update = deform() with a changed angle; bare = fused solve3 on the same factor; eigen = Eigen "
               "SimplicialLDLT::solve (3 columns) of the same matrix\n"
            << "peak = VmHWM after prepare + updates (mesh, problem and deformer), before the Eigen comparison\n"
            << "torus soup = the torus above as a triangle soup (3 points per face) welded back as the filter does"
               " (Triangulate + WeldPoints + VertexPositions);\n  its prep and re-prep include the weld, merge = the"
               " cold weld alone; its peak includes the soup vtkPolyData (the filter's input)\n\n";
  char header[512];
  std::snprintf(header,
    sizeof header,
    "%-19s %-8s %8s %9s %9s %9s %9s %9s %9s %9s %8s %8s %10s %8s",
    "mesh",
    "backend",
    "faces",
    "anchors",
    "prep ms",
    "merge ms",
    "re-prep",
    "update ms",
    "bare ms",
    "eigen ms",
    "upd/bare",
    "peak MB",
    "L nnz",
    "rel.diff");
  std::cout << header << "\n" << std::string(std::strlen(header), '-') << "\n";
  int failures = 0;
  // One row of the table; false if the case failed.
  const auto print_row = [&](const std::string& name, const std::string& b, const Row& r)
  {
    if (r.kv.count("error"))
    {
      std::cout << name << " [" << b << "]: FAILED (" << r.get("error") << ")\n";
      ++failures;
      return false;
    }
    const double update = std::atof(r.get("update_ms").c_str()), bare = std::atof(r.get("bare_ms").c_str());
    char ratio[32], line[512];
    std::snprintf(ratio, sizeof ratio, "%.2f", update / bare);
    std::snprintf(line,
      sizeof line,
      "%-19s %-8s %8s %9s %9s %9s %9s %9s %9s %9s %8s %8s %10s %8.1e",
      name.c_str(),
      b.c_str(),
      r.get("faces").c_str(),
      r.get("anchors").c_str(),
      fixed(r.get("prepare_ms"), 1).c_str(),
      fixed(r.get("merge_ms"), 2).c_str(),
      fixed(r.get("reprepare_ms"), 1).c_str(),
      fixed(r.get("update_ms"), 3).c_str(),
      fixed(r.get("bare_ms"), 3).c_str(),
      fixed(r.get("eigen_ms"), 3).c_str(),
      ratio,
      fixed(r.get("peak_mb"), 0).c_str(),
      r.get("factor_nnz").c_str(),
      std::atof(r.get("rel_diff").c_str()));
    std::cout << line << std::endl;
    return true;
  };
  struct Merge
  {
    std::string name, backend;
    Row indexed, soup;
  };
  std::vector<Merge> merges;
  for (const Case& c : cases)
  {
    if (maxFaces >= 0 && c.faces > maxFaces)
    {
      std::cout << c.name << ": skipped (--max-faces " << maxFaces << ")\n";
      if (!c.soupSpec.empty())
      {
        std::cout << c.soupName << ": skipped (--max-faces " << maxFaces << ")\n";
      }
      continue;
    }
    if (c.spec.rfind("obj:", 0) == 0 && !std::ifstream(c.spec.substr(4)))
    {
      std::cout << c.name << ": SKIPPED (data absent: " << c.spec.substr(4) << ")\n";
      continue;
    }
    for (const std::string& b : backends)
    {
      // The indexed row leaves its deformed positions for its soup row, which runs next.
      const std::string positions = c.soupSpec.empty() ? std::string() : temp_path();
      const Row r = run_child(argv[0], c.spec, b, updates, positions);
      const bool indexedOk = print_row(c.name, b, r);
      if (!c.soupSpec.empty())
      {
        const Row s = run_child(argv[0], c.soupSpec, b, updates, positions);
        if (print_row(c.soupName, b, s) && indexedOk)
        {
          merges.push_back({ c.name, b, r, s });
        }
        if (!positions.empty())
        {
          std::remove(positions.c_str());
        }
      }
    }
  }

  // The soup rows' weld: its share of the indexed preparation, and whether it gave the torus back.
  std::cout << "\nMerge: the soup rows' Triangulate + WeldPoints (MergePoints on, MergeTolerance " << MergeTolerance
            << ") + VertexPositions, cold, as a share of the indexed row's prep\n(contract: <= 10 % at 230k and 1M "
               "faces); pos.diff = max |soup - indexed| / max |indexed| of the deformed positions after the last "
               "update\n\n";
  std::snprintf(header,
    sizeof header,
    "%-16s %-8s %9s %9s %9s %9s %9s %7s %9s %9s  %s",
    "mesh",
    "backend",
    "points",
    "vertices",
    "torus V",
    "merge ms",
    "idx prep",
    "share",
    "collapsed",
    "pos.diff",
    "weld");
  std::cout << header << "\n" << std::string(std::strlen(header), '-') << "\n";
  for (const Merge& g : merges)
  {
    const double mergeMs = std::atof(g.soup.get("merge_ms").c_str());
    const double indexedPrep = std::atof(g.indexed.get("prepare_ms").c_str());
    const double diff = std::atof(g.soup.get("position_diff", "nan").c_str());
    // The weld gave the torus back: one vertex per torus vertex holding exactly its points, no
    // triangle dropped; and the deformation is the indexed row's (up to rounding).
    const bool welded = g.soup.get("vertices") == g.soup.get("torus_vertices") &&
                        g.soup.get("vertices") == g.indexed.get("vertices") &&
                        g.soup.get("faces") == g.indexed.get("faces") && g.soup.get("weld_mismatches") == "0";
    const bool agrees = diff <= 1e-9; // false for NaN
    std::string verdict = welded && agrees ? "ok" : "FAILED:";
    verdict += welded ? "" : " " + g.soup.get("weld_mismatches") + " soup points not in their torus vertex's vertex;";
    verdict += agrees ? "" : " the deformed positions differ";
    failures += welded && agrees ? 0 : 1;
    char share[32], line[512];
    std::snprintf(share, sizeof share, "%.1f %%", 100.0 * mergeMs / indexedPrep);
    std::snprintf(line,
      sizeof line,
      "%-16s %-8s %9s %9s %9s %9s %9s %7s %9s %9.1e  %s",
      g.name.c_str(),
      g.backend.c_str(),
      g.soup.get("soup_points").c_str(),
      g.soup.get("vertices").c_str(),
      g.soup.get("torus_vertices").c_str(),
      fixed(g.soup.get("merge_ms"), 2).c_str(),
      fixed(g.indexed.get("prepare_ms"), 1).c_str(),
      share,
      g.soup.get("collapsed").c_str(),
      diff,
      verdict.c_str());
    std::cout << line << std::endl;
  }

  // The exact pass alone: why the weld hashes identical points itself instead of vtkMergePoints.
  std::cout << "\nIdentical points: the weld's exact pass over each torus soup, cold, one process per cell: VTK's "
               "vtkMergePoints\n(InsertUniquePoint per point) against mdcore::group_identical_points (the filters' "
               "weld); same groups\n\n";
  std::snprintf(header,
    sizeof header,
    "%-16s %9s %9s %12s %12s %8s  %s",
    "mesh",
    "points",
    "groups",
    "vtkMerge ms",
    "hashed ms",
    "speedup",
    "check");
  std::cout << header << "\n" << std::string(std::strlen(header), '-') << "\n";
  for (const Case& c : cases)
  {
    if (c.soupSpec.empty() || (maxFaces >= 0 && c.faces > maxFaces))
    {
      continue;
    }
    const Row v = run_child(argv[0], c.soupSpec, "identical-vtk", 1);
    const Row h = run_child(argv[0], c.soupSpec, "identical-hashed", 1);
    const bool same =
      !v.kv.count("error") && !h.kv.count("error") && v.kv.count("groups") && v.get("groups") == h.get("groups");
    failures += same ? 0 : 1;
    char line[512];
    std::snprintf(line,
      sizeof line,
      "%-16s %9s %9s %12s %12s %7.1fx  %s",
      c.name.c_str(),
      v.get("points").c_str(),
      h.get("groups").c_str(),
      fixed(v.get("ms"), 1).c_str(),
      fixed(h.get("ms"), 1).c_str(),
      std::atof(v.get("ms").c_str()) / std::atof(h.get("ms").c_str()),
      same ? "ok" : "FAILED: group counts differ");
    std::cout << line << std::endl;
  }

  // Anisotropic bending (docs/method.md, Anisotropic bending) against isotropic, built-in backend.
  std::cout << "\nAnisotropic (three per-axis bending fields) vs isotropic, same mesh and anchors, one process "
               "per row;\nprep = median of 2 warm prepare() calls of each (alternating), update = median of "
            << updates << " deform() calls of each\n(contract: aniso prep <= 3.5x, update <= 1.5x)\n\n";
  std::snprintf(header,
    sizeof header,
    "%-16s %8s %9s %9s %7s %9s %9s %7s %8s",
    "mesh",
    "faces",
    "iso prep",
    "ani prep",
    "ratio",
    "iso upd",
    "ani upd",
    "ratio",
    "weights");
  std::cout << header << "\n" << std::string(std::strlen(header), '-') << "\n";
  for (const Case& c : cases)
  {
    if ((maxFaces >= 0 && c.faces > maxFaces) || (c.spec.rfind("obj:", 0) == 0 && !std::ifstream(c.spec.substr(4))))
    {
      continue;
    }
    const Row r = run_child(argv[0], c.spec, "aniso", updates);
    if (r.kv.count("error"))
    {
      std::cout << c.name << " [aniso]: FAILED (" << r.get("error") << ")\n";
      ++failures;
      continue;
    }
    const double ip = std::atof(r.get("iso_prepare_ms").c_str()), ap = std::atof(r.get("aniso_prepare_ms").c_str());
    const double iu = std::atof(r.get("iso_update_ms").c_str()), au = std::atof(r.get("aniso_update_ms").c_str());
    char line[512];
    std::snprintf(line,
      sizeof line,
      "%-16s %8s %9.1f %9.1f %7.2f %9.3f %9.3f %7.2f %8s",
      c.name.c_str(),
      r.get("faces").c_str(),
      ip,
      ap,
      ap / ip,
      iu,
      au,
      au / iu,
      r.get("weight_solves").c_str());
    std::cout << line << std::endl;
  }
  std::cout << "weights = symbolic analyses / numeric factorizations of the blend-weight Laplacian\n";

  // Region of interest: 5 % of the faces (the contract: 5 % of 1M faces updates in < 20 ms).
  std::cout
    << "\nRegion of interest: a compact patch of 5 % of the faces, one rotated anchor inside, the region's "
       "boundary fixed;\nprep = median of 2 warm prepare() calls (whole-mesh validation included, the dual graph "
       "built before), update = median of "
    << updates << " deform() calls\n\n";
  std::snprintf(header,
    sizeof header,
    "%-16s %8s %9s %9s %9s %10s %8s",
    "mesh",
    "faces",
    "region",
    "unknowns",
    "prep ms",
    "update ms",
    "peak MB");
  std::cout << header << "\n" << std::string(std::strlen(header), '-') << "\n";
  for (const Case& c : cases)
  {
    if ((maxFaces >= 0 && c.faces > maxFaces) || c.spec.rfind("obj:", 0) == 0)
    {
      continue;
    }
    const Row r = run_child(argv[0], c.spec, "region", updates);
    if (r.kv.count("error"))
    {
      std::cout << c.name << " [region]: FAILED (" << r.get("error") << ")\n";
      ++failures;
      continue;
    }
    char line[512];
    std::snprintf(line,
      sizeof line,
      "%-16s %8s %9s %9s %9s %10s %8s",
      c.name.c_str(),
      r.get("faces").c_str(),
      r.get("region_faces").c_str(),
      r.get("unknowns").c_str(),
      fixed(r.get("prepare_ms"), 1).c_str(),
      fixed(r.get("update_ms"), 3).c_str(),
      fixed(r.get("peak_mb"), 0).c_str());
    std::cout << line << std::endl;
  }
  std::cout << "\nload average at end: " << load() << "\n";
  return failures == 0 ? 0 : 1;
}
