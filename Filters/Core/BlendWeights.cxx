#include "BlendWeights.h"
#include "Messages.h"
#include "UnionFind.h"

#include "SparseAssembly.h"

#include <numeric>
#include <sstream>

namespace mdcore
{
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
  Report report;
  const int numFields = static_cast<int>(bendings.size());
  const auto aborted = [&](double fraction) { return progress && !progress(fraction); };
  const auto active = [&](int f) { return activeFace.empty() || activeFace[f] != 0; };
  const auto label = [&](int f)
  { return faceLabel.size() == static_cast<size_t>(numFaces) ? faceLabel[f] : static_cast<long long>(f); };

  Weights W = Weights::Zero(numFaces, numAnchors);
  std::vector<int> freeIndex(numFaces, -1);
  int numFree = 0;
  for (int f = 0; f < numFaces; ++f)
  {
    if (!active(f))
    {
      continue;
    }
    if (anchorOfFace[f] >= 0)
    {
      W(f, anchorOfFace[f]) = 1.0;
    }
    else
    {
      freeIndex[f] = numFree++;
    }
  }
  fieldW.assign(static_cast<size_t>(numFields), W);
  if (numFree == 0 || numFields == 0)
  {
    return report;
  }

  // Components of free faces; a component is solvable iff a dual edge links it to an anchor.
  std::vector<int> parent(numFree);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> touchesAnchor(numFree, 0);
  for (const DualEdge& e : duals)
  {
    const int f0 = e.face[0], f1 = e.face[1];
    if (!active(f0) || !active(f1))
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
  // Renumber: unknowns are the free faces of anchored components.
  std::vector<int> unknown(numFree, -1);
  std::vector<int> unanchoredSize(numFree, 0), unanchoredFirst(numFree, -1);
  int numUnknowns = 0;
  for (int f = 0; f < numFaces; ++f)
  {
    const int i = freeIndex[f];
    if (i < 0)
    {
      continue;
    }
    const int root = find_root(parent, i);
    if (rootAnchored[root])
    {
      unknown[i] = numUnknowns++;
    }
    else
    {
      if (unanchoredSize[root]++ == 0)
      {
        unanchoredFirst[root] = f;
      }
    }
  }
  IdSample unanchored;
  std::size_t unanchoredFaces = 0;
  for (int r = 0; r < numFree; ++r)
  {
    if (unanchoredSize[r] > 0)
    {
      unanchored.add(label(unanchoredFirst[r]));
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
  if (numUnknowns == 0)
  {
    return report;
  }

  const auto unknownOf = [&](int f) { return freeIndex[f] >= 0 ? unknown[freeIndex[f]] : -1; };
  const auto pairs = [&](const auto& emit)
  {
    for (const DualEdge& e : duals)
    {
      if (active(e.face[0]) && active(e.face[1]))
      {
        const int i0 = unknownOf(e.face[0]), i1 = unknownOf(e.face[1]);
        if (i0 >= 0 && i1 >= 0 && i0 != i1)
        {
          emit(std::max(i0, i1), std::min(i0, i1));
        }
      }
    }
  };
  // Every field's Laplacian has the pattern of the dual graph on the unknowns: one symbolic
  // analysis, then one numeric factorization per field.
  SparseSPDSolver solver;
  for (int c = 0; c < numFields; ++c)
  {
    const auto& bending = bendings[static_cast<size_t>(c)];
    const auto fraction = [&](double f) { return (c + f) / numFields; };
    // The weights do not change when a field is scaled; dividing by its largest value keeps
    // the Laplacian's row sums finite for stiffness near the largest double.
    double largest = 0.0;
    for (size_t d = 0; d < duals.size(); ++d)
    {
      if (active(duals[d].face[0]) && active(duals[d].face[1]))
      {
        largest = std::max(largest, bending[static_cast<Eigen::Index>(d)]);
      }
    }
    const double unit = largest > 0.0 ? largest : 1.0; // divide: 1 / DBL_MAX is denormal
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(numUnknowns, numAnchors);
    const auto values = [&](const auto& add)
    {
      for (size_t d = 0; d < duals.size(); ++d)
      {
        const DualEdge& e = duals[d];
        const int f0 = e.face[0], f1 = e.face[1];
        if (!active(f0) || !active(f1))
        {
          continue;
        }
        const int i0 = unknownOf(f0), i1 = unknownOf(f1);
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
          rhs(i0, anchorOfFace[f1]) += w;
        }
        else if (i1 >= 0)
        {
          add(i1, i1, w);
          rhs(i1, anchorOfFace[f0]) += w;
        }
      }
    };
    SparseMatrix L = assemble_lower(numUnknowns, pairs, values);
    if (aborted(fraction(0.2)))
    {
      report.aborted = true;
      return report.fail("aborted");
    }
    if ((c == 0 && !solver.analyzePattern(L)) || !solver.factorizeNumeric(L))
    {
      return report.fail((numFields > 1 ? "blend-weight Laplacian of stiffness field " + std::to_string(c + 1) + ": "
                                        : std::string("blend-weight Laplacian: ")) +
                         solver.error());
    }
    if (aborted(fraction(0.7)))
    {
      report.aborted = true;
      return report.fail("aborted");
    }
    Eigen::MatrixXd x = rhs;
    solver.solve(x);
    // One step of iterative refinement. With uniform stiffness the Laplacian's entries are
    // small integers, which an LDL^T factorization happens to treat more exactly than the LL^T
    // one of the solver (measured on a 60k-face torus: 1e-11 against 1e-13 from the exact
    // weights); one step gives back more than the difference (5e-14) for one more
    // back-substitution.
    rhs -= L.selfadjointView<Eigen::Lower>() * x;
    solver.solve(rhs);
    rhs += x;
    L = SparseMatrix();
    Weights& Wc = fieldW[static_cast<size_t>(c)];
    for (int f = 0; f < numFaces; ++f)
    {
      const int i = freeIndex[f];
      if (i >= 0 && unknown[i] >= 0)
      {
        Wc.row(f) = rhs.row(unknown[i]);
      }
    }
  }
  if (counts)
  {
    counts->analyses += solver.analysisCount();
    counts->numericFactorizations += solver.numericFactorizationCount();
  }
  return report;
}
} // namespace mdcore
