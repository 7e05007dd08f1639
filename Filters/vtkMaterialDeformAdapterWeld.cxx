// The adapter's weld: triangulation of the input cells, the merge of coincident points into
// the solve's vertices (MergePoints, MergeTolerance), and positions between points and vertices.
#include "vtkMaterialDeformAdapter.h"

#include "vtkAOSDataArrayTemplate.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolygon.h"
#include "vtkSmartPointer.h"
#include "vtkStaticPointLocator.h"
#include "vtkVersionMacros.h" // VTK_VERSION_NUMBER

#include "DualGraph.h"
#include "IdenticalPoints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace vtkMaterialDeformDetail
{
Triangulation Triangulate(vtkPolyData* input)
{
  Triangulation t;
  vtkCellArray* polys = input->GetPolys();
  const vtkIdType polyOffset0 = input->GetNumberOfVerts() + input->GetNumberOfLines();
  if (polys->IsHomogeneous() == 3 && input->GetNumberOfStrips() == 0)
  {
    // Fast path, the common case: an all-triangle mesh is copied straight from the
    // connectivity array.
    const vtkIdType m = polys->GetNumberOfCells();
    t.faces.resize(m, 3);
    mdcore::advise_huge_pages(t.faces.data(), sizeof(int) * static_cast<size_t>(t.faces.size()));
    t.cellOfTriangle.resize(static_cast<size_t>(m));
    const auto copy = [&](const auto* ids)
    {
      for (vtkIdType f = 0; f < m; ++f)
      {
        for (int c = 0; c < 3; ++c)
        {
          t.faces(f, c) = static_cast<int>(ids[3 * f + c]);
        }
        t.cellOfTriangle[f] = polyOffset0 + f;
      }
    };
    if (polys->IsStorage64Bit())
    {
      copy(polys->GetConnectivityArray64()->GetPointer(0));
    }
    else
    {
      copy(polys->GetConnectivityArray32()->GetPointer(0));
    }
    return t;
  }
  std::vector<int> tri;
  tri.reserve(static_cast<size_t>(input->GetNumberOfPolys()) * 3);
  const vtkIdType polyOffset = input->GetNumberOfVerts() + input->GetNumberOfLines();
  vtkIdType cellId = polyOffset;
  vtkNew<vtkIdList> triIds;
  vtkNew<vtkPolygon> polygon;
  const auto noteSplit = [&](vtkIdType id)
  {
    if (t.numTriangulated++ == 0)
    {
      t.firstTriangulated = id;
    }
    t.allTriangles = false;
  };
  {
    auto it = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cellId)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      it->GetCurrentCell(npts, pts);
      if (npts == 3)
      {
        tri.insert(tri.end(), { int(pts[0]), int(pts[1]), int(pts[2]) });
        t.cellOfTriangle.push_back(cellId);
        continue;
      }
      if (npts < 3)
      {
        continue; // not a surface cell
      }
      noteSplit(cellId);
      if (npts == 4)
      {
        tri.insert(tri.end(), { int(pts[0]), int(pts[1]), int(pts[2]), int(pts[0]), int(pts[2]), int(pts[3]) });
        t.cellOfTriangle.insert(t.cellOfTriangle.end(), 2, cellId);
        continue;
      }
      polygon->Initialize(static_cast<int>(npts), const_cast<vtkIdType*>(pts), input->GetPoints());
      triIds->Reset();
      // Local ids (into pts) in triples either way; VTK 9.3 (ParaView 5.13, Debian 13) deprecates
      // vtkPolygon::Triangulate(vtkIdList*), which VTK 9.2 (ParaView 5.11, Debian 12) only has.
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 3, 0)
      polygon->TriangulateLocalIds(0, triIds);
#else
      polygon->Triangulate(triIds);
#endif
      for (vtkIdType j = 0; j + 2 < triIds->GetNumberOfIds(); j += 3)
      {
        tri.insert(
          tri.end(), { int(pts[triIds->GetId(j)]), int(pts[triIds->GetId(j + 1)]), int(pts[triIds->GetId(j + 2)]) });
        t.cellOfTriangle.push_back(cellId);
      }
    }
  }
  {
    auto it = vtk::TakeSmartPointer(input->GetStrips()->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cellId)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      it->GetCurrentCell(npts, pts);
      noteSplit(cellId);
      for (vtkIdType j = 0; j + 2 < npts; ++j)
      {
        // Alternate the winding so every triangle keeps the strip's orientation.
        const bool odd = (j % 2) != 0;
        tri.insert(tri.end(), { int(pts[j]), int(pts[odd ? j + 2 : j + 1]), int(pts[odd ? j + 1 : j + 2]) });
        t.cellOfTriangle.push_back(cellId);
      }
    }
  }
  t.faces = Eigen::Map<const mdcore::Faces>(tri.data(), static_cast<Eigen::Index>(tri.size() / 3), 3);
  return t;
}

namespace
{
/// The points' coordinates as a contiguous float or double array (a double copy for other
/// types and layouts), for the exact pass.
vtkSmartPointer<vtkDataArray> RealCoordinates(vtkPoints* points)
{
  vtkDataArray* data = points->GetData();
  if (vtkAOSDataArrayTemplate<double>::FastDownCast(data) || vtkAOSDataArrayTemplate<float>::FastDownCast(data))
  {
    return data;
  }
  auto copy = vtkSmartPointer<vtkDoubleArray>::New();
  copy->DeepCopy(data);
  return copy;
}

/// Calls f(pointer to the first coordinate) with the array's float or double values.
template<typename Function>
void WithRealPointer(vtkDataArray* coordinates, Function&& f)
{
  if (auto* d = vtkAOSDataArrayTemplate<double>::FastDownCast(coordinates))
  {
    f(d->GetPointer(0));
  }
  else
  {
    f(vtkAOSDataArrayTemplate<float>::FastDownCast(coordinates)->GetPointer(0));
  }
}

/// The diagonal of the coordinates' bounding box, or NaN if a coordinate is not finite: one
/// pass over the values, far cheaper than vtkPoints::GetBounds on a large soup.
double FiniteDiagonal(vtkDataArray* coordinates)
{
  double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  bool finite = true;
  WithRealPointer(coordinates,
    [&](const auto* x)
    {
      const vtkIdType n = coordinates->GetNumberOfTuples();
      for (vtkIdType p = 0; p < n; ++p, x += 3)
      {
        for (int c = 0; c < 3; ++c)
        {
          finite &= std::isfinite(x[c]);
          lo[c] = std::min<double>(lo[c], x[c]);
          hi[c] = std::max<double>(hi[c], x[c]);
        }
      }
    });
  return finite ? std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                            (hi[2] - lo[2]) * (hi[2] - lo[2]))
                : std::numeric_limits<double>::quiet_NaN();
}

/// The tolerance pass: vtkStaticPointLocator::MergePoints (the approach of
/// vtkStaticCleanPolyData) over one point of every group of identical points that lies on an
/// open edge of the triangles in group ids (mdcore::open_edge_points): where the exact pass
/// closed the surface, nothing is left to join, and a closed mesh skips the locator. Returns
/// the vertex of every group, vertices numbered in the order of their first points, and fills
/// `firstPoint` (#vertices).
std::vector<int> MergeNearbyGroups(vtkPoints* points,
  const std::vector<long long>& firstOfGroup,
  const std::vector<char>& openGroup,
  double distance,
  std::vector<vtkIdType>& firstPoint)
{
  const vtkIdType numGroups = static_cast<vtkIdType>(firstOfGroup.size());
  std::vector<vtkIdType> leader(static_cast<size_t>(numGroups));
  std::iota(leader.begin(), leader.end(), vtkIdType(0));
  std::vector<vtkIdType> openGroups;
  for (vtkIdType g = 0; g < numGroups && distance > 0.0; ++g)
  {
    if (openGroup[g])
    {
      openGroups.push_back(g);
    }
  }
  const vtkIdType numOpen = static_cast<vtkIdType>(openGroups.size());
  if (numOpen > 1)
  {
    vtkNew<vtkIdList> ids; // their first points
    ids->SetNumberOfIds(numOpen);
    for (vtkIdType r = 0; r < numOpen; ++r)
    {
      ids->SetId(r, firstOfGroup[openGroups[r]]);
    }
    vtkNew<vtkPoints> representatives;
    representatives->SetDataType(points->GetDataType());
    representatives->SetNumberOfPoints(numOpen);
    points->GetData()->GetTuples(ids, representatives->GetData());
    vtkNew<vtkPolyData> cloud;
    cloud->SetPoints(representatives);
    vtkNew<vtkStaticPointLocator> locator;
    locator->SetDataSet(cloud);
    locator->BuildLocator();
    std::vector<vtkIdType> merged(static_cast<size_t>(numOpen));
    locator->MergePoints(distance, merged.data()); // representative r joins merged[r] <= r
    for (vtkIdType r = 0; r < numOpen; ++r)
    {
      leader[openGroups[r]] = openGroups[merged[r]];
    }
  }
  std::vector<int> vertexOfGroup(static_cast<size_t>(numGroups), -1);
  firstPoint.clear();
  for (vtkIdType g = 0; g < numGroups; ++g)
  {
    vtkIdType root = g;
    while (leader[root] != root)
    {
      root = leader[root];
    }
    if (vertexOfGroup[root] < 0)
    {
      vertexOfGroup[root] = static_cast<int>(firstPoint.size());
      firstPoint.push_back(firstOfGroup[g]);
    }
    vertexOfGroup[g] = vertexOfGroup[root];
  }
  return vertexOfGroup;
}

/// Rewrites the triangles' point ids in place through `idMap` (point -> group, or group ->
/// vertex).
void MapTriangles(mdcore::Faces& faces, const int* idMap)
{
  for (Eigen::Index i = 0; i < faces.size(); ++i)
  {
    faces.data()[i] = idMap[faces.data()[i]];
  }
}

/// Drops the triangles (in vertex ids) with two corners in one vertex (no area, no
/// adjacency), counting them.
void DropCollapsedTriangles(Triangulation& tris)
{
  Eigen::Index kept = 0;
  for (Eigen::Index f = 0; f < tris.faces.rows(); ++f)
  {
    const int a = tris.faces(f, 0), b = tris.faces(f, 1), c = tris.faces(f, 2);
    if (a == b || b == c || a == c)
    {
      if (tris.numCollapsed++ == 0)
      {
        tris.firstCollapsedCell = tris.cellOfTriangle[f];
      }
      continue;
    }
    tris.faces.row(kept) << a, b, c;
    tris.cellOfTriangle[kept++] = tris.cellOfTriangle[f];
  }
  tris.faces.conservativeResize(kept, 3);
  tris.cellOfTriangle.resize(static_cast<size_t>(kept));
}
} // namespace

void WeldPoints(vtkPolyData* input, bool merge, double tolerance, Triangulation& tris)
{
  Welding& weld = tris.weld;
  tris.numCollapsed = 0;
  tris.firstCollapsedCell = -1;
  const vtkIdType n = input->GetNumberOfPoints();
  // Input the core rejects (a point id beyond the points, a non-finite or out-of-range
  // coordinate, all points in one place) is not welded, so the core's message names it.
  const bool weldable =
    merge && n > 0 && (tris.faces.size() == 0 || (tris.faces.minCoeff() >= 0 && tris.faces.maxCoeff() < n));
  vtkSmartPointer<vtkDataArray> coordinates = weldable ? RealCoordinates(input->GetPoints()) : nullptr;
  const double diagonal = weldable ? FiniteDiagonal(coordinates) : 0.0;
  if (!(std::isfinite(diagonal) && diagonal > 0.0 && diagonal <= 1e50))
  {
    weld.vertexOfPoint.resize(static_cast<size_t>(n));
    std::iota(weld.vertexOfPoint.begin(), weld.vertexOfPoint.end(), 0);
    weld.firstPoint.resize(static_cast<size_t>(n));
    std::iota(weld.firstPoint.begin(), weld.firstPoint.end(), vtkIdType(0));
    weld.identity = true;
    return;
  }
  // Identical points first (most of a soup or a textured OBJ file), then VTK's locator joins
  // the distinct positions within the tolerance: far cheaper than the tolerance search over
  // every point (the bench's soup rows).
  mdcore::LargeVector<int> groupOfPoint;
  std::vector<long long> firstOfGroup;
  WithRealPointer(
    coordinates, [&](const auto* xyz) { mdcore::group_identical_points(xyz, n, groupOfPoint, firstOfGroup); });
  const int numGroups = static_cast<int>(firstOfGroup.size());
  if (numGroups < n)
  {
    MapTriangles(tris.faces, groupOfPoint.data()); // in place: the weld's cold cost is first-touch memory
  }
  const std::vector<int> vertexOfGroup = MergeNearbyGroups(input->GetPoints(),
    firstOfGroup,
    mdcore::open_edge_points(tris.faces, numGroups),
    tolerance * diagonal,
    weld.firstPoint);
  if (weld.NumberOfVertices() < numGroups)
  {
    MapTriangles(tris.faces, vertexOfGroup.data());
    for (int& id : groupOfPoint)
    {
      id = vertexOfGroup[id];
    }
  }
  weld.vertexOfPoint = std::move(groupOfPoint);
  weld.identity = weld.NumberOfVertices() == n;
  if (!weld.identity)
  {
    DropCollapsedTriangles(tris);
  }
}

mdcore::Points PointPositions(vtkPoints* points)
{
  const Eigen::Index n = points->GetNumberOfPoints();
  if (vtkDoubleArray* coords = vtkDoubleArray::SafeDownCast(points->GetData()))
  {
    return Eigen::Map<const mdcore::Points>(coords->GetPointer(0), n, 3);
  }
  mdcore::Points xyz(n, 3);
  for (Eigen::Index p = 0; p < n; ++p)
  {
    points->GetPoint(p, xyz.row(p).data());
  }
  return xyz;
}

mdcore::Points VertexPositions(vtkPoints* points, const Welding& weld)
{
  if (weld.identity)
  {
    return PointPositions(points);
  }
  const Eigen::Index n = weld.NumberOfVertices();
  mdcore::Points rest(n, 3);
  mdcore::advise_huge_pages(rest.data(), sizeof(double) * static_cast<size_t>(rest.size()));
  WithRealPointer(RealCoordinates(points),
    [&](const auto* xyz)
    {
      for (Eigen::Index v = 0; v < n; ++v)
      {
        const auto* x = xyz + 3 * weld.firstPoint[v];
        rest.row(v) << x[0], x[1], x[2];
      }
    });
  return rest;
}

void ScatterPositions(const mdcore::Points& vertices, const Welding& weld, vtkPoints* points)
{
  const vtkIdType n = static_cast<vtkIdType>(weld.vertexOfPoint.size());
  points->SetNumberOfPoints(n);
  vtkDoubleArray* coords = vtkDoubleArray::SafeDownCast(points->GetData());
  if (coords && weld.identity)
  {
    std::copy_n(vertices.data(), vertices.size(), coords->GetPointer(0)); // both row-major xyz
    return;
  }
  for (vtkIdType p = 0; p < n; ++p)
  {
    points->SetPoint(p, vertices.row(weld.vertexOfPoint[p]).data());
  }
}
} // namespace vtkMaterialDeformDetail
