// The threading layer (Parallel.h) and what it promises the deformer: for a given thread count
// the same bits on every run, and across thread counts agreement to 1e-12 relative (prepare,
// the blend weights, an update, a drag of each search).
#include "DragSolver.h"
#include "Ordering.h"
#include "Parallel.h"
#include "SupernodalFactor.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

using namespace mdtest;

namespace
{
/// Sets the core's thread count for one test (MDCORE_NUM_THREADS would override it, so it is
/// unset), and back to the default at the end.
class ThreadCount
{
public:
  explicit ThreadCount(int n)
  {
    unsetenv("MDCORE_NUM_THREADS");
    mdcore::set_thread_count(n);
  }
  ~ThreadCount() { mdcore::set_thread_count(0); }
};

/// max |a - b| / max |a| (0 for equal arrays, also when both are zero).
template<typename A, typename B>
double relative_difference(const A& a, const B& b)
{
  const double scale = a.cwiseAbs().maxCoeff();
  const double diff = (a - b).cwiseAbs().maxCoeff();
  return diff == 0.0 ? 0.0 : diff / scale;
}

template<typename A>
bool same_bits(const A& a, const A& b)
{
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

/// A torus large enough that every parallel loop of prepare and deform is cut into several
/// chunks at 2 and 3 threads (more than 3 * 32 blocks of 256 energy faces; more than 20000 unknowns in both systems, so
/// both factorizations and solves run on subtrees), with four anchors: two pinned rings (0, 1) and two free rings (2,
/// 3), so the weight solve has four columns.
struct TorusProblem
{
  TriangleMesh mesh = make_torus(3.0, 1.0, 300, 80);
  DeformProblem problem()
  {
    const auto ring = [](double angle)
    {
      return [angle](const Eigen::RowVector3d& p)
      {
        const double a = std::atan2(p.y(), p.x());
        return std::abs(std::remainder(a - angle, 2.0 * M_PI)) < 0.08;
      };
    };
    const Eigen::VectorXi anchor =
      anchors_where(this->mesh, { ring(0.0), ring(M_PI), ring(M_PI / 2), ring(-M_PI / 2) });
    std::mt19937 rng(7);
    const Eigen::VectorXd psi = random_vector(rng, this->mesh.F.rows(), 0.1, 1.0);
    DeformProblem P = make_problem(this->mesh, anchor, 4, { 1, 1, 0, 0 }, psi);
    P.bending = random_vector(rng, static_cast<Eigen::Index>(P.duals.size()), 0.05, 1.0);
    return P;
  }
  std::vector<AnchorTransform> transforms()
  {
    std::vector<AnchorTransform> t(4);
    t[1].axis = Eigen::Vector3d(0, 1, 0);
    t[1].angleDegrees = 40.0;
    t[1].translation = Eigen::Vector3d(0.3, 0.2, 1.0);
    t[2].axis = Eigen::Vector3d(1, 0, 0);
    t[2].angleDegrees = -25.0;
    t[2].scale = 1.2;
    t[3].scale = 0.9;
    return t;
  }
};

/// What one thread count gives: the weights, an update and the position factor's solve.
struct Outcome
{
  Weights W;
  Points positions;
  Points solved;
};

Outcome run_at(int threads, TorusProblem& torus)
{
  ThreadCount count(threads);
  MaterialDeformer deformer;
  const Report r = deformer.prepare(torus.problem());
  EXPECT_TRUE(r.ok) << r.error;
  Outcome o;
  o.W = deformer.weights();
  EXPECT_TRUE(deformer.deform(torus.transforms(), o.positions).ok);
  o.solved = Points::Ones(deformer.positionSolver().size(), 3);
  deformer.positionSolver().solve3(o.solved);
  return o;
}
} // namespace

TEST(Parallel, ConcurrentJobsShareTheThreadBudget)
{
  // A serial background job and a foreground job of parallel tasks: at most thread_count()
  // of them run at any time (outside the pool, the background thread ran beside the pool's
  // worker: 3 threads on 2).
  for (int threads : { 1, 2 })
  {
    ThreadCount count(threads);
    std::atomic<int> active{ 0 }, most{ 0 };
    const auto busy = [&](std::chrono::milliseconds how_long)
    {
      const int now = ++active;
      int seen = most.load();
      while (now > seen && !most.compare_exchange_weak(seen, now))
      {
      }
      std::this_thread::sleep_for(how_long);
      --active;
    };
    const std::thread::id caller = std::this_thread::get_id();
    int waits = 0;
    bool backgroundRan = false, foregroundAfterBackground = false;
    mdcore::run_concurrently(
      [&]()
      {
        busy(std::chrono::milliseconds(150));
        backgroundRan = true;
      },
      [&]()
      {
        foregroundAfterBackground = backgroundRan;
        mdcore::parallel_tasks(20, [&](int) { busy(std::chrono::milliseconds(5)); });
      },
      [&]()
      {
        EXPECT_EQ(std::this_thread::get_id(), caller);
        ++waits;
      });
    EXPECT_TRUE(backgroundRan);
    EXPECT_LE(most.load(), mdcore::threading_available() ? threads : 1) << threads << " threads";
    if (threads == 1 || !mdcore::threading_available())
    {
      EXPECT_TRUE(foregroundAfterBackground); // one thread: background first, then foreground
      EXPECT_EQ(waits, 0);
    }
    else
    {
      EXPECT_EQ(most.load(), 2); // and both ran at once
    }
  }
  // An exception in either job reaches the caller, after both are done.
  ThreadCount count(2);
  std::atomic<bool> finished{ false };
  EXPECT_THROW(mdcore::run_concurrently(
                 [&]()
                 {
                   std::this_thread::sleep_for(std::chrono::milliseconds(30));
                   finished = true;
                 },
                 []() { throw std::runtime_error("foreground"); },
                 []() {}),
    std::runtime_error);
  EXPECT_TRUE(finished.load());
  EXPECT_THROW(
    mdcore::run_concurrently([]() { throw std::runtime_error("background"); }, []() {}, []() {}), std::runtime_error);
}

/// The lower triangle of the 5-point Laplacian of an nx by ny grid plus shift on the diagonal.
SparseMatrix shifted_grid_laplacian(int nx, int ny, double shift)
{
  std::vector<Eigen::Triplet<double>> entries;
  for (int y = 0; y < ny; ++y)
  {
    for (int x = 0; x < nx; ++x)
    {
      const int v = y * nx + x;
      entries.emplace_back(v, v, shift);
      for (const int u : { x + 1 < nx ? v + 1 : -1, y + 1 < ny ? v + nx : -1 })
      {
        if (u >= 0)
        {
          entries.emplace_back(u, v, -1.0);
          entries.emplace_back(u, u, 1.0);
          entries.emplace_back(v, v, 1.0);
        }
      }
    }
  }
  SparseMatrix A(nx * ny, nx * ny);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

TEST(Parallel, TopSupernodesFactorByLevelsAndAFailureInALevelFailsTheFactor)
{
  const SparseMatrix A = shifted_grid_laplacian(200, 200, 1e-3);
  mdcore::supernodal::SupernodalFactor F;
  F.analyze(A);
  const mdcore::supernodal::TreeSplit& T = F.split;
  ASSERT_FALSE(T.empty());
  // The levels hold every top supernode once, increasing within a level, each after its top
  // children; some level has independent supernodes to factor concurrently.
  ASSERT_EQ(T.levelStart.back(), static_cast<int>(T.top.size()));
  std::vector<int> levelOf(F.super.size(), -1);
  int widest = 0;
  for (size_t l = 0; l + 1 < T.levelStart.size(); ++l)
  {
    widest = std::max(widest, T.levelStart[l + 1] - T.levelStart[l]);
    for (int i = T.levelStart[l]; i < T.levelStart[l + 1]; ++i)
    {
      levelOf[T.byLevel[i]] = static_cast<int>(l);
      EXPECT_TRUE(i == T.levelStart[l] || T.byLevel[i - 1] < T.byLevel[i]);
    }
  }
  for (const int J : T.top)
  {
    ASSERT_GE(levelOf[J], 0);
    const int P = F.superParent[J];
    EXPECT_TRUE(P < 0 || levelOf[P] > levelOf[J]) << "supernode " << J;
  }
  EXPECT_GE(widest, 4);
  // Bitwise the same on every run at a thread count; the factor solves the system.
  std::vector<double> first;
  for (int threads : { 2, 3 })
  {
    ThreadCount count(threads);
    for (int run = 0; run < 2; ++run)
    {
      ASSERT_EQ(F.numeric(A), "");
      std::vector<double> values(F.value.get(), F.value.get() + F.valueStart.back());
      if (run == 0)
      {
        first = values;
      }
      else
      {
        EXPECT_TRUE(values == first) << threads << " threads: the factor differs between runs";
      }
    }
  }
  // A pivot of a level-0 top supernode made negative: the factorization fails, at every
  // thread count.
  const int J = T.byLevel[0], column = F.super[J];
  SparseMatrix B = A;
  B.coeffRef(F.order[column], F.order[column]) = -1e6;
  for (int threads : { 1, 2, 3 })
  {
    ThreadCount count(threads);
    EXPECT_NE(F.numeric(B), "") << threads << " threads";
  }
}

TEST(Parallel, ChunksCoverTheRangeOnceInFixedPieces)
{
  ThreadCount count(3);
  if (!threading_available())
  {
    EXPECT_EQ(thread_count(), 1);
  }
  const int threads = thread_count();
  EXPECT_EQ(chunk_count(10, 4), std::min(threads, 2));
  EXPECT_EQ(chunk_count(1000, 1), threads);
  EXPECT_EQ(chunk_count(0, 1), 1);
  std::vector<std::atomic<int>> visits(1000);
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pieces(static_cast<size_t>(threads));
  const int chunks = parallel_chunks(1000,
    10,
    [&](int c, Eigen::Index b, Eigen::Index e)
    {
      pieces[static_cast<size_t>(c)] = { b, e };
      for (Eigen::Index i = b; i < e; ++i)
      {
        ++visits[static_cast<size_t>(i)];
      }
    });
  ASSERT_EQ(chunks, threads);
  for (int c = 0; c < chunks; ++c)
  {
    EXPECT_EQ(pieces[c].first, 1000 * c / chunks);
    EXPECT_EQ(pieces[c].second, 1000 * (c + 1) / chunks);
  }
  for (const auto& v : visits)
  {
    EXPECT_EQ(v.load(), 1);
  }
  std::atomic<int> tasks{ 0 };
  parallel_tasks(7, [&](int) { ++tasks; });
  EXPECT_EQ(tasks.load(), 7);
}

TEST(Parallel, EnvironmentOverridesTheThreadCount)
{
  ThreadCount count(1);
  setenv("MDCORE_NUM_THREADS", "3", 1);
  const int fromEnvironment = thread_count();
  setenv("MDCORE_NUM_THREADS", "zero", 1);
  const int fromInvalid = thread_count();
  unsetenv("MDCORE_NUM_THREADS");
  EXPECT_EQ(fromEnvironment, threading_available() ? 3 : 1);
  EXPECT_EQ(fromInvalid, 1);
}

// Nested dissection dissects large halves concurrently; the order must not depend on that.
// Two components (a 180 x 180 grid and a 120 x 150 one), so both kinds of split are large
// enough for tasks of their own, several levels deep.
TEST(Parallel, NestedDissectionOrderIsTheSameAtEveryThreadCount)
{
  ordering::Graph G;
  std::vector<std::vector<int>> adjacency;
  const auto add_grid = [&](int rows, int cols)
  {
    const int first = static_cast<int>(adjacency.size());
    adjacency.resize(static_cast<size_t>(first + rows * cols));
    const auto link = [&](int a, int b)
    {
      adjacency[static_cast<size_t>(a)].push_back(b);
      adjacency[static_cast<size_t>(b)].push_back(a);
    };
    for (int r = 0; r < rows; ++r)
    {
      for (int c = 0; c < cols; ++c)
      {
        const int v = first + r * cols + c;
        if (c + 1 < cols)
        {
          link(v, v + 1);
        }
        if (r + 1 < rows)
        {
          link(v, v + cols);
        }
      }
    }
  };
  add_grid(180, 180);
  add_grid(120, 150);
  G.n = static_cast<int>(adjacency.size());
  G.start.push_back(0);
  for (const auto& list : adjacency)
  {
    G.adjacent.insert(G.adjacent.end(), list.begin(), list.end());
    G.start.push_back(static_cast<int>(G.adjacent.size()));
  }
  std::vector<int> serial;
  {
    ThreadCount count(1);
    serial = ordering::nested_dissection(G, ordering::NestedDissectionLeafSize);
  }
  for (int threads : { 2, 3 })
  {
    ThreadCount count(threads);
    for (int run = 0; run < 2; ++run)
    {
      EXPECT_EQ(ordering::nested_dissection(G, ordering::NestedDissectionLeafSize), serial)
        << threads << " threads, run " << run;
    }
  }
}

TEST(Parallel, PrepareAndUpdateAreBitwiseRepeatableAndAgreeAcrossThreadCounts)
{
  TorusProblem torus;
  const Outcome one = run_at(1, torus);
  for (int threads : { 1, 2, 3 })
  {
    const Outcome a = run_at(threads, torus), b = run_at(threads, torus);
    EXPECT_TRUE(same_bits(a.W, b.W)) << threads << " threads: weights differ between runs";
    EXPECT_TRUE(same_bits(a.positions, b.positions)) << threads << " threads: positions differ between runs";
    EXPECT_TRUE(same_bits(a.solved, b.solved)) << threads << " threads: factor solve differs between runs";
    const double dW = relative_difference(one.W, a.W), dX = relative_difference(one.positions, a.positions),
                 dS = relative_difference(one.solved, a.solved);
    std::cout << threads << " threads vs 1: weights " << dW << ", positions " << dX << ", solve " << dS
              << " (relative)\n";
    EXPECT_LE(dW, 1e-12);
    EXPECT_LE(dX, 1e-12);
    EXPECT_LE(dS, 1e-12);
  }
}

TEST(Parallel, BatchedDeformIsDeformPerTransformSet)
{
  TorusProblem torus;
  ThreadCount count(3);
  MaterialDeformer deformer;
  ASSERT_TRUE(deformer.prepare(torus.problem()).ok);
  std::vector<std::vector<AnchorTransform>> sets(5, torus.transforms());
  for (size_t i = 0; i < sets.size(); ++i)
  {
    sets[i][1].angleDegrees = 10.0 * static_cast<double>(i);
  }
  std::vector<Points> batch;
  const int solvesBefore = deformer.statistics().solves;
  ASSERT_TRUE(deformer.deform_batch(sets, batch).ok);
  EXPECT_EQ(deformer.statistics().solves, solvesBefore + 5);
  for (size_t i = 0; i < sets.size(); ++i)
  {
    Points one;
    ASSERT_TRUE(deformer.deform(sets[i], one).ok);
    EXPECT_TRUE(same_bits(one, batch[i])) << "transform set " << i;
  }
}

TEST(Parallel, DragIsBitwiseRepeatableAndAgreesAcrossThreadCounts)
{
  TorusProblem torus;
  for (const AngleSolver solver : { AngleSolver::Parabolic, AngleSolver::BinarySearch, AngleSolver::BruteForce })
  {
    DragResult reference;
    for (int threads : { 1, 2, 3 })
    {
      DragResult runs[2];
      for (DragResult& run : runs)
      {
        ThreadCount count(threads);
        MaterialDeformer deformer;
        ASSERT_TRUE(deformer.prepare(torus.problem()).ok);
        DragOptions o;
        o.dragAnchor = 1;
        o.target = deformer.anchorCentroids()[1] + Eigen::Vector3d(0.5, 0.0, 1.5);
        o.solver = solver;
        o.bruteForceSamples = 9;
        o.coarseSamples = 7;
        DragSolver drag;
        const Report r = drag.solve(deformer, torus.transforms(), o, run);
        ASSERT_TRUE(r.ok) << r.error;
        EXPECT_EQ(deformer.statistics().solves, run.evaluations);
      }
      EXPECT_TRUE(same_bits(runs[0].positions, runs[1].positions)) << threads << " threads";
      EXPECT_EQ(runs[0].angle, runs[1].angle);
      EXPECT_EQ(runs[0].evaluations, runs[1].evaluations);
      if (threads == 1)
      {
        reference = runs[0];
        continue;
      }
      // The angle is the argmin the search converges to: a rounding-level change of the energy
      // moves it by more than the energy's relative change (1.5e-12 measured in the build
      // without CHOLMOD, whose ordering differs), so it is held to 1e-10; the positions, what
      // the filter outputs, to 1e-12.
      const double dAngle = std::abs(runs[0].angle - reference.angle) / std::max(1.0, std::abs(reference.angle));
      const double dX = relative_difference(reference.positions, runs[0].positions);
      std::cout << "drag, solver " << static_cast<int>(solver) << ", " << threads << " threads vs 1: angle " << dAngle
                << ", positions " << dX << " (relative)\n";
      EXPECT_EQ(runs[0].evaluations, reference.evaluations);
      EXPECT_LE(dAngle, 1e-10);
      EXPECT_LE(dX, 1e-12) << threads << " threads, solver " << static_cast<int>(solver);
    }
  }
}
