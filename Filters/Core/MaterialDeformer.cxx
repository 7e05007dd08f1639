#include "MaterialDeformer.h"

#include "Stiffness.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace mdcore
{
namespace
{
int find_root(std::vector<int>& parent, int x)
{
  while (parent[x] != x)
  {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

template<typename... Parts>
std::string cat(const Parts&... parts)
{
  std::ostringstream s;
  s.precision(17);
  (s << ... << parts);
  return s.str();
}

// Step 2's normal matrix: per energy face, K = psi B B^T with B the hat-function gradients
// of its points (rows of E+ and minus their sum). L gets the free-by-free lower triangle;
// LFixed (if given) the free-by-fixed block, gradient (if given) the psi-scaled rows of E+.
void assemble_normal_matrix(const DeformProblem& P,
  const std::vector<int>& energyFace,
  const std::vector<int>& unknown,
  const std::vector<int>& fixedColumn,
  SparseMatrix& L,
  SparseMatrix* LFixed,
  std::vector<Eigen::Matrix<double, 2, 3>>* gradient)
{
  if (gradient)
  {
    gradient->resize(energyFace.size());
  }
  std::vector<Eigen::Triplet<double>> freeTriplets, fixedTriplets;
  freeTriplets.reserve(energyFace.size() * 6);
  for (size_t e = 0; e < energyFace.size(); ++e)
  {
    const int f = energyFace[e];
    Eigen::Matrix<double, 3, 2> E;
    E.col(0) = (P.rest.row(P.faces(f, 1)) - P.rest.row(P.faces(f, 0))).transpose();
    E.col(1) = (P.rest.row(P.faces(f, 2)) - P.rest.row(P.faces(f, 0))).transpose();
    const Eigen::Matrix<double, 2, 3> pinv = (E.transpose() * E).inverse() * E.transpose();
    if (gradient)
    {
      (*gradient)[e] = P.shear[f] * pinv;
    }
    Eigen::Matrix3d B; // rows: hat-function gradients of the face's points a, b, c
    B.row(0) = -pinv.row(0) - pinv.row(1);
    B.row(1) = pinv.row(0);
    B.row(2) = pinv.row(1);
    const Eigen::Matrix3d K = P.shear[f] * (B * B.transpose());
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
            freeTriplets.emplace_back(ur, us, K(r, s));
          }
        }
        else if (LFixed)
        {
          fixedTriplets.emplace_back(ur, fixedColumn[ps], K(r, s));
        }
      }
    }
  }
  L.setFromTriplets(freeTriplets.begin(), freeTriplets.end());
  if (LFixed)
  {
    LFixed->setFromTriplets(fixedTriplets.begin(), fixedTriplets.end());
  }
}
} // namespace

Report MaterialDeformer::prepare(DeformProblem problem, const ProgressFunction& progress)
{
  Report report;
  this->IsPrepared = false;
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
  if (P.shear.size() != m || P.anchorOfFace.size() != m ||
      static_cast<Eigen::Index>(P.bending.size()) != static_cast<Eigen::Index>(P.duals.size()) ||
      (!P.region.empty() && static_cast<int>(P.region.size()) != m) || static_cast<int>(P.pinned.size()) != k)
  {
    return report.fail("internal error: problem arrays have inconsistent sizes");
  }
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (!P.rest.row(P.faces(f, c)).allFinite())
      {
        return report.fail(cat("point ", P.faces(f, c), " has a non-finite coordinate"));
      }
    }
  }
  if (Eigen::Index bad = first_invalid_stiffness(P.shear.array()); bad >= 0)
  {
    return report.fail(
      cat("shear stiffness ", P.shear[bad], " of cell ", label(static_cast<int>(bad)), " is not a finite number > 0"));
  }
  if (Eigen::Index bad = first_invalid_stiffness(P.bending.array()); bad >= 0)
  {
    const DualEdge& e = P.duals[bad];
    return report.fail(cat("bending stiffness ",
      P.bending[bad],
      " across the edge (",
      e.point[0],
      ", ",
      e.point[1],
      ") of cells ",
      label(e.face[0]),
      " and ",
      label(e.face[1]),
      " is not a finite number > 0"));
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

  // ---- step 1
  if (!step(0.0))
  {
    return report;
  }
  Report blendReport = blend_weights(m,
    P.duals,
    P.bending,
    P.anchorOfFace,
    k,
    P.region,
    P.faceLabel,
    this->W,
    [&](double f) { return !progress || progress(0.45 * f); });
  report.warnings.insert(report.warnings.end(), blendReport.warnings.begin(), blendReport.warnings.end());
  if (!blendReport.ok)
  {
    report.aborted = blendReport.aborted;
    return report.fail(blendReport.error);
  }
  if (!step(0.45))
  {
    return report;
  }

  // ---- step 2 set-up: degenerate faces, point roles, components
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  std::vector<char> usedByActive(n, 0), usedByInactive(n, 0);
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int p = P.faces(f, c);
      lo = lo.cwiseMin(P.rest.row(p).transpose());
      hi = hi.cwiseMax(P.rest.row(p).transpose());
      (active(f) ? usedByActive : usedByInactive)[p] = 1;
    }
  }
  const double diagonal2 = (hi - lo).squaredNorm();
  this->Degenerate.assign(m, 0);
  this->EnergyFace.clear();
  int numDegenerate = 0, firstDegenerate = -1;
  for (int f = 0; f < m; ++f)
  {
    const Eigen::Vector3d a = P.rest.row(P.faces(f, 0)), b = P.rest.row(P.faces(f, 1)), c = P.rest.row(P.faces(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (!(area > 1e-14 * diagonal2))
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
        firstBoundaryPinned,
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
  // Points of active faces with no energy term.
  {
    std::vector<char> hasEnergy(n, 0);
    for (int f : this->EnergyFace)
    {
      for (int c = 0; c < 3; ++c)
      {
        hasEnergy[P.faces(f, c)] = 1;
      }
    }
    for (int p = 0; p < n; ++p)
    {
      if (this->PointFix[p] == Fix::Free && !hasEnergy[p])
      {
        return report.fail(cat("point ",
          p,
          " is free but all its faces are degenerate (zero area): ",
          "nothing determines its position; remove the degenerate faces or pin the point"));
      }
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
    std::vector<int> unanchoredSize(n, 0), unanchoredFirst(n, -1);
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
          unanchoredFirst[r] = p;
        }
        this->PointFix[p] = Fix::Rest;
      }
    }
    for (int r = 0; r < n; ++r)
    {
      if (unanchoredSize[r] > 0)
      {
        report.warnings.push_back(cat("a connected component of ",
          unanchoredSize[r],
          " points (first point ",
          unanchoredFirst[r],
          ") has no anchor and no fixed point: it keeps its rest positions"));
      }
    }
    // One Dirichlet point per gauge removes the translation null space; the gauge shift
    // after the solve then puts the anchor's centroid back at c.
    for (Gauge& g : this->Gauges)
    {
      this->PointFix[g.anchorPoints.front()] = Fix::Rest;
    }
  }
  if (!step(0.55))
  {
    return report;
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
  SparseMatrix L(numFree, numFree);
  this->LFixed.resize(numFree, static_cast<Eigen::Index>(this->FixedPoint.size()));
  assemble_normal_matrix(P, this->EnergyFace, this->Unknown, fixedColumn, L, &this->LFixed, &this->Gradient);
  this->Solver = SparseSPDSolver();
  if (numFree > 0)
  {
    if (!step(0.65))
    {
      return report;
    }
    if (!this->Solver.factorize(L))
    {
      return report.fail("position system: " + this->Solver.error());
    }
  }
  this->Rhs.resize(numFree, 3);
  this->Stats.freePoints = numFree;
  this->Stats.freeFaces = 0;
  for (int f = 0; f < m; ++f)
  {
    this->Stats.freeFaces += (active(f) && P.anchorOfFace[f] < 0) ? 1 : 0;
  }
  this->Stats.factorNonZeros = this->Solver.factorNonZeros();
  ++this->Stats.factorizations;
  this->IsPrepared = true;
  step(1.0);
  return report;
}

SparseMatrix MaterialDeformer::positionMatrix() const
{
  const int numFree = static_cast<int>(this->FreePoint.size());
  SparseMatrix L(numFree, numFree);
  if (this->IsPrepared)
  {
    assemble_normal_matrix(this->Problem, this->EnergyFace, this->Unknown, {}, L, nullptr, nullptr);
  }
  return L;
}

void MaterialDeformer::blend(const std::vector<LogTransform>& anchorLog, std::vector<LogTransform>& faceLog) const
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
      l.rotationVector += w[b] * anchorLog[b].rotationVector;
    }
    faceLog[f] = l;
  }
}

void MaterialDeformer::solve_positions(const std::vector<LogTransform>& faceLog,
  const std::vector<AnchorTransform>& transforms,
  Points& out)
{
  const DeformProblem& P = this->Problem;
  out = P.rest;
  // Pinned targets: c_a + t_a + T_a (x - c_a), averaged over the pinned anchors owning x.
  for (size_t i = 0; i < this->PinnedPoint.size(); ++i)
  {
    const int p = this->PinnedPoint[i];
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    for (int j = this->PinnedStart[i]; j < this->PinnedStart[i + 1]; ++j)
    {
      const int a = this->PinnedAnchor[j];
      const Eigen::Vector3d& c = this->AnchorCentroid[a];
      target += c + transforms[a].translation + transform_matrix(transforms[a]) * (P.rest.row(p).transpose() - c);
    }
    out.row(p) = target.transpose() / static_cast<double>(this->PinnedStart[i + 1] - this->PinnedStart[i]);
  }
  if (this->FreePoint.empty())
  {
    ++this->Stats.solves;
    return;
  }
  // Right-hand side: sum over faces of psi B_i T_i^T, rows scattered to the face's points.
  this->Rhs.setZero();
  for (size_t e = 0; e < this->EnergyFace.size(); ++e)
  {
    const int f = this->EnergyFace[e];
    const Eigen::Matrix3d T = exp_transform(faceLog[f]);
    const Eigen::Vector3d r1 = T * this->Gradient[e].row(0).transpose();
    const Eigen::Vector3d r2 = T * this->Gradient[e].row(1).transpose();
    const int ua = this->Unknown[P.faces(f, 0)], ub = this->Unknown[P.faces(f, 1)], uc = this->Unknown[P.faces(f, 2)];
    if (ua >= 0)
    {
      this->Rhs.row(ua) -= (r1 + r2).transpose();
    }
    if (ub >= 0)
    {
      this->Rhs.row(ub) += r1.transpose();
    }
    if (uc >= 0)
    {
      this->Rhs.row(uc) += r2.transpose();
    }
  }
  if (!this->FixedPoint.empty())
  {
    Eigen::MatrixX3d fixedValues(this->FixedPoint.size(), 3);
    for (size_t j = 0; j < this->FixedPoint.size(); ++j)
    {
      fixedValues.row(j) = out.row(this->FixedPoint[j]);
    }
    this->Rhs -= this->LFixed * fixedValues;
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
  ++this->Stats.solves;
}

Report MaterialDeformer::deform(const std::vector<AnchorTransform>& transforms, Points& out)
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
  std::vector<LogTransform> faceLog;
  this->blend(anchorLog, faceLog);
  this->solve_positions(faceLog, transforms, out);
  return report;
}
} // namespace mdcore
