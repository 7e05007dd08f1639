#include "MaterialDeformer.h"
#include "Messages.h"
#include "UnionFind.h"

#include "SparseAssembly.h"
#include "Stiffness.h"
#include "SupernodalKernels.h"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <numeric>
#include <sstream>
#include <thread>

namespace mdcore
{
namespace
{

// Step 2's normal matrix: per energy face, K = psi B B^T with B the hat-function gradients
// of its points (rows of E+ and minus their sum). Returns the free-by-free lower triangle;
// LFixed (if given) gets the free-by-fixed block, gradient (if given) the psi-scaled rows g1,
// g2 of E+ as six planes of #energy faces (g1x, g1y, g1z, g2x, g2y, g2z).
SparseMatrix assemble_normal_matrix(const DeformProblem& P,
  const std::vector<int>& energyFace,
  const std::vector<int>& unknown,
  int numFree,
  const std::vector<int>& fixedColumn,
  SparseMatrix* LFixed,
  std::vector<double>* gradient)
{
  const size_t numEnergy = energyFace.size();
  if (gradient)
  {
    gradient->resize(6 * numEnergy);
  }
  // Positions do not change when psi is scaled (both sides of the normal equations scale);
  // dividing by the largest value keeps the sums finite for stiffness near the largest double.
  double largestShear = 0.0;
  for (const int f : energyFace)
  {
    largestShear = std::max(largestShear, P.shear[f]);
  }
  const double shearUnit = largestShear > 0.0 ? largestShear : 1.0;
  const auto pairs = [&](const auto& emit)
  {
    for (const int f : energyFace)
    {
      const int u[3] = { unknown[P.faces(f, 0)], unknown[P.faces(f, 1)], unknown[P.faces(f, 2)] };
      for (int r = 0; r < 3; ++r)
      {
        for (int s = 0; s < 3; ++s)
        {
          if (u[s] >= 0 && u[r] > u[s])
          {
            emit(u[r], u[s]);
          }
        }
      }
    }
  };
  std::vector<Eigen::Triplet<double>> fixedTriplets;
  const auto values = [&](const auto& add)
  {
    for (size_t e = 0; e < energyFace.size(); ++e)
    {
      const int f = energyFace[e];
      Eigen::Matrix<double, 3, 2> E;
      E.col(0) = (P.rest.row(P.faces(f, 1)) - P.rest.row(P.faces(f, 0))).transpose();
      E.col(1) = (P.rest.row(P.faces(f, 2)) - P.rest.row(P.faces(f, 0))).transpose();
      const Eigen::Matrix<double, 2, 3> pinv = (E.transpose() * E).inverse() * E.transpose();
      if (gradient)
      {
        // planes g1x, g1y, g1z, g2x, g2y, g2z
        for (int row = 0; row < 2; ++row)
        {
          for (int c = 0; c < 3; ++c)
          {
            (*gradient)[(3 * row + c) * numEnergy + e] = P.shear[f] / shearUnit * pinv(row, c);
          }
        }
      }
      Eigen::Matrix3d B; // rows: hat-function gradients of the face's points a, b, c
      B.row(0) = -pinv.row(0) - pinv.row(1);
      B.row(1) = pinv.row(0);
      B.row(2) = pinv.row(1);
      const Eigen::Matrix3d K = P.shear[f] / shearUnit * (B * B.transpose());
      for (int r = 0; r < 3; ++r)
      {
        const int ur = unknown[P.faces(f, r)];
        if (ur < 0)
        {
          continue;
        }
        for (int s = 0; s < 3; ++s)
        {
          const int ps = P.faces(f, s);
          const int us = unknown[ps];
          if (us >= 0)
          {
            if (ur >= us)
            {
              add(ur, us, K(r, s));
            }
          }
          else if (LFixed)
          {
            fixedTriplets.emplace_back(ur, fixedColumn[ps], K(r, s));
          }
        }
      }
    }
  };
  SparseMatrix L = assemble_lower(numFree, pairs, values);
  if (LFixed)
  {
    LFixed->setFromTriplets(fixedTriplets.begin(), fixedTriplets.end());
  }
  return L;
}
} // namespace

Report MaterialDeformer::prepare(DeformProblem problem, const ProgressFunction& progress)
{
  Report report;
  this->IsPrepared = false;
  this->PreparationId = 0;
  this->Problem = std::move(problem);
  const DeformProblem& P = this->Problem;
  const int n = static_cast<int>(P.rest.rows());
  const int m = static_cast<int>(P.faces.rows());
  const int k = P.numAnchors;
  const auto label = [&](int f) { return P.faceLabel.empty() ? static_cast<long long>(f) : P.faceLabel[f]; };
  const auto active = [&](int f) { return P.region.empty() || P.region[f] != 0; };
  const auto step = [&](double fraction)
  {
    if (progress && !progress(fraction))
    {
      report.aborted = true;
      report.fail("aborted");
      return false;
    }
    return true;
  };

  // ---- validation: every message names the culprit
  if (m == 0)
  {
    return report.fail("the mesh has no triangles");
  }
  if (k < 1)
  {
    return report.fail("no anchors: select at least one anchor patch");
  }
  // Sizes first: every message below may name a cell through faceLabel.
  if (P.shear.size() != m || P.anchorOfFace.size() != m ||
      static_cast<Eigen::Index>(P.bending.size()) != static_cast<Eigen::Index>(P.duals.size()) ||
      (!P.region.empty() && static_cast<int>(P.region.size()) != m) ||
      (!P.faceLabel.empty() && static_cast<int>(P.faceLabel.size()) != m) ||
      (!P.pointLabel.empty() && static_cast<int>(P.pointLabel.size()) != n) || static_cast<int>(P.pinned.size()) != k)
  {
    return report.fail("internal error: problem arrays have inconsistent sizes");
  }
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (P.faces(f, c) < 0 || P.faces(f, c) >= n)
      {
        return report.fail(cat("cell ", label(f), " uses point ", P.faces(f, c), " beyond the ", n, " points"));
      }
    }
  }
  // Every point, used by a triangle or not: the output copies the unused ones.
  for (int p = 0; p < n; ++p)
  {
    if (!P.rest.row(p).allFinite())
    {
      return report.fail(cat("point ",
        P.point_label(p),
        " has a non-finite coordinate (",
        P.rest(p, 0),
        " ",
        P.rest(p, 1),
        " ",
        P.rest(p, 2),
        "): fix or remove it (every output point must be finite)"));
    }
  }
  {
    // Lengths are squared (areas, the normal matrix) and cubed (volumes): a mesh far outside
    // unit scale overflows or underflows double precision silently.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
    for (int f = 0; f < m; ++f)
    {
      for (int c = 0; c < 3; ++c)
      {
        lo = lo.cwiseMin(P.rest.row(P.faces(f, c)).transpose());
        hi = hi.cwiseMax(P.rest.row(P.faces(f, c)).transpose());
      }
    }
    const double diagonal = (hi - lo).stableNorm();
    if (diagonal == 0.0)
    {
      return report.fail(cat("all the triangles' points coincide (at ",
        lo[0],
        " ",
        lo[1],
        " ",
        lo[2],
        "), e.g. a small mesh far from the origin lost in rounding: nothing to deform"));
    }
    if (!(diagonal >= 1e-50 && diagonal <= 1e50))
    {
      return report.fail(cat("the mesh's size (bounding-box diagonal ",
        diagonal,
        ") is outside 1e-50 to 1e50, where squared and cubed lengths overflow or underflow double "
        "precision: scale the coordinates (e.g. with a Transform filter)"));
    }
  }
  if (Eigen::Index bad = first_invalid_stiffness(P.shear.array()); bad >= 0)
  {
    return report.fail(
      cat("shear stiffness ", P.shear[bad], " of cell ", label(static_cast<int>(bad)), " is not a finite number > 0"));
  }
  if (!P.axisBending.empty() && P.axisBending.size() != 3)
  {
    return report.fail("internal error: anisotropic bending needs three fields");
  }
  // The isotropic message ("bending stiffness 0 across the edge ...") names the value first;
  // an axis field's says which axis.
  const auto invalidBending = [&](const Eigen::VectorXd& phi, const std::string& what) -> std::string
  {
    const Eigen::Index bad = first_invalid_stiffness(phi.array());
    if (bad < 0)
    {
      return {};
    }
    const DualEdge& e = P.duals[bad];
    return cat(what,
      phi[bad],
      " across the edge (",
      P.point_label(e.point[0]),
      ", ",
      P.point_label(e.point[1]),
      ") of cells ",
      label(e.face[0]),
      " and ",
      label(e.face[1]),
      " is not a finite number > 0");
  };
  for (size_t c = 0; c < P.axisBending.size(); ++c)
  {
    if (P.axisBending[c].size() != static_cast<Eigen::Index>(P.duals.size()))
    {
      return report.fail("internal error: an anisotropic bending field has the wrong size");
    }
    if (std::string why = invalidBending(P.axisBending[c], cat("bending stiffness about axis ", c + 1, ": "));
        !why.empty())
    {
      return report.fail(why);
    }
  }
  if (std::string why = invalidBending(P.bending, "bending stiffness "); !why.empty())
  {
    return report.fail(why);
  }
  std::vector<int> anchorFaces(k, 0), anchorActiveFaces(k, 0);
  for (int f = 0; f < m; ++f)
  {
    const int a = P.anchorOfFace[f];
    if (a >= k)
    {
      return report.fail(cat("cell ", label(f), " has anchor id ", a, " but only ", k, " anchors are defined"));
    }
    if (a >= 0)
    {
      ++anchorFaces[a];
      anchorActiveFaces[a] += active(f) ? 1 : 0;
    }
  }
  for (int a = 0; a < k; ++a)
  {
    if (anchorFaces[a] == 0)
    {
      return report.fail(cat("anchor ", a, " selects no cells"));
    }
    if (anchorActiveFaces[a] == 0)
    {
      report.warnings.push_back(cat("anchor ", a, " has no cells inside the region of interest: it is ignored"));
    }
  }

  // ---- steps 1 and 2 are independent until deform(): step 1 (blend weights) runs on a
  // second thread while this one does step 2. The progress callback is only ever called from
  // this thread; an abort is passed on to step 1 through a flag.
  if (!step(0.0))
  {
    return report;
  }
  std::atomic<bool> abortRequested{ false };
  std::atomic<double> weightsFraction{ 0.0 };
  double positionsFraction = 0.0;
  bool aborted = false;
  const auto positionsStep = [&](double fraction)
  {
    positionsFraction = fraction;
    if (!aborted && progress && !progress(0.45 * weightsFraction.load() + 0.55 * positionsFraction))
    {
      aborted = true;
      abortRequested = true;
    }
    return !aborted;
  };
#ifdef MDCORE_SERIAL // the fuzz build: one thread, so a run's coverage (and result) is reproducible
  const bool concurrent = false;
#else
  const bool concurrent = std::thread::hardware_concurrency() > 1;
#endif
  BlendSolveCounts weightCounts;
  std::future<Report> weights = std::async(concurrent ? std::launch::async : std::launch::deferred,
    [&]()
    {
      this->AxisW.clear();
      const auto step = [&](double f)
      {
        weightsFraction = f;
        return !abortRequested.load();
      };
      if (P.axisBending.empty())
      {
        return blend_weights(
          m, P.duals, P.bending, P.anchorOfFace, k, P.region, P.faceLabel, this->W, step, &weightCounts);
      }
      // Anisotropic: one weight solve per axis (same graph, one symbolic analysis, other
      // stiffness); the scales blend with the mean weights.
      std::vector<Weights> axisW;
      const Report r = blend_weights(m,
        P.duals,
        { P.axisBending[0], P.axisBending[1], P.axisBending[2] },
        P.anchorOfFace,
        k,
        P.region,
        P.faceLabel,
        axisW,
        step,
        &weightCounts);
      if (!r.ok)
      {
        return r;
      }
      this->W = (axisW[0] + axisW[1] + axisW[2]) / 3.0;
      this->AxisW = std::move(axisW);
      return r;
    });
  Report positions = this->prepare_positions(positionsStep);
  if (concurrent)
  {
    while (weights.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready)
    {
      positionsStep(positionsFraction);
    }
  }
  const Report blendReport = weights.get();
  // The outcome is that of running step 1, then step 2.
  report.warnings.insert(report.warnings.end(), blendReport.warnings.begin(), blendReport.warnings.end());
  if (!blendReport.ok || aborted || positions.aborted)
  {
    report.aborted = blendReport.aborted || aborted || positions.aborted;
    return report.fail(report.aborted ? std::string("aborted") : blendReport.error);
  }
  report.warnings.insert(report.warnings.end(), positions.warnings.begin(), positions.warnings.end());
  if (!positions.ok)
  {
    return report.fail(positions.error);
  }
  // The energy faces' weights, anchor by anchor (deform()'s blend runs over them in order).
  const size_t numEnergy = this->EnergyFace.size();
  const auto planes = [&](const Weights& weights, std::vector<double>& out)
  {
    out.resize(static_cast<size_t>(k) * numEnergy);
    for (int b = 0; b < k; ++b)
    {
      for (size_t e = 0; e < numEnergy; ++e)
      {
        out[b * numEnergy + e] = weights(this->EnergyFace[e], b);
      }
    }
  };
  planes(this->W, this->EnergyWeight);
  for (size_t c = 0; c < 3; ++c)
  {
    if (this->AxisW.empty())
    {
      this->AxisEnergyWeight[c].clear();
    }
    else
    {
      planes(this->AxisW[c], this->AxisEnergyWeight[c]);
    }
  }
  if (!step(1.0))
  {
    return report;
  }
  ++this->Stats.factorizations;
  this->Stats.weightAnalyses = weightCounts.analyses;
  this->Stats.weightFactorizations = weightCounts.numericFactorizations;
  static std::atomic<std::uint64_t> lastPreparation{ 0 };
  this->PreparationId = ++lastPreparation;
  this->IsPrepared = true;
  return report;
}

Report MaterialDeformer::prepare_positions(const std::function<bool(double)>& step)
{
  Report report;
  const DeformProblem& P = this->Problem;
  const int n = static_cast<int>(P.rest.rows());
  const int m = static_cast<int>(P.faces.rows());
  const int k = P.numAnchors;
  const auto label = [&](int f) { return P.faceLabel.empty() ? static_cast<long long>(f) : P.faceLabel[f]; };
  const auto active = [&](int f) { return P.region.empty() || P.region[f] != 0; };

  // ---- step 2 set-up: degenerate faces, point roles, components
  std::vector<char> usedByActive(n, 0), usedByInactive(n, 0);
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      (active(f) ? usedByActive : usedByInactive)[P.faces(f, c)] = 1;
    }
  }
  const std::vector<char> positiveArea = positive_area_faces(P.rest, P.faces);
  this->Degenerate.assign(m, 0);
  this->EnergyFace.clear();
  int numDegenerate = 0, firstDegenerate = -1;
  for (int f = 0; f < m; ++f)
  {
    if (!positiveArea[f])
    {
      this->Degenerate[f] = 1;
      if (active(f) && numDegenerate++ == 0)
      {
        firstDegenerate = f;
      }
    }
    else if (active(f))
    {
      this->EnergyFace.push_back(f);
    }
  }
  this->Stats.degenerateFaces = numDegenerate;
  if (numDegenerate > 0)
  {
    report.warnings.push_back(cat(numDegenerate,
      " degenerate (zero-area) faces, the first is cell ",
      label(firstDegenerate),
      ", are left out of the position solve"));
  }

  this->PointFix.assign(n, Fix::Unused);
  for (int p = 0; p < n; ++p)
  {
    if (usedByActive[p])
    {
      this->PointFix[p] = usedByInactive[p] ? Fix::Rest : Fix::Free;
    }
  }
  // Anchor point sets and rest centroids.
  std::vector<std::vector<int>> anchorPoints(k);
  {
    std::vector<int> seen(n, -1);
    for (int f = 0; f < m; ++f)
    {
      const int a = P.anchorOfFace[f];
      if (a < 0 || !active(f))
      {
        continue;
      }
      for (int c = 0; c < 3; ++c)
      {
        const int p = P.faces(f, c);
        if (seen[p] != a)
        {
          seen[p] = a; // cheap first filter; points shared by anchors are deduped below
          anchorPoints[a].push_back(p);
        }
      }
    }
    for (auto& pts : anchorPoints)
    {
      std::sort(pts.begin(), pts.end());
      pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    }
  }
  this->AnchorCentroid.assign(k, Eigen::Vector3d::Zero());
  for (int a = 0; a < k; ++a)
  {
    for (int p : anchorPoints[a])
    {
      this->AnchorCentroid[a] += P.rest.row(p).transpose();
    }
    if (!anchorPoints[a].empty())
    {
      this->AnchorCentroid[a] /= static_cast<double>(anchorPoints[a].size());
    }
  }
  // Pinned points (CSR: point -> pinned anchors owning it).
  {
    std::vector<std::vector<int>> owners(n);
    int boundaryPinned = 0, firstBoundaryPinned = -1;
    for (int a = 0; a < k; ++a)
    {
      if (!P.pinned[a])
      {
        continue;
      }
      for (int p : anchorPoints[a])
      {
        if (this->PointFix[p] == Fix::Rest)
        {
          if (boundaryPinned++ == 0)
          {
            firstBoundaryPinned = p;
          }
          continue;
        }
        owners[p].push_back(a);
      }
    }
    if (boundaryPinned > 0)
    {
      report.warnings.push_back(cat(boundaryPinned,
        " pinned points on the region boundary (the first is point ",
        P.point_label(firstBoundaryPinned),
        ") keep their rest positions"));
    }
    this->PinnedPoint.clear();
    this->PinnedStart.assign(1, 0);
    this->PinnedAnchor.clear();
    for (int p = 0; p < n; ++p)
    {
      if (!owners[p].empty())
      {
        this->PointFix[p] = Fix::Pinned;
        this->PinnedPoint.push_back(p);
        this->PinnedAnchor.insert(this->PinnedAnchor.end(), owners[p].begin(), owners[p].end());
        this->PinnedStart.push_back(static_cast<int>(this->PinnedAnchor.size()));
      }
    }
  }
  // Free points whose faces all have zero area: no energy term holds them, so each is
  // carried by the nearest face of positive area around it (attach_to_nearest_faces).
  this->Carried.clear();
  {
    std::vector<char> hasEnergy(n, 0), energy(m, 0), walkable(m, 0);
    for (int f : this->EnergyFace)
    {
      energy[f] = 1;
      for (int c = 0; c < 3; ++c)
      {
        hasEnergy[P.faces(f, c)] = 1;
      }
    }
    std::vector<int> degenerateOnly;
    for (int p = 0; p < n; ++p)
    {
      if (this->PointFix[p] == Fix::Free && !hasEnergy[p])
      {
        degenerateOnly.push_back(p);
        this->PointFix[p] = Fix::Unused; // not solved: carried, or left at rest
      }
    }
    if (!degenerateOnly.empty())
    {
      for (int f = 0; f < m; ++f)
      {
        walkable[f] = active(f) ? 1 : 0;
      }
      std::vector<int> unplaced;
      this->Carried = attach_to_nearest_faces(P.rest, P.faces, energy, walkable, degenerateOnly, unplaced);
      IdSample sample, left;
      for (int p : degenerateOnly)
      {
        sample.add(P.point_label(p));
      }
      for (int p : unplaced)
      {
        left.add(P.point_label(p));
      }
      report.warnings.push_back(cat(sample.count,
        sample.count == 1 ? " point lies only on degenerate (zero-area) faces, the first point "
                          : " points lie only on degenerate (zero-area) faces, the first points ",
        sample.ids(),
        ": each moves rigidly with the nearest face of positive area around it",
        left.empty() ? std::string()
                     : cat("; ", left.count, " (the first ", left.ids(), ") have none and keep their rest positions")));
    }
  }
  // Components of the step-2 energy; fix the translation of those without a fixed point.
  this->Gauges.clear();
  {
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    for (int f : this->EnergyFace)
    {
      const int r0 = find_root(parent, P.faces(f, 0));
      parent[find_root(parent, P.faces(f, 1))] = r0;
      parent[find_root(parent, P.faces(f, 2))] = r0;
    }
    std::vector<char> rootFixed(n, 0);
    std::vector<int> rootPoints(n, 0);
    for (int p = 0; p < n; ++p)
    {
      if (this->PointFix[p] == Fix::Free || this->PointFix[p] == Fix::Pinned ||
          (this->PointFix[p] == Fix::Rest && usedByActive[p]))
      {
        const int r = find_root(parent, p);
        ++rootPoints[r];
        if (this->PointFix[p] != Fix::Free)
        {
          rootFixed[r] = 1;
        }
      }
    }
    // The lowest-numbered anchor with a free point in a component claims its gauge.
    std::vector<int> rootGauge(n, -1), gaugeAnchor;
    for (int a = 0; a < k; ++a)
    {
      for (int p : anchorPoints[a])
      {
        const int r = find_root(parent, p);
        if (this->PointFix[p] == Fix::Free && !rootFixed[r] && rootGauge[r] < 0)
        {
          rootGauge[r] = static_cast<int>(this->Gauges.size());
          this->Gauges.push_back(Gauge{ {}, {}, Eigen::Vector3d::Zero() });
          gaugeAnchor.push_back(a);
        }
      }
    }
    for (size_t g = 0; g < this->Gauges.size(); ++g)
    {
      for (int p : anchorPoints[gaugeAnchor[g]])
      {
        if (this->PointFix[p] == Fix::Free && rootGauge[find_root(parent, p)] == static_cast<int>(g))
        {
          this->Gauges[g].anchorPoints.push_back(p);
          this->Gauges[g].restCentroid += P.rest.row(p).transpose();
        }
      }
      this->Gauges[g].restCentroid /= static_cast<double>(this->Gauges[g].anchorPoints.size());
    }
    std::vector<int> unanchoredSize(n, 0);
    IdSample unanchored;
    std::size_t unanchoredPoints = 0;
    for (int p = 0; p < n; ++p)
    {
      if (this->PointFix[p] != Fix::Free)
      {
        continue;
      }
      const int r = find_root(parent, p);
      if (rootFixed[r])
      {
        continue;
      }
      if (rootGauge[r] >= 0)
      {
        this->Gauges[rootGauge[r]].points.push_back(p);
      }
      else
      {
        if (unanchoredSize[r]++ == 0)
        {
          unanchored.add(P.point_label(p));
        }
        ++unanchoredPoints;
        this->PointFix[p] = Fix::Rest;
      }
    }
    if (!unanchored.empty())
    {
      const bool one = unanchored.count == 1;
      report.warnings.push_back(cat(unanchored.count,
        one ? " connected component" : " connected components",
        " with no anchor and no fixed point (",
        unanchoredPoints,
        " points; the first point of each: ",
        unanchored.ids(),
        one ? ") keeps its rest positions" : ") keep their rest positions"));
    }
    // One Dirichlet point per gauge removes the translation null space; the gauge shift
    // after the solve then puts the anchor's centroid back at c.
    for (Gauge& g : this->Gauges)
    {
      this->PointFix[g.anchorPoints.front()] = Fix::Rest;
    }
  }
  if (!step(0.3))
  {
    report.aborted = true;
    return report.fail("aborted");
  }

  // ---- step 2 normal matrix
  this->Unknown.assign(n, -1);
  this->FreePoint.clear();
  this->FixedPoint.clear();
  std::vector<int> fixedColumn(n, -1);
  for (int p = 0; p < n; ++p)
  {
    if (this->PointFix[p] == Fix::Free)
    {
      this->Unknown[p] = static_cast<int>(this->FreePoint.size());
      this->FreePoint.push_back(p);
    }
    else if (this->PointFix[p] != Fix::Unused)
    {
      fixedColumn[p] = static_cast<int>(this->FixedPoint.size());
      this->FixedPoint.push_back(p);
    }
  }
  const int numFree = static_cast<int>(this->FreePoint.size());
  this->LFixed.resize(numFree, static_cast<Eigen::Index>(this->FixedPoint.size()));
  SparseMatrix L =
    assemble_normal_matrix(P, this->EnergyFace, this->Unknown, numFree, fixedColumn, &this->LFixed, &this->Gradient);
  this->EnergyUnknown.resize(3 * this->EnergyFace.size());
  for (size_t e = 0; e < this->EnergyFace.size(); ++e)
  {
    for (int c = 0; c < 3; ++c)
    {
      this->EnergyUnknown[3 * e + c] = this->Unknown[P.faces(this->EnergyFace[e], c)];
    }
  }
  this->Solver = SparseSPDSolver();
  if (numFree > 0)
  {
    if (!step(0.5))
    {
      report.aborted = true;
      return report.fail("aborted");
    }
    if (!this->Solver.factorize(L))
    {
      // Name the likely culprit: the thinnest face (height / longest edge), whose stiffness
      // grows like 1 / height^2.
      double thinnest = INFINITY;
      int thinFace = -1;
      for (const int f : this->EnergyFace)
      {
        const Eigen::Vector3d a = P.rest.row(P.faces(f, 0)), b = P.rest.row(P.faces(f, 1)),
                              c = P.rest.row(P.faces(f, 2));
        const double longest2 = std::max({ (b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm() });
        const double ratio = (b - a).cross(c - a).norm() / longest2; // height / longest edge
        if (ratio < thinnest)
        {
          thinnest = ratio;
          thinFace = f;
        }
      }
      return report.fail("position system: " + this->Solver.error() +
                         (thinFace >= 0 && thinnest < 1e-6
                             ? cat("; the thinnest face is cell ",
                                 label(thinFace),
                                 " (height / longest edge ",
                                 thinnest,
                                 "): needle faces make the system too ill-conditioned, collapse or remove them")
                             : std::string()));
    }
    L = SparseMatrix(); // the factor has its own copy
  }
  this->Rhs.resize(numFree, 3);
  this->Stats.freePoints = numFree;
  this->Stats.freeFaces = 0;
  for (int f = 0; f < m; ++f)
  {
    this->Stats.freeFaces += (active(f) && P.anchorOfFace[f] < 0) ? 1 : 0;
  }
  this->Stats.factorNonZeros = this->Solver.factorNonZeros();
  if (!step(1.0))
  {
    report.aborted = true;
    return report.fail("aborted");
  }
  return report;
}

SparseMatrix MaterialDeformer::positionMatrix() const
{
  if (!this->IsPrepared)
  {
    return SparseMatrix(
      static_cast<Eigen::Index>(this->FreePoint.size()), static_cast<Eigen::Index>(this->FreePoint.size()));
  }
  return assemble_normal_matrix(
    this->Problem, this->EnergyFace, this->Unknown, static_cast<int>(this->FreePoint.size()), {}, nullptr, nullptr);
}

void MaterialDeformer::blend(const std::vector<LogTransform>& anchorLog,
  std::vector<LogTransform>& faceLog,
  const Eigen::Matrix3d& axes) const
{
  const DeformProblem& P = this->Problem;
  const int m = static_cast<int>(P.faces.rows());
  const int k = P.numAnchors;
  faceLog.resize(m);
  for (int f = 0; f < m; ++f)
  {
    const int a = P.anchorOfFace[f];
    if (a >= 0)
    {
      faceLog[f] = anchorLog[a];
      continue;
    }
    const double* w = this->W.data() + static_cast<Eigen::Index>(f) * k;
    LogTransform l;
    for (int b = 0; b < k; ++b)
    {
      l.logScale += w[b] * anchorLog[b].logScale;
      if (this->AxisW.empty())
      {
        l.rotationVector += w[b] * anchorLog[b].rotationVector;
        continue;
      }
      for (int c = 0; c < 3; ++c)
      {
        // Component of the anchor's rotation vector along axis c, blended with that axis' weights.
        l.rotationVector +=
          this->AxisW[c](f, b) * axes.row(c).dot(anchorLog[b].rotationVector) * axes.row(c).transpose();
      }
    }
    faceLog[f] = l;
  }
}

void MaterialDeformer::solve_positions(const std::vector<LogTransform>& faceLog,
  const std::vector<AnchorTransform>& transforms,
  Points& out)
{
  this->solve_positions_with(
    [&](const int* faces, int count, double* rx, double* ry, double* rz, double* logScale)
    {
      for (int i = 0; i < count; ++i)
      {
        const LogTransform& l = faceLog[faces[i]];
        rx[i] = l.rotationVector[0];
        ry[i] = l.rotationVector[1];
        rz[i] = l.rotationVector[2];
        logScale[i] = l.logScale;
      }
    },
    transforms,
    out);
}

template<typename LogOfFace>
void MaterialDeformer::solve_positions_with(const LogOfFace& logOf,
  const std::vector<AnchorTransform>& transforms,
  Points& out)
{
  const DeformProblem& P = this->Problem;
  out = P.rest;
  // Pinned targets: c_a + t_a + T_a (x - c_a), averaged over the pinned anchors owning x.
  std::vector<Eigen::Matrix3d> anchorMatrix(transforms.size());
  for (size_t a = 0; a < transforms.size(); ++a)
  {
    anchorMatrix[a] = this->PinnedPoint.empty() ? Eigen::Matrix3d::Identity() : transform_matrix(transforms[a]);
  }
  for (size_t i = 0; i < this->PinnedPoint.size(); ++i)
  {
    const int p = this->PinnedPoint[i];
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    for (int j = this->PinnedStart[i]; j < this->PinnedStart[i + 1]; ++j)
    {
      const int a = this->PinnedAnchor[j];
      const Eigen::Vector3d& c = this->AnchorCentroid[a];
      target += c + transforms[a].translation + anchorMatrix[a] * (P.rest.row(p).transpose() - c);
    }
    out.row(p) = target.transpose() / static_cast<double>(this->PinnedStart[i + 1] - this->PinnedStart[i]);
  }
  if (this->FreePoint.empty())
  {
    carry_points(P.rest, P.faces, this->Carried, out);
    ++this->Stats.solves;
    return;
  }
  // Right-hand side: sum over faces of psi B_i T_i^T, rows scattered to the face's points.
  // T_i g = s_i (g + a r x g + b r x (r x g)) (Rodrigues on the two gradient rows; the same
  // as exp_transform(faceLog[f]) * g up to rounding, without forming the matrix).
  this->Rhs.setZero();
  double* rhs = this->Rhs.data();
  // A chunk of faces at a time: their log transforms gathered (or blended), then the kernel
  // (whose trigonometry and arithmetic vectorize) adds them to the right-hand side.
  constexpr int Chunk = kernels::FaceChunk;
  alignas(32) double rx[Chunk], ry[Chunk], rz[Chunk], logScale[Chunk];
  const kernels::Table& K = kernels::kernels();
  const int numEnergy = static_cast<int>(this->EnergyFace.size());
  for (int e0 = 0; e0 < numEnergy; e0 += Chunk)
  {
    const int count = std::min(Chunk, numEnergy - e0);
    logOf(this->EnergyFace.data() + e0, count, rx, ry, rz, logScale);
    const double* g = this->Gradient.data() + e0;
    const double* planes[6] = {
      g, g + numEnergy, g + 2 * numEnergy, g + 3 * numEnergy, g + 4 * numEnergy, g + 5 * numEnergy
    };
    K.face_rhs(count, rx, ry, rz, logScale, planes, this->EnergyUnknown.data() + 3 * e0, rhs);
  }
  // Minus the fixed points' columns of the normal matrix times their positions.
  for (Eigen::Index j = 0; j < this->LFixed.outerSize(); ++j)
  {
    const auto x = out.row(this->FixedPoint[j]);
    for (SparseMatrix::InnerIterator it(this->LFixed, j); it; ++it)
    {
      double* row = rhs + 3 * it.row();
      row[0] -= it.value() * x[0];
      row[1] -= it.value() * x[1];
      row[2] -= it.value() * x[2];
    }
  }
  this->Solver.solve3(this->Rhs);
  for (size_t i = 0; i < this->FreePoint.size(); ++i)
  {
    out.row(this->FreePoint[i]) = this->Rhs.row(i);
  }
  // Gauge: the component's lowest-numbered anchor keeps its rest centroid.
  for (const Gauge& g : this->Gauges)
  {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int p : g.anchorPoints)
    {
      centroid += out.row(p).transpose();
    }
    const Eigen::RowVector3d shift =
      (g.restCentroid - centroid / static_cast<double>(g.anchorPoints.size())).transpose();
    for (int p : g.points)
    {
      out.row(p) += shift;
    }
  }
  carry_points(P.rest, P.faces, this->Carried, out);
  ++this->Stats.solves;
}

Report MaterialDeformer::deform(const std::vector<AnchorTransform>& transforms,
  Points& out,
  const Eigen::Matrix3d& axes)
{
  Report report;
  if (!this->IsPrepared)
  {
    return report.fail("internal error: deform() before a successful prepare()");
  }
  const int k = this->Problem.numAnchors;
  if (static_cast<int>(transforms.size()) != k)
  {
    return report.fail(cat("internal error: ", transforms.size(), " transforms for ", k, " anchors"));
  }
  std::vector<LogTransform> anchorLog(k);
  for (int a = 0; a < k; ++a)
  {
    const std::string why = validate_transform(transforms[a]);
    if (!why.empty())
    {
      return report.fail(cat("anchor ", a, ": ", why));
    }
    anchorLog[a] = log_transform(transforms[a]);
  }
  // blend() fused into the right-hand side's loop (no per-face array), from the energy faces'
  // weights. An anchor face's weights are exactly one-hot, so the weighted sum gives exactly
  // its anchor's transform.
  const int numEnergy = static_cast<int>(this->EnergyFace.size());
  const double* weights = this->EnergyWeight.data();
  const bool anisotropic = !this->AxisW.empty();
  this->solve_positions_with(
    [&](const int* faces, int count, double* rx, double* ry, double* rz, double* logScale)
    {
      const Eigen::Index e0 = faces - this->EnergyFace.data();
      for (int i = 0; i < count; ++i)
      {
        rx[i] = ry[i] = rz[i] = logScale[i] = 0.0;
      }
      for (int b = 0; b < k; ++b)
      {
        const double* w = weights + b * static_cast<Eigen::Index>(numEnergy) + e0;
        const LogTransform& l = anchorLog[b];
        if (anisotropic)
        {
          for (int i = 0; i < count; ++i)
          {
            logScale[i] += w[i] * l.logScale;
          }
          for (int c = 0; c < 3; ++c)
          {
            const double* wc = this->AxisEnergyWeight[c].data() + b * static_cast<Eigen::Index>(numEnergy) + e0;
            const Eigen::Vector3d v = axes.row(c).dot(l.rotationVector) * axes.row(c).transpose();
            for (int i = 0; i < count; ++i)
            {
              rx[i] += wc[i] * v[0];
              ry[i] += wc[i] * v[1];
              rz[i] += wc[i] * v[2];
            }
          }
          continue;
        }
        for (int i = 0; i < count; ++i)
        {
          rx[i] += w[i] * l.rotationVector[0];
          ry[i] += w[i] * l.rotationVector[1];
          rz[i] += w[i] * l.rotationVector[2];
          logScale[i] += w[i] * l.logScale;
        }
      }
    },
    transforms,
    out);
  // Valid (finite) transforms can still overflow: a huge translation or scale of a pinned anchor
  // makes the right-hand side inf and the solve NaN. The points the solve wrote must be finite.
  for (const std::vector<int>* written : { &this->PinnedPoint, &this->FreePoint })
  {
    for (const int p : *written)
    {
      if (!out.row(p).allFinite())
      {
        return report.fail(cat("the deformed position of point ",
          this->Problem.point_label(p),
          " is not finite: the transforms overflow double precision (scale or translation too large)"));
      }
    }
  }
  return report;
}
} // namespace mdcore
