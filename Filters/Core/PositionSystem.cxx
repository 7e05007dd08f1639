#include "MaterialDeformer.h"
#include "Messages.h"
#include "UnionFind.h"

#include "SparseAssembly.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>

// Step 2 of MaterialDeformer::prepare (docs/method.md, Step 2): which points are unknowns, which
// are fixed and how, the normal matrix of the position system and its factorization.
namespace mdcore
{
namespace
{
/// The divisor of the shear stiffness psi: its largest value over the energy faces (1 if none
/// is positive). Positions do not change when psi is scaled (both sides of the normal
/// equations scale); the scaled values keep the sums finite for stiffness near the largest
/// double.
double shear_unit(const DeformProblem& P, const std::vector<int>& energyFace)
{
  double largestShear = 0.0;
  for (const int f : energyFace)
  {
    largestShear = std::max(largestShear, P.shear[f]);
  }
  return largestShear > 0.0 ? largestShear : 1.0;
}

/// Face f's rows g1, g2 of E+ = (E^T E)^-1 E^T, E = [b - a, c - a] at rest: the gradients of
/// the hat functions of its points b and c.
Eigen::Matrix<double, 2, 3> hat_gradient_rows(const DeformProblem& P, int f)
{
  Eigen::Matrix<double, 3, 2> E;
  E.col(0) = (P.rest.row(P.faces(f, 1)) - P.rest.row(P.faces(f, 0))).transpose();
  E.col(1) = (P.rest.row(P.faces(f, 2)) - P.rest.row(P.faces(f, 0))).transpose();
  return (E.transpose() * E).inverse() * E.transpose();
}

// Step 2's normal matrix: per energy face, K = psi B B^T with B the hat-function gradients
// of its points (rows of E+ and minus their sum), psi in units of shearUnit. Returns the
// free-by-free lower triangle; LFixed (if given) gets the free-by-fixed block, gradient (if
// given) the psi-scaled rows g1, g2 of E+ as six planes of #energy faces (g1x, g1y, g1z, g2x,
// g2y, g2z).
SparseMatrix assemble_normal_matrix(const DeformProblem& P,
  const std::vector<int>& energyFace,
  const std::vector<int>& unknown,
  int numFree,
  const std::vector<int>& fixedColumn,
  double shearUnit,
  SparseMatrix* LFixed,
  std::vector<double>* gradient)
{
  const size_t numEnergy = energyFace.size();
  if (gradient)
  {
    gradient->resize(6 * numEnergy);
  }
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
      const Eigen::Matrix<double, 2, 3> pinv = hat_gradient_rows(P, f);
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

/// The distinct points of each anchor's faces inside the region, sorted.
std::vector<std::vector<int>> anchor_point_sets(const DeformProblem& P)
{
  std::vector<std::vector<int>> anchorPoints(P.numAnchors);
  std::vector<int> seen(P.num_points(), -1);
  for (int f = 0; f < P.num_faces(); ++f)
  {
    const int a = P.anchorOfFace[f];
    if (a < 0 || !P.active(f))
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
  return anchorPoints;
}

/// The mean rest position of each point set (zero for an empty one).
std::vector<Eigen::Vector3d> rest_centroids(const Points& rest, const std::vector<std::vector<int>>& sets)
{
  std::vector<Eigen::Vector3d> centroid(sets.size(), Eigen::Vector3d::Zero());
  for (size_t a = 0; a < sets.size(); ++a)
  {
    for (int p : sets[a])
    {
      centroid[a] += rest.row(p).transpose();
    }
    if (!sets[a].empty())
    {
      centroid[a] /= static_cast<double>(sets[a].size());
    }
  }
  return centroid;
}

/// Union-find parents of the points: two points share a root iff energy faces connect them.
std::vector<int> energy_components(const DeformProblem& P, const std::vector<int>& energyFace)
{
  std::vector<int> parent(P.num_points());
  std::iota(parent.begin(), parent.end(), 0);
  for (int f : energyFace)
  {
    const int r0 = find_root(parent, P.faces(f, 0));
    parent[find_root(parent, P.faces(f, 1))] = r0;
    parent[find_root(parent, P.faces(f, 2))] = r0;
  }
  return parent;
}

/// The energy face of smallest height / longest edge (-1 if none), with that ratio: the likely
/// culprit of a failed factorization, since a face's stiffness grows like 1 / height^2.
int thinnest_face(const DeformProblem& P, const std::vector<int>& energyFace, double& thinnest)
{
  thinnest = INFINITY;
  int thinFace = -1;
  for (const int f : energyFace)
  {
    const Eigen::Vector3d a = P.rest.row(P.faces(f, 0)), b = P.rest.row(P.faces(f, 1)), c = P.rest.row(P.faces(f, 2));
    const double longest2 = std::max({ (b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm() });
    const double ratio = (b - a).cross(c - a).norm() / longest2; // height / longest edge
    if (ratio < thinnest)
    {
      thinnest = ratio;
      thinFace = f;
    }
  }
  return thinFace;
}

/// The position system's failure `why`, naming the thinnest energy face if it is a needle
/// (height / longest edge below 1e-6), the usual cause.
std::string position_system_error(const DeformProblem& P, const std::vector<int>& energyFace, const std::string& why)
{
  double thinnest = INFINITY;
  const int thinFace = thinnest_face(P, energyFace, thinnest);
  return "position system: " + why +
         (thinFace >= 0 && thinnest < 1e-6
             ? cat("; the thinnest face is cell ",
                 P.face_label(thinFace),
                 " (height / longest edge ",
                 thinnest,
                 "): needle faces make the system too ill-conditioned, collapse or remove them")
             : std::string());
}
} // namespace

Report MaterialDeformer::analyze_positions()
{
  Report report;
  this->find_energy_faces(report);
  this->assign_point_roles();
  const std::vector<std::vector<int>> anchorPoints = anchor_point_sets(this->Problem);
  this->AnchorCentroid = rest_centroids(this->Problem.rest, anchorPoints);
  this->pin_points(anchorPoints, report);
  this->carry_degenerate_only_points(report);
  this->fix_gauges(anchorPoints, report);
  this->assemble_position_system(report);
  return report;
}

Report MaterialDeformer::factor_positions(const std::function<bool(double)>& step)
{
  Report report;
  const DeformProblem& P = this->Problem;
  const SparseMatrix L = std::move(this->PositionMatrix);
  this->PositionMatrix = SparseMatrix();
  if (L.rows() > 0 && !this->Solver.factorizeNumeric(L))
  {
    return report.fail(position_system_error(P, this->EnergyFace, this->Solver.error()));
  }
  this->Stats.freePoints = static_cast<Eigen::Index>(this->FreePoint.size());
  this->Stats.freeFaces = 0;
  for (int f = 0; f < P.num_faces(); ++f)
  {
    this->Stats.freeFaces += (P.active(f) && P.anchorOfFace[f] < 0) ? 1 : 0;
  }
  this->Stats.factorNonZeros = this->Solver.factorNonZeros();
  if (!step(1.0))
  {
    report.aborted = true;
    return report.fail("aborted");
  }
  return report;
}

void MaterialDeformer::find_energy_faces(Report& report)
{
  const DeformProblem& P = this->Problem;
  const int m = P.num_faces();
  const std::vector<char> positiveArea = positive_area_faces(P.rest, P.faces);
  this->Degenerate.assign(m, 0);
  this->EnergyFace.clear();
  int numDegenerate = 0, firstDegenerate = -1;
  for (int f = 0; f < m; ++f)
  {
    if (!positiveArea[f])
    {
      this->Degenerate[f] = 1;
      if (P.active(f) && numDegenerate++ == 0)
      {
        firstDegenerate = f;
      }
    }
    else if (P.active(f))
    {
      this->EnergyFace.push_back(f);
    }
  }
  this->Stats.degenerateFaces = numDegenerate;
  if (numDegenerate > 0)
  {
    report.warnings.push_back(cat(numDegenerate,
      " degenerate (zero-area) faces, the first is cell ",
      P.face_label(firstDegenerate),
      ", are left out of the position solve"));
  }
}

void MaterialDeformer::assign_point_roles()
{
  const DeformProblem& P = this->Problem;
  const int n = P.num_points();
  std::vector<char> usedByActive(n, 0), usedByInactive(n, 0);
  for (int f = 0; f < P.num_faces(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      (P.active(f) ? usedByActive : usedByInactive)[P.faces(f, c)] = 1;
    }
  }
  this->PointFix.assign(n, Fix::Unused);
  for (int p = 0; p < n; ++p)
  {
    if (usedByActive[p])
    {
      this->PointFix[p] = usedByInactive[p] ? Fix::Rest : Fix::Free;
    }
  }
}

void MaterialDeformer::pin_points(const std::vector<std::vector<int>>& anchorPoints, Report& report)
{
  const DeformProblem& P = this->Problem;
  const int n = P.num_points();
  std::vector<std::vector<int>> owners(n);
  int boundaryPinned = 0, firstBoundaryPinned = -1;
  for (int a = 0; a < P.numAnchors; ++a)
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

void MaterialDeformer::carry_degenerate_only_points(Report& report)
{
  // No energy term holds such a point: it follows the nearest face of positive area around it
  // (attach_to_nearest_faces).
  const DeformProblem& P = this->Problem;
  const int n = P.num_points(), m = P.num_faces();
  this->Carried.clear();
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
  if (degenerateOnly.empty())
  {
    return;
  }
  for (int f = 0; f < m; ++f)
  {
    walkable[f] = P.active(f) ? 1 : 0;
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

void MaterialDeformer::fix_gauges(const std::vector<std::vector<int>>& anchorPoints, Report& report)
{
  const DeformProblem& P = this->Problem;
  const int n = P.num_points();
  std::vector<int> parent = energy_components(P, this->EnergyFace);
  std::vector<char> rootFixed(n, 0);
  for (int p = 0; p < n; ++p)
  {
    if (this->PointFix[p] != Fix::Unused && this->PointFix[p] != Fix::Free)
    {
      rootFixed[find_root(parent, p)] = 1;
    }
  }
  // The lowest-numbered anchor with a free point in a component claims its gauge.
  this->Gauges.clear();
  std::vector<int> rootGauge(n, -1);
  for (int a = 0; a < P.numAnchors; ++a)
  {
    for (int p : anchorPoints[a])
    {
      const int r = find_root(parent, p);
      if (this->PointFix[p] == Fix::Free && !rootFixed[r] && rootGauge[r] < 0)
      {
        rootGauge[r] = static_cast<int>(this->Gauges.size());
        this->Gauges.push_back(Gauge{ {}, {}, Eigen::Vector3d::Zero() });
        // The claiming anchor's free points in the component (in anchorPoints order) hold its centroid.
        for (int q : anchorPoints[a])
        {
          if (this->PointFix[q] == Fix::Free && find_root(parent, q) == r)
          {
            this->Gauges.back().anchorPoints.push_back(q);
            this->Gauges.back().restCentroid += P.rest.row(q).transpose();
          }
        }
        this->Gauges.back().restCentroid /= static_cast<double>(this->Gauges.back().anchorPoints.size());
      }
    }
  }
  IdSample unanchored; // the first point of each component
  std::size_t unanchoredPoints = 0;
  std::vector<char> named(n, 0);
  for (int p = 0; p < n; ++p)
  {
    const int r = this->PointFix[p] == Fix::Free ? find_root(parent, p) : -1;
    if (r < 0 || rootFixed[r])
    {
      continue;
    }
    if (rootGauge[r] >= 0)
    {
      this->Gauges[rootGauge[r]].points.push_back(p);
      continue;
    }
    if (!named[r])
    {
      named[r] = 1;
      unanchored.add(P.point_label(p));
    }
    ++unanchoredPoints;
    this->PointFix[p] = Fix::Rest;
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
  // One Dirichlet point per gauge removes the translation null space; the gauge shift after
  // the solve then puts the anchor's centroid back at c.
  for (Gauge& g : this->Gauges)
  {
    this->PointFix[g.anchorPoints.front()] = Fix::Rest;
  }
}

bool MaterialDeformer::assemble_position_system(Report& report)
{
  const DeformProblem& P = this->Problem;
  const int n = P.num_points();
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
  this->Solver = SparseSPDSolver();
  // A distributed solve (Mumps) takes far longer than computing the planes per update, and
  // rank 0, which holds the gathered mesh, is the rank whose memory counts (README,
  // Distributed solve): 60 MB at 1M faces.
  this->StoreEnergyPlanes = this->Solver.concurrentSolves();
  this->ShearUnit = shear_unit(P, this->EnergyFace);
  this->Gradient = std::vector<double>(); // clear() would keep a previous preparation's memory
  this->EnergyUnknown = std::vector<int>();
  SparseMatrix L = assemble_normal_matrix(P,
    this->EnergyFace,
    this->Unknown,
    numFree,
    fixedColumn,
    this->ShearUnit,
    &this->LFixed,
    this->StoreEnergyPlanes ? &this->Gradient : nullptr);
  if (this->StoreEnergyPlanes)
  {
    this->EnergyUnknown.resize(3 * this->EnergyFace.size());
    for (size_t e = 0; e < this->EnergyFace.size(); ++e)
    {
      for (int c = 0; c < 3; ++c)
      {
        this->EnergyUnknown[3 * e + c] = this->Unknown[P.faces(this->EnergyFace[e], c)];
      }
    }
  }
  this->Scratch.rhs.resize(numFree, 3);
  if (numFree == 0)
  {
    return true;
  }
  if (this->Solver.analyzePattern(L))
  {
    this->PositionMatrix = std::move(L);
    return true;
  }
  report.fail(position_system_error(P, this->EnergyFace, this->Solver.error()));
  return false;
}

SparseMatrix MaterialDeformer::positionMatrix() const
{
  if (!this->IsPrepared)
  {
    return SparseMatrix(
      static_cast<Eigen::Index>(this->FreePoint.size()), static_cast<Eigen::Index>(this->FreePoint.size()));
  }
  return assemble_normal_matrix(this->Problem,
    this->EnergyFace,
    this->Unknown,
    static_cast<int>(this->FreePoint.size()),
    {},
    this->ShearUnit,
    nullptr,
    nullptr);
}

void MaterialDeformer::energy_block(int e0, int count, EnergyBlock& block) const
{
  const int numEnergy = static_cast<int>(this->EnergyFace.size());
  if (this->StoreEnergyPlanes)
  {
    for (int i = 0; i < 6; ++i)
    {
      block.gradient[i] = this->Gradient.data() + static_cast<size_t>(i) * numEnergy + e0;
    }
    block.unknowns = this->EnergyUnknown.data() + 3 * static_cast<size_t>(e0);
    return;
  }
  // The same arithmetic as assemble_normal_matrix's planes: the same bits.
  const DeformProblem& P = this->Problem;
  for (int j = 0; j < count; ++j)
  {
    const int f = this->EnergyFace[static_cast<size_t>(e0 + j)];
    const Eigen::Matrix<double, 2, 3> pinv = hat_gradient_rows(P, f);
    for (int row = 0; row < 2; ++row)
    {
      for (int c = 0; c < 3; ++c)
      {
        block.computedGradient[3 * row + c][j] = P.shear[f] / this->ShearUnit * pinv(row, c);
      }
    }
    for (int c = 0; c < 3; ++c)
    {
      block.computedUnknowns[3 * j + c] = this->Unknown[P.faces(f, c)];
    }
  }
  for (int i = 0; i < 6; ++i)
  {
    block.gradient[i] = block.computedGradient[i];
  }
  block.unknowns = block.computedUnknowns;
}
} // namespace mdcore
