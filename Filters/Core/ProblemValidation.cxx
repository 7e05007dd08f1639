#include "ProblemValidation.h"
#include "Messages.h"

#include "Stiffness.h"

#include <cmath>

namespace mdcore
{
namespace
{
/// The array sizes (first: every later message may name a cell through faceLabel) and the
/// face indices. The anisotropic fields' sizes are checked with their values.
std::string check_sizes_and_indices(const DeformProblem& P)
{
  const int n = P.num_points(), m = P.num_faces(), k = P.numAnchors;
  if (P.shear.size() != m || P.anchorOfFace.size() != m ||
      static_cast<Eigen::Index>(P.bending.size()) != static_cast<Eigen::Index>(P.duals.size()) ||
      (!P.region.empty() && static_cast<int>(P.region.size()) != m) ||
      (!P.faceLabel.empty() && static_cast<int>(P.faceLabel.size()) != m) ||
      (!P.pointLabel.empty() && static_cast<int>(P.pointLabel.size()) != n) || static_cast<int>(P.pinned.size()) != k)
  {
    return "internal error: problem arrays have inconsistent sizes";
  }
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (P.faces(f, c) < 0 || P.faces(f, c) >= n)
      {
        return cat("cell ", P.face_label(f), " uses point ", P.faces(f, c), " beyond the ", n, " points");
      }
    }
  }
  return {};
}

/// Every point finite, used by a face or not (the output copies the unused ones), and the
/// faces' bounding box of a size double precision can square and cube.
std::string check_points(const DeformProblem& P)
{
  for (int p = 0; p < P.num_points(); ++p)
  {
    if (!P.rest.row(p).allFinite())
    {
      return cat("point ",
        P.point_label(p),
        " has a non-finite coordinate (",
        P.rest(p, 0),
        " ",
        P.rest(p, 1),
        " ",
        P.rest(p, 2),
        "): fix or remove it (every output point must be finite)");
    }
  }
  // Lengths are squared (areas, the normal matrix) and cubed (volumes): a mesh far outside
  // unit scale overflows or underflows double precision silently.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (int f = 0; f < P.num_faces(); ++f)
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
    return cat("all the triangles' points coincide (at ",
      lo[0],
      " ",
      lo[1],
      " ",
      lo[2],
      "), e.g. a small mesh far from the origin lost in rounding: nothing to deform");
  }
  if (!(diagonal >= 1e-50 && diagonal <= 1e50))
  {
    return cat("the mesh's size (bounding-box diagonal ",
      diagonal,
      ") is outside 1e-50 to 1e50, where squared and cubed lengths overflow or underflow double "
      "precision: scale the coordinates (e.g. with a Transform filter)");
  }
  return {};
}

/// The first bending value of phi that is not a finite number > 0, named by its edge and
/// cells after `what` (the isotropic message names the value first, an axis field's its axis).
std::string check_bending(const DeformProblem& P, const Eigen::VectorXd& phi, const std::string& what)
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
    P.face_label(e.face[0]),
    " and ",
    P.face_label(e.face[1]),
    " is not a finite number > 0");
}

std::string check_stiffness(const DeformProblem& P)
{
  if (Eigen::Index bad = first_invalid_stiffness(P.shear.array()); bad >= 0)
  {
    return cat("shear stiffness ",
      P.shear[bad],
      " of cell ",
      P.face_label(static_cast<int>(bad)),
      " is not a finite number > 0");
  }
  if (!P.axisBending.empty() && P.axisBending.size() != 3)
  {
    return "internal error: anisotropic bending needs three fields";
  }
  for (size_t c = 0; c < P.axisBending.size(); ++c)
  {
    if (P.axisBending[c].size() != static_cast<Eigen::Index>(P.duals.size()))
    {
      return "internal error: an anisotropic bending field has the wrong size";
    }
    if (std::string why = check_bending(P, P.axisBending[c], cat("bending stiffness about axis ", c + 1, ": "));
        !why.empty())
    {
      return why;
    }
  }
  return check_bending(P, P.bending, "bending stiffness ");
}

/// Anchor ids in range and every anchor with a face; a warning for each anchor without a face
/// in the region of interest.
std::string check_anchors(const DeformProblem& P, std::vector<std::string>& warnings)
{
  const int k = P.numAnchors;
  std::vector<int> anchorFaces(k, 0), anchorActiveFaces(k, 0);
  for (int f = 0; f < P.num_faces(); ++f)
  {
    const int a = P.anchorOfFace[f];
    if (a >= k)
    {
      return cat("cell ", P.face_label(f), " has anchor id ", a, " but only ", k, " anchors are defined");
    }
    if (a >= 0)
    {
      ++anchorFaces[a];
      anchorActiveFaces[a] += P.active(f) ? 1 : 0;
    }
  }
  for (int a = 0; a < k; ++a)
  {
    if (anchorFaces[a] == 0)
    {
      return cat("anchor ", a, " selects no cells");
    }
    if (anchorActiveFaces[a] == 0)
    {
      warnings.push_back(cat("anchor ", a, " has no cells inside the region of interest: it is ignored"));
    }
  }
  return {};
}
} // namespace

Report validate_problem(const DeformProblem& P)
{
  Report report;
  if (P.num_faces() == 0)
  {
    return report.fail("the mesh has no triangles");
  }
  if (P.numAnchors < 1)
  {
    return report.fail("no anchors: select at least one anchor patch");
  }
  for (const auto check : { check_sizes_and_indices, check_points, check_stiffness })
  {
    if (std::string why = check(P); !why.empty())
    {
      return report.fail(why);
    }
  }
  if (std::string why = check_anchors(P, report.warnings); !why.empty())
  {
    return report.fail(why);
  }
  return report;
}
} // namespace mdcore
