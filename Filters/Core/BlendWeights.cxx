#include "BlendWeights.h"
#include "Messages.h"
#include "Parallel.h"
#include "UnionFind.h"

#include "SparseAssembly.h"

#include <numeric>
#include <sstream>

namespace mdcore
{
namespace
{
bool is_active(const std::vector<char>& activeFace, int f)
{
  return activeFace.empty() || activeFace[f] != 0;
}

/// The weights every field shares before its solve: one-hot rows on the active anchor faces,
/// zero elsewhere.
Weights anchor_weights(int numFaces,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace)
{
  Weights W = Weights::Zero(numFaces, numAnchors);
  for (int f = 0; f < numFaces; ++f)
  {
    if (is_active(activeFace, f) && anchorOfFace[f] >= 0)
    {
      W(f, anchorOfFace[f]) = 1.0;
    }
  }
  return W;
}

/// freeIndex (#F) gets each active free face's index among them, -1 for the others; returns
/// their count.
int index_free_faces(int numFaces,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  const std::vector<char>& activeFace,
  std::vector<int>& freeIndex)
{
  freeIndex.assign(numFaces, -1);
  int numFree = 0;
  for (int f = 0; f < numFaces; ++f)
  {
    if (is_active(activeFace, f) && anchorOfFace[f] < 0)
    {
      freeIndex[f] = numFree++;
    }
  }
  return numFree;
}

/// Per free face (by freeIndex), whether its dual-graph component of free faces is linked to
/// an anchor face by a dual edge: only those components have a solvable Laplacian. parent gets
/// the components (union-find over the free indices).
std::vector<char> anchored_free_faces(const std::vector<DualEdge>& duals,
  const std::vector<char>& activeFace,
  const std::vector<int>& freeIndex,
  int numFree,
  std::vector<int>& parent)
{
  parent.resize(numFree);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> touchesAnchor(numFree, 0);
  for (const DualEdge& e : duals)
  {
    const int f0 = e.face[0], f1 = e.face[1];
    if (!is_active(activeFace, f0) || !is_active(activeFace, f1))
    {
      continue;
    }
    const int i0 = freeIndex[f0], i1 = freeIndex[f1];
    if (i0 >= 0 && i1 >= 0)
    {
      parent[find_root(parent, i0)] = find_root(parent, i1);
    }
    else if (i0 >= 0 || i1 >= 0)
    {
      touchesAnchor[i0 >= 0 ? i0 : i1] = 1;
    }
  }
  std::vector<char> rootAnchored(numFree, 0);
  for (int i = 0; i < numFree; ++i)
  {
    if (touchesAnchor[i])
    {
      rootAnchored[find_root(parent, i)] = 1;
    }
  }
  return rootAnchored;
}

/// #F: each face's unknown of the weight solve (the free faces of anchored components, in face
/// order), -1 for the others. Warns of the components without an anchor, named by their first
/// cells (faceLabel's ids if it is #F long), which keep the identity.
std::vector<int> weight_unknowns(const std::vector<DualEdge>& duals,
  const std::vector<char>& activeFace,
  const std::vector<int>& freeIndex,
  int numFree,
  const std::vector<long long>& faceLabel,
  int& numUnknowns,
  Report& report)
{
  const int numFaces = static_cast<int>(freeIndex.size());
  std::vector<int> parent;
  const std::vector<char> rootAnchored = anchored_free_faces(duals, activeFace, freeIndex, numFree, parent);
  std::vector<int> unknown(numFaces, -1);
  std::vector<int> unanchoredSize(numFree, 0), unanchoredFirst(numFree, -1);
  numUnknowns = 0;
  for (int f = 0; f < numFaces; ++f)
  {
    if (freeIndex[f] < 0)
    {
      continue;
    }
    const int root = find_root(parent, freeIndex[f]);
    if (rootAnchored[root])
    {
      unknown[f] = numUnknowns++;
    }
    else if (unanchoredSize[root]++ == 0)
    {
      unanchoredFirst[root] = f;
    }
  }
  IdSample unanchored;
  std::size_t unanchoredFaces = 0;
  for (int r = 0; r < numFree; ++r)
  {
    if (unanchoredSize[r] > 0)
    {
      const int f = unanchoredFirst[r];
      unanchored.add(faceLabel.size() == static_cast<size_t>(numFaces) ? faceLabel[f] : static_cast<long long>(f));
      unanchoredFaces += static_cast<std::size_t>(unanchoredSize[r]);
    }
  }
  if (!unanchored.empty())
  {
    report.warnings.push_back(cat(unanchored.count,
      unanchored.count == 1 ? " dual-graph component" : " dual-graph components",
      " without an anchor (",
      unanchoredFaces,
      " faces; the first cell of each: ",
      unanchored.ids(),
      unanchored.count == 1 ? ") keeps the identity transform" : ") keep the identity transform"));
  }
  return unknown;
}

/// The lower triangle of the bending-weighted dual-graph Laplacian on the unknowns, and rhs
/// (#unknowns by k) the stiffness of each unknown's dual edges to each anchor. The field is
/// divided by its largest value over the active dual edges: the weights do not change, and the
/// row sums stay finite for stiffness near the largest double.
SparseMatrix weight_laplacian(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& bending,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace,
  const std::vector<int>& unknown,
  int numUnknowns,
  Eigen::MatrixXd& rhs)
{
  const auto activeEdge = [&](const DualEdge& e)
  { return is_active(activeFace, e.face[0]) && is_active(activeFace, e.face[1]); };
  double largest = 0.0;
  for (size_t d = 0; d < duals.size(); ++d)
  {
    if (activeEdge(duals[d]))
    {
      largest = std::max(largest, bending[static_cast<Eigen::Index>(d)]);
    }
  }
  const double unit = largest > 0.0 ? largest : 1.0; // divide: 1 / DBL_MAX is denormal
  const auto pairs = [&](const auto& emit)
  {
    for (const DualEdge& e : duals)
    {
      const int i0 = unknown[e.face[0]], i1 = unknown[e.face[1]];
      if (activeEdge(e) && i0 >= 0 && i1 >= 0 && i0 != i1)
      {
        emit(std::max(i0, i1), std::min(i0, i1));
      }
    }
  };
  rhs = Eigen::MatrixXd::Zero(numUnknowns, numAnchors);
  const auto values = [&](const auto& add)
  {
    for (size_t d = 0; d < duals.size(); ++d)
    {
      const DualEdge& e = duals[d];
      if (!activeEdge(e))
      {
        continue;
      }
      const int i0 = unknown[e.face[0]], i1 = unknown[e.face[1]];
      const double w = bending[static_cast<Eigen::Index>(d)] / unit;
      if (i0 >= 0 && i1 >= 0)
      {
        add(i0, i0, w);
        add(i1, i1, w);
        add(std::max(i0, i1), std::min(i0, i1), -w);
      }
      else if (i0 >= 0)
      {
        add(i0, i0, w);
        rhs(i0, anchorOfFace[e.face[1]]) += w;
      }
      else if (i1 >= 0)
      {
        add(i1, i1, w);
        rhs(i1, anchorOfFace[e.face[0]]) += w;
      }
    }
  };
  return assemble_lower(numUnknowns, pairs, values);
}

/// The solution of L x = rhs by the factored solver (SparseSPDSolver::solveRefined: one step
/// of iterative refinement on a double factor). With uniform stiffness the Laplacian's entries
/// are small integers, which an LDL^T factorization happens to treat more exactly than the
/// LL^T one of the built-in solver (measured on a 60k-face torus: 1e-11 against 1e-13 from the
/// exact weights); one step gives back more than the difference (5e-14) for one more
/// back-substitution. The columns go in groups of three, the width of the solver's fused
/// back-substitution (which runs its subtrees in parallel); with more than one group, the
/// groups concurrently. The groups do not depend on the thread count, and every column's
/// arithmetic is that of its group's solve. Returns false (the solver's error()) if a
/// fallback factorization failed.
bool refined_solve_columns(SparseSPDSolver& solver, const SparseMatrix& L, Eigen::MatrixXd& rhs)
{
  const Eigen::Index k = rhs.cols(), groups = (k + 2) / 3;
  if (!solver.concurrentSolves() || solver.singlePrecision() || chunk_count(groups, 1) <= 1)
  {
    return solver.solveRefined(L, rhs);
  }
  parallel_chunks(groups,
    1,
    [&](int, Eigen::Index first, Eigen::Index last)
    {
      const Eigen::Index begin = 3 * first, count = std::min(k, 3 * last) - begin;
      Eigen::MatrixXd group = rhs.middleCols(begin, count);
      solver.solveRefined(L, group);
      rhs.middleCols(begin, count) = group;
    });
  return true;
}

/// The message of a failed factorization of field `field` (0-based) of `numFields`.
std::string laplacian_error(int field, int numFields, const std::string& error)
{
  return (numFields > 1 ? cat("blend-weight Laplacian of stiffness field ", field + 1, ": ")
                        : std::string("blend-weight Laplacian: ")) +
         error;
}
} // namespace

Report blend_weights(int numFaces,
  const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& bending,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace,
  const std::vector<long long>& faceLabel,
  Weights& W,
  const ProgressFunction& progress,
  BlendSolveCounts* counts)
{
  std::vector<Weights> fieldW;
  const Report report = blend_weights(
    numFaces, duals, { bending }, anchorOfFace, numAnchors, activeFace, faceLabel, fieldW, progress, counts);
  if (report.ok)
  {
    W = std::move(fieldW[0]);
  }
  return report;
}

Report analyze_blend_weights(int numFaces,
  const std::vector<DualEdge>& duals,
  const std::vector<Eigen::Ref<const Eigen::VectorXd>>& bendings,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace,
  const std::vector<long long>& faceLabel,
  BlendWeightSystem& S,
  BlendSolveCounts* counts)
{
  Report report;
  const int numFields = static_cast<int>(bendings.size());
  std::vector<int> freeIndex;
  const int numFree = index_free_faces(numFaces, anchorOfFace, activeFace, freeIndex);
  S = BlendWeightSystem();
  // Without a solve, the weights now; with one, after it (not during the solve, which holds
  // its own n by k buffers).
  const auto known = [&]()
  { S.W.assign(static_cast<size_t>(numFields), anchor_weights(numFaces, anchorOfFace, numAnchors, activeFace)); };
  if (numFree == 0 || numFields == 0)
  {
    known();
    return report;
  }
  S.unknown = weight_unknowns(duals, activeFace, freeIndex, numFree, faceLabel, S.numUnknowns, report);
  if (S.numUnknowns == 0)
  {
    known();
    return report;
  }
  // Every field's Laplacian has the pattern of the dual graph on the unknowns: one symbolic
  // analysis, then one numeric factorization per field.
  S.firstL =
    weight_laplacian(duals, bendings[0], anchorOfFace, numAnchors, activeFace, S.unknown, S.numUnknowns, S.firstRhs);
  // Solved only through solveRefined: a distributed solver may keep this factor in single
  // precision, half its memory on the ranks (README, Distributed solve).
  S.solver.allowSinglePrecision(true);
  if (!S.solver.analyzePattern(S.firstL))
  {
    return report.fail(laplacian_error(0, numFields, S.solver.error()));
  }
  if (counts)
  {
    counts->analyses += S.solver.analysisCount();
  }
  return report;
}

Report solve_blend_weights(const std::vector<DualEdge>& duals,
  const std::vector<Eigen::Ref<const Eigen::VectorXd>>& bendings,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace,
  BlendWeightSystem& S,
  const ProgressFunction& progress,
  BlendSolveCounts* counts)
{
  Report report;
  const int numFields = static_cast<int>(bendings.size());
  if (S.numUnknowns == 0)
  {
    return report;
  }
  const auto aborted = [&](double fraction) { return progress && !progress(fraction); };
  const int numFaces = static_cast<int>(S.unknown.size());
  for (int c = 0; c < numFields; ++c)
  {
    const auto fraction = [&](double f) { return (c + f) / numFields; };
    Eigen::MatrixXd rhs;
    SparseMatrix L;
    if (c == 0)
    {
      L = std::move(S.firstL);
      rhs = std::move(S.firstRhs);
    }
    else
    {
      L = weight_laplacian(
        duals, bendings[static_cast<size_t>(c)], anchorOfFace, numAnchors, activeFace, S.unknown, S.numUnknowns, rhs);
    }
    if (aborted(fraction(0.2)))
    {
      report.aborted = true;
      return report.fail("aborted");
    }
    if (!S.solver.factorizeNumeric(L))
    {
      return report.fail(laplacian_error(c, numFields, S.solver.error()));
    }
    if (aborted(fraction(0.7)))
    {
      report.aborted = true;
      return report.fail("aborted");
    }
    if (!refined_solve_columns(S.solver, L, rhs))
    {
      return report.fail(laplacian_error(c, numFields, S.solver.error()));
    }
    // The Laplacian, and after the last field the factor, are done with: freed before the
    // weights are built.
    L = SparseMatrix();
    if (c == numFields - 1)
    {
      if (counts)
      {
        counts->numericFactorizations += S.solver.numericFactorizationCount();
      }
      S.solver = SparseSPDSolver();
    }
    Weights Wc = anchor_weights(numFaces, anchorOfFace, numAnchors, activeFace);
    for (int f = 0; f < numFaces; ++f)
    {
      if (S.unknown[f] >= 0)
      {
        Wc.row(f) = rhs.row(S.unknown[f]);
      }
    }
    S.W.push_back(std::move(Wc));
  }
  return report;
}

Report blend_weights(int numFaces,
  const std::vector<DualEdge>& duals,
  const std::vector<Eigen::Ref<const Eigen::VectorXd>>& bendings,
  const Eigen::Ref<const Eigen::VectorXi>& anchorOfFace,
  int numAnchors,
  const std::vector<char>& activeFace,
  const std::vector<long long>& faceLabel,
  std::vector<Weights>& fieldW,
  const ProgressFunction& progress,
  BlendSolveCounts* counts)
{
  BlendWeightSystem S;
  Report report =
    analyze_blend_weights(numFaces, duals, bendings, anchorOfFace, numAnchors, activeFace, faceLabel, S, counts);
  if (report.ok)
  {
    const Report solved =
      solve_blend_weights(duals, bendings, anchorOfFace, numAnchors, activeFace, S, progress, counts);
    if (!solved.ok)
    {
      report.aborted = solved.aborted;
      report.fail(solved.error);
    }
  }
  if (report.ok)
  {
    fieldW = std::move(S.W);
  }
  return report;
}
} // namespace mdcore
