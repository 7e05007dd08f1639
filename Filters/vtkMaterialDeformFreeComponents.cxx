// FreeComponents = Follow: the components without an anchor leave the solve and follow the
// anchored surface nearest to them (part of the adapter, vtkMaterialDeformAdapter.h).
#include "vtkMaterialDeformAdapter.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStaticCellLocator.h"

#include "DualGraph.h"
#include "UnionFind.h"

#include <cmath>
#include <numeric>

namespace vtkMaterialDeformDetail
{
namespace
{
/// The vertex components of a problem: the root of every vertex's component (parent, a
/// union-find forest), the root of every face, and which roots have an anchor face in the
/// region.
struct Components
{
  std::vector<int> parent;
  std::vector<int> rootOfFace;
  std::vector<char> anchored;
};

Components FindComponents(const mdcore::DeformProblem& problem)
{
  const mdcore::Faces& faces = problem.faces;
  const int n = static_cast<int>(problem.rest.rows());
  const int m = static_cast<int>(faces.rows());
  Components c;
  c.parent.resize(n);
  std::iota(c.parent.begin(), c.parent.end(), 0);
  for (int f = 0; f < m; ++f)
  {
    const int r = mdcore::find_root(c.parent, faces(f, 0));
    c.parent[mdcore::find_root(c.parent, faces(f, 1))] = r;
    c.parent[mdcore::find_root(c.parent, faces(f, 2))] = r;
  }
  c.rootOfFace.resize(m);
  c.anchored.assign(n, 0);
  for (int f = 0; f < m; ++f)
  {
    const int r = c.rootOfFace[f] = mdcore::find_root(c.parent, faces(f, 0));
    const bool active = problem.region.empty() || problem.region[f] != 0;
    c.anchored[r] |= (problem.anchorOfFace[f] >= 0 && active) ? 1 : 0;
  }
  return c;
}

/// The roots of the components that follow: used by a face, no anchor, every face in the
/// region.
std::vector<int> FollowingRoots(const mdcore::DeformProblem& problem, const Components& c)
{
  const int n = static_cast<int>(problem.rest.rows());
  std::vector<char> keep(n, 0), used(n, 0);
  for (size_t f = 0; f < c.rootOfFace.size(); ++f)
  {
    const int r = c.rootOfFace[f];
    used[r] = 1;
    keep[r] |= (c.anchored[r] || !(problem.region.empty() || problem.region[f] != 0)) ? 1 : 0;
  }
  std::vector<int> roots;
  for (int r = 0; r < n; ++r)
  {
    if (used[r] && !keep[r] && !c.anchored[r])
    {
      roots.push_back(r);
    }
  }
  return roots;
}

/// The faces of positive area in anchored components as a vtkPolyData (vertex ids as point
/// ids) for a cell locator; faceOfCell gets the problem face of every cell.
vtkSmartPointer<vtkPolyData> AnchoredSurface(const mdcore::DeformProblem& problem,
  const Components& c,
  std::vector<int>& faceOfCell)
{
  const mdcore::Faces& faces = problem.faces;
  const std::vector<char> positive = mdcore::positive_area_faces(problem.rest, faces);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(problem.rest.rows());
  std::copy_n(problem.rest.data(), problem.rest.size(), vtkDoubleArray::SafeDownCast(points->GetData())->GetPointer(0));
  vtkNew<vtkCellArray> polys;
  faceOfCell.clear();
  for (int f = 0; f < faces.rows(); ++f)
  {
    if (c.anchored[c.rootOfFace[f]] && positive[f])
    {
      const vtkIdType ids[3] = { faces(f, 0), faces(f, 1), faces(f, 2) };
      polys->InsertNextCell(3, ids);
      faceOfCell.push_back(f);
    }
  }
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->SetPoints(points);
  surface->SetPolys(polys);
  return surface;
}

/// Per following component (slot i of roots): its vertices, and the vertex closest to the
/// surface (ties: the lowest id) with the problem face it is closest to.
void ClosestToSurface(const mdcore::DeformProblem& problem,
  Components& c,
  const std::vector<int>& roots,
  vtkPolyData* surface,
  const std::vector<int>& faceOfCell,
  std::vector<mdcore::Attachment>& attachments,
  std::vector<int>& closestVertex)
{
  const int n = static_cast<int>(problem.rest.rows());
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(surface);
  locator->BuildLocator();
  std::vector<int> slot(n, -1);
  for (size_t i = 0; i < roots.size(); ++i)
  {
    slot[roots[i]] = static_cast<int>(i);
  }
  std::vector<char> vertexUsed(n, 0);
  for (int f = 0; f < problem.faces.rows(); ++f)
  {
    vertexUsed[problem.faces(f, 0)] = vertexUsed[problem.faces(f, 1)] = vertexUsed[problem.faces(f, 2)] = 1;
  }
  std::vector<double> best(roots.size(), INFINITY);
  attachments.assign(roots.size(), mdcore::Attachment());
  closestVertex.assign(roots.size(), -1);
  for (int v = 0; v < n; ++v)
  {
    const int i = vertexUsed[v] ? slot[mdcore::find_root(c.parent, v)] : -1;
    if (i < 0)
    {
      continue;
    }
    attachments[i].points.push_back(v);
    double x[3] = { problem.rest(v, 0), problem.rest(v, 1), problem.rest(v, 2) }, closest[3], distance2;
    vtkIdType cell;
    int subId;
    locator->FindClosestPoint(x, closest, cell, subId, distance2);
    if (cell >= 0 && distance2 < best[i])
    {
      best[i] = distance2;
      closestVertex[i] = v;
      attachments[i].face = faceOfCell[cell];
    }
  }
}

/// Drops the faces of the following components (rootOfFace in `roots`) from the problem and
/// the triangulation, rebuilds the duals; returns the new index of every old face (-1: gone).
std::vector<int> RemoveFollowingFaces(mdcore::DeformProblem& problem,
  Triangulation& tris,
  const Components& c,
  const std::vector<int>& roots)
{
  const int m = static_cast<int>(problem.faces.rows());
  std::vector<char> follows(problem.rest.rows(), 0);
  for (int r : roots)
  {
    follows[r] = 1;
  }
  std::vector<int> newIndex(m, -1);
  int kept = 0;
  for (int f = 0; f < m; ++f)
  {
    if (follows[c.rootOfFace[f]])
    {
      continue;
    }
    const int g = newIndex[f] = kept++;
    tris.faces.row(g) = tris.faces.row(f);
    tris.cellOfTriangle[g] = tris.cellOfTriangle[f];
    problem.anchorOfFace[g] = problem.anchorOfFace[f];
    if (!problem.region.empty())
    {
      problem.region[g] = problem.region[f];
    }
  }
  tris.faces.conservativeResize(kept, 3);
  tris.cellOfTriangle.resize(static_cast<size_t>(kept));
  problem.anchorOfFace.conservativeResize(kept);
  if (!problem.region.empty())
  {
    problem.region.resize(static_cast<size_t>(kept));
  }
  problem.faces = tris.faces;
  problem.faceLabel.assign(tris.cellOfTriangle.begin(), tris.cellOfTriangle.end());
  problem.duals = mdcore::dual_edges(problem.faces, static_cast<int>(problem.rest.rows()));
  return newIndex;
}
} // namespace

std::vector<mdcore::Attachment> SplitFreeComponents(mdcore::DeformProblem& problem,
  Triangulation& tris,
  mdcore::IdSample& followed,
  mdcore::IdSample& stranded)
{
  Components c = FindComponents(problem);
  const std::vector<int> roots = FollowingRoots(problem, c);
  if (roots.empty())
  {
    return {};
  }
  std::vector<long long> firstCell(problem.rest.rows(), -1);
  for (int f = static_cast<int>(c.rootOfFace.size()) - 1; f >= 0; --f)
  {
    firstCell[c.rootOfFace[f]] = tris.cellOfTriangle[f];
  }
  std::vector<int> faceOfCell;
  const vtkSmartPointer<vtkPolyData> surface = AnchoredSurface(problem, c, faceOfCell);
  if (faceOfCell.empty())
  {
    for (int r : roots)
    {
      stranded.add(firstCell[r]);
    }
    return {};
  }
  std::vector<mdcore::Attachment> attachments;
  std::vector<int> closestVertex;
  ClosestToSurface(problem, c, roots, surface, faceOfCell, attachments, closestVertex);
  // Barycentric coordinates on the rest faces, before the faces are renumbered.
  for (size_t i = 0; i < roots.size(); ++i)
  {
    const int f = attachments[i].face;
    const auto corner = [&](int k) { return problem.rest.row(problem.faces(f, k)).transpose(); };
    attachments[i].barycentric = mdcore::closest_point_barycentric(
      problem.rest.row(closestVertex[i]).transpose(), corner(0), corner(1), corner(2));
    followed.add(firstCell[roots[i]]);
  }
  const std::vector<int> newIndex = RemoveFollowingFaces(problem, tris, c, roots);
  for (mdcore::Attachment& a : attachments)
  {
    a.face = newIndex[a.face];
  }
  return attachments;
}
} // namespace vtkMaterialDeformDetail
