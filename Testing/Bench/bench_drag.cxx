// Benchmark of the drag solver (docs/method.md, Drag) on Sumner's cat (14,410 faces): one
// interactive drag update = the angle search, each evaluation a blend + back-substitution on the
// existing factor plus the functional. Anchor 0 (pinned at rest): the faces nearest the lowest
// point (a paw); anchor 1 (dragged): the faces nearest the point of largest z; m / 200 faces
// each, as bench.cxx sizes its patches. The target moves along a path (one drag per target,
// the solver and its cached rest data reused, as in a ParaView session).
//
//   bench_drag [--cat PATH] [--repeats N]

#include "DragSolver.h"
#include "ObjReader.h"
#include "Shapes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

/// The `count` faces whose centroids are nearest to `seed` get anchor id `a`.
void grow_patch(const Eigen::MatrixX3d& centroid,
  const Eigen::RowVector3d& seed,
  int count,
  int a,
  Eigen::VectorXi& anchor)
{
  std::vector<std::pair<double, int>> d;
  for (int f = 0; f < centroid.rows(); ++f)
  {
    if (anchor[f] < 0)
    {
      d.emplace_back((centroid.row(f) - seed).squaredNorm(), f);
    }
  }
  std::nth_element(d.begin(), d.begin() + (count - 1), d.end());
  for (int i = 0; i < count; ++i)
  {
    anchor[d[i].second] = a;
  }
}

std::string load()
{
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

const char* solver_name(mdcore::AngleSolver s)
{
  return s == mdcore::AngleSolver::BruteForce     ? "BruteForce"
         : s == mdcore::AngleSolver::BinarySearch ? "BinarySearch"
                                                  : "Parabolic";
}
} // namespace

int main(int argc, char** argv)
{
  std::string path = "/work/shared/data/sumner/cat-poses/cat-reference.obj";
  int repeats = 11;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string arg = argv[i];
    if (arg == "--cat")
    {
      path = argv[i + 1];
    }
    else if (arg == "--repeats")
    {
      repeats = std::max(1, std::atoi(argv[i + 1]));
    }
    else
    {
      std::fprintf(stderr, "usage: %s [--cat PATH] [--repeats N]\n", argv[0]);
      return 2;
    }
  }
  mdcore::TriangleMesh mesh;
  if (!benchio::read_obj(path, mesh))
  {
    std::printf("cat: SKIPPED (cannot read %s)\n", path.c_str());
    return 0;
  }
  const int m = static_cast<int>(mesh.F.rows());
  Eigen::MatrixX3d centroid(m, 3);
  for (int f = 0; f < m; ++f)
  {
    centroid.row(f) = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0;
  }
  Eigen::Index low, front;
  mesh.V.col(1).minCoeff(&low);
  mesh.V.col(2).maxCoeff(&front);
  mdcore::DeformProblem problem;
  problem.anchorOfFace = Eigen::VectorXi::Constant(m, -1);
  const int patch = std::max(6, m / 200);
  grow_patch(centroid, mesh.V.row(low), patch, 0, problem.anchorOfFace);
  grow_patch(centroid, mesh.V.row(front), patch, 1, problem.anchorOfFace);
  problem.numAnchors = 2;
  problem.pinned = { 1, 1 };
  problem.rest = mesh.V;
  problem.faces = mesh.F;
  problem.duals = mdcore::dual_edges(mesh.F, static_cast<int>(mesh.V.rows()));
  problem.shear = Eigen::VectorXd::Ones(m);
  problem.bending = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(problem.duals.size()));
  const double diagonal = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
  mdcore::MaterialDeformer deformer;
  const mdcore::Report prep = deformer.prepare(std::move(problem));
  if (!prep.ok)
  {
    std::printf("prepare failed: %s\n", prep.error.c_str());
    return 1;
  }
  const Eigen::Vector3d tip = deformer.anchorCentroids()[1];
  const std::vector<mdcore::AnchorTransform> transforms(2);
  // Targets along a path: up and sideways, up to 0.2 of the bounding-box diagonal.
  std::vector<Eigen::Vector3d> targets;
  for (int i = 0; i < repeats; ++i)
  {
    const double s = 0.2 * diagonal * (i + 1) / repeats;
    targets.push_back(tip + s * Eigen::Vector3d(0.5, 1.0, -0.3).normalized());
  }

  // The bare evaluation cost: deform() alone with the drag anchor's transform changed.
  std::vector<double> deformMs;
  mdcore::Points out;
  for (int i = 0; i <= 20; ++i)
  {
    std::vector<mdcore::AnchorTransform> T(2);
    T[1].translation = targets[i % repeats] - tip;
    T[1].angleDegrees = 3.0 * i;
    const auto t0 = Clock::now();
    deformer.deform(T, out);
    if (i > 0)
    {
      deformMs.push_back(ms_since(t0));
    }
  }

  // The rest data alone (once per preparation): terms() on a fresh solver computes it.
  double restMs = NAN;
  {
    mdcore::DragSolver fresh;
    const auto t0 = Clock::now();
    fresh.terms(deformer, deformer.problem().rest);
    restMs = ms_since(t0);
  }

  std::printf("Drag solver benchmark: cat-reference, %d faces, anchors 2 x %d faces (paw pinned, front end "
              "dragged), %d targets along a path up to 0.2 diagonal; median over the targets\n",
    m,
    patch,
    repeats);
  std::printf("load average at start: %s\n", load().c_str());
  std::printf("deform() alone (one blend + back-substitution): %.3f ms; rest data + all four terms once: %.2f ms\n\n",
    median(deformMs),
    restMs);
  std::printf("%-8s %-8s %-13s %6s %10s %10s %10s %8s %9s\n",
    "funct.",
    "axis",
    "solver",
    "evals",
    "ms/drag",
    "ms/eval",
    "first ms",
    "target",
    "theta deg");
  std::printf("%s\n", std::string(92, '-').c_str());
  struct Row
  {
    int term;
    mdcore::AngleSolver solver;
    mdcore::RotationAxisMode axis;
    double budgetMs; // 0: none
  };
  const Row rows[] = { { mdcore::DragArea, mdcore::AngleSolver::Parabolic, mdcore::RotationAxisMode::Auto, 25.0 },
    { mdcore::DragArea, mdcore::AngleSolver::BinarySearch, mdcore::RotationAxisMode::Auto, 50.0 },
    { mdcore::DragArea, mdcore::AngleSolver::BruteForce, mdcore::RotationAxisMode::Auto, 0.0 },
    { mdcore::DragArea, mdcore::AngleSolver::Parabolic, mdcore::RotationAxisMode::Free, 0.0 },
    { mdcore::DragVolume, mdcore::AngleSolver::Parabolic, mdcore::RotationAxisMode::Auto, 0.0 },
    { mdcore::DragShape, mdcore::AngleSolver::Parabolic, mdcore::RotationAxisMode::Auto, 0.0 },
    { mdcore::DragAngle, mdcore::AngleSolver::Parabolic, mdcore::RotationAxisMode::Auto, 0.0 } };
  int failures = 0;
  for (const Row& row : rows)
  {
    mdcore::DragSolver solver; // cold: the first drag computes the rest data
    mdcore::DragOptions o;
    o.dragAnchor = 1;
    o.functional.setZero();
    o.functional[row.term] = 1.0;
    o.solver = row.solver;
    o.axisMode = row.axis;
    o.bruteForceSamples = 360;
    std::vector<double> ms, evals, perEval;
    double firstMs = NAN, theta = NAN;
    mdcore::DragResult r;
    for (int i = -1; i < repeats; ++i)
    {
      o.target = targets[std::max(i, 0)];
      const int factorizations = deformer.statistics().factorizations;
      const auto t0 = Clock::now();
      const mdcore::Report rep = solver.solve(deformer, transforms, o, r);
      const double dt = ms_since(t0);
      if (!rep.ok || deformer.statistics().factorizations != factorizations)
      {
        std::printf("drag failed: %s\n", rep.ok ? "refactorized" : rep.error.c_str());
        return 1;
      }
      if (i < 0)
      {
        firstMs = dt; // includes the rest data
        continue;
      }
      ms.push_back(dt);
      evals.push_back(r.evaluations);
      perEval.push_back(dt / r.evaluations);
      theta = r.angle * 180.0 / M_PI;
    }
    const double drag = median(ms);
    char budget[32] = "-";
    if (row.budgetMs > 0.0)
    {
      const bool ok = drag < row.budgetMs;
      failures += ok ? 0 : 1;
      std::snprintf(budget, sizeof budget, "<%.0f %s", row.budgetMs, ok ? "ok" : "MISS");
    }
    std::printf("%-8s %-8s %-13s %6.0f %10.2f %10.3f %10.2f %8s %9.2f\n",
      mdcore::drag_term_name(row.term),
      row.axis == mdcore::RotationAxisMode::Free ? "Free" : "Auto",
      solver_name(row.solver),
      median(evals),
      drag,
      median(perEval),
      firstMs,
      budget,
      theta);
  }
  std::printf("\nms/drag: one drag update (search + result), median over the targets; ms/eval = ms/drag / "
              "evaluations; first ms: the first drag of a fresh DragSolver (includes the rest data); theta: "
              "the last target's angle\n");
  std::printf("load average at end: %s\n", load().c_str());
  return failures == 0 ? 0 : 1;
}
