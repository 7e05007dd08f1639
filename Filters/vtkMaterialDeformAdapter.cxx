#include "vtkMaterialDeformAdapter.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkExtractSelection.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolygon.h"
#include "vtkSelection.h"
#include "vtkSelectionNode.h"
#include "vtkSmartPointer.h"
#include "vtkStaticCellLocator.h"
#include "vtkStaticPointLocator.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkVersionMacros.h" // VTK_VERSION_NUMBER
#include "vtkAOSDataArrayTemplate.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"

#include "DualGraph.h"
#include "IdenticalPoints.h"
#include "Stiffness.h"
#include "UnionFind.h"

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

/// The diagonal of the coordinates' bounding box, or NaN if a coordinate is not finite. One pass
/// over the values: vtkPoints::GetBounds took 160 ms on a 3M-point soup here (the weld's
/// largest cold step at 1M faces), this loop about 10 ms.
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
void MapTriangles(mdcore::Faces& faces, const std::vector<int>& idMap)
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
  std::vector<int> groupOfPoint;
  std::vector<long long> firstOfGroup;
  WithRealPointer(
    coordinates, [&](const auto* xyz) { mdcore::group_identical_points(xyz, n, groupOfPoint, firstOfGroup); });
  const int numGroups = static_cast<int>(firstOfGroup.size());
  if (numGroups < n)
  {
    MapTriangles(tris.faces, groupOfPoint); // in place: the weld's cold cost is first-touch memory
  }
  const std::vector<int> vertexOfGroup = MergeNearbyGroups(input->GetPoints(),
    firstOfGroup,
    mdcore::open_edge_points(tris.faces, numGroups),
    tolerance * diagonal,
    weld.firstPoint);
  if (weld.NumberOfVertices() < numGroups)
  {
    MapTriangles(tris.faces, vertexOfGroup);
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
  vtkDataArray* data = points->GetData();
  for (Eigen::Index v = 0; v < n; ++v)
  {
    data->GetTuple(weld.firstPoint[v], rest.row(v).data());
  }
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

bool SelectedTriangles(vtkPolyData* input,
  vtkSelectionNode* node,
  const Triangulation& tris,
  std::vector<char>& selected,
  std::string& error)
{
  vtkNew<vtkSelection> single;
  single->AddNode(node);
  vtkNew<vtkPolyData> shallow;
  shallow->ShallowCopy(input);
  vtkNew<vtkExtractSelection> extract;
  extract->SetInputData(0, shallow);
  extract->SetInputData(1, single);
  extract->PreserveTopologyOn();
  extract->Update();
  vtkDataSet* marked = vtkDataSet::SafeDownCast(extract->GetOutputDataObject(0));
  const size_t m = tris.cellOfTriangle.size();
  selected.assign(m, 0);
  if (!marked)
  {
    error = "the selection could not be applied to the input";
    return false;
  }
  vtkDataArray* cells = marked->GetCellData()->GetArray("vtkInsidedness");
  vtkDataArray* points = marked->GetPointData()->GetArray("vtkInsidedness");
  if (points && (node->GetFieldType() == vtkSelectionNode::POINT || !cells))
  {
    // A vertex is selected when any of its welded points is.
    std::vector<char> vertexSelected(static_cast<size_t>(tris.weld.NumberOfVertices()), 0);
    for (size_t p = 0; p < tris.weld.vertexOfPoint.size(); ++p)
    {
      vertexSelected[tris.weld.vertexOfPoint[p]] |= points->GetTuple1(static_cast<vtkIdType>(p)) > 0 ? 1 : 0;
    }
    for (size_t f = 0; f < m; ++f)
    {
      selected[f] =
        vertexSelected[tris.faces(f, 0)] && vertexSelected[tris.faces(f, 1)] && vertexSelected[tris.faces(f, 2)] ? 1
                                                                                                                 : 0;
    }
    return true;
  }
  if (cells)
  {
    for (size_t f = 0; f < m; ++f)
    {
      selected[f] = cells->GetTuple1(tris.cellOfTriangle[f]) > 0 ? 1 : 0;
    }
    return true;
  }
  // Nothing marked means nothing selected (e.g. a selection of ids beyond the mesh).
  return true;
}

std::string IdsBeyondInput(vtkPolyData* input, vtkSelectionNode* node)
{
  const int field = node->GetFieldType();
  vtkDataArray* ids = vtkDataArray::SafeDownCast(node->GetSelectionList());
  if (node->GetContentType() != vtkSelectionNode::INDICES || !ids ||
      (field != vtkSelectionNode::CELL && field != vtkSelectionNode::POINT))
  {
    return {};
  }
  const bool cells = field == vtkSelectionNode::CELL;
  const vtkIdType count = cells ? input->GetNumberOfCells() : input->GetNumberOfPoints();
  vtkIdType beyond = 0;
  double first = 0;
  for (vtkIdType i = 0; i < ids->GetNumberOfTuples(); ++i)
  {
    const double id = ids->GetComponent(i, 0);
    if (!(id >= 0 && id < count) && beyond++ == 0)
    {
      first = id;
    }
  }
  if (beyond == 0)
  {
    return {};
  }
  return mdcore::cat(beyond,
    cells ? " cell" : " point",
    " ids beyond the input's ",
    count,
    cells ? " cells" : " points",
    " (the first is ",
    static_cast<long long>(first),
    ") are ignored");
}

bool IsIntegerType(int type)
{
  switch (type)
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_UNSIGNED_CHAR:
    case VTK_SHORT:
    case VTK_UNSIGNED_SHORT:
    case VTK_INT:
    case VTK_UNSIGNED_INT:
    case VTK_LONG:
    case VTK_UNSIGNED_LONG:
    case VTK_LONG_LONG:
    case VTK_UNSIGNED_LONG_LONG:
    case VTK_ID_TYPE:
      return true;
    default:
      return false;
  }
}

std::string AssociationName(int association)
{
  return association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? "point data" : "cell data";
}
bool GetStiffnessArray(vtkAlgorithm* self,
  vtkPolyData* input,
  int index,
  StiffnessKind kind,
  const char* what,
  vtkDataArray*& array,
  int& association,
  std::string& error)
{
  array = nullptr;
  vtkInformation* info = self->GetInputArrayInformation(index);
  const char* name = info->Get(vtkDataObject::FIELD_NAME());
  association = info->Has(vtkDataObject::FIELD_ASSOCIATION()) ? info->Get(vtkDataObject::FIELD_ASSOCIATION())
                                                              : vtkDataObject::FIELD_ASSOCIATION_CELLS;
  if (!name || !*name || std::string(name) == "None")
  {
    return true;
  }
  if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS && association != vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    error = mdcore::cat(what, " array '", name, "': only point or cell data can hold stiffness");
    return false;
  }
  vtkDataSetAttributes* data = association == vtkDataObject::FIELD_ASSOCIATION_POINTS
                                 ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
                                 : static_cast<vtkDataSetAttributes*>(input->GetCellData());
  array = data->GetArray(name);
  const std::string subject = mdcore::cat(what, " array '", name, "' (", AssociationName(association), ")");
  if (!array)
  {
    vtkAbstractArray* other = data->GetAbstractArray(name);
    error = other ? mdcore::cat(subject, " is not numeric (", other->GetClassName(), "): stiffness needs numbers")
                  : mdcore::cat(what, " array '", name, "' is not in the input's ", AssociationName(association));
    array = nullptr;
    return false;
  }
  const vtkIdType expected =
    association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? input->GetNumberOfPoints() : input->GetNumberOfCells();
  if (array->GetNumberOfTuples() != expected)
  {
    error = mdcore::cat(subject,
      " has ",
      array->GetNumberOfTuples(),
      " tuples; the input has ",
      expected,
      association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? " points" : " cells",
      ": one value per ",
      association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? "point" : "cell",
      " is needed");
    array = nullptr;
    return false;
  }
  const int nc = array->GetNumberOfComponents();
  const bool cells = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  const bool valid = kind == StiffnessKind::PerAxis   ? nc == 3
                     : kind == StiffnessKind::Bending ? (nc == 1 || (cells && nc == 3))
                                                      : nc == 1;
  if (!valid)
  {
    error = mdcore::cat(subject,
      " has ",
      nc,
      " components; expected ",
      kind == StiffnessKind::PerAxis              ? "3 (one per axis)"
      : (kind == StiffnessKind::Bending && cells) ? "1 or 3 (per face edge)"
                                                  : "1");
    return false;
  }
  for (vtkIdType t = 0; t < array->GetNumberOfTuples(); ++t)
  {
    for (int c = 0; c < nc; ++c)
    {
      const double v = array->GetComponent(t, c);
      if (!(std::isfinite(v) && v > 0.0))
      {
        error = mdcore::cat(what,
          " array '",
          name,
          "' has the value ",
          v,
          " at ",
          cells ? "cell " : "point ",
          t,
          nc > 1 ? mdcore::cat(" component ", c) : std::string(),
          "; stiffness must be a finite number > 0");
        return false;
      }
    }
  }
  return true;
}
Eigen::VectorXd GroupValues(const Eigen::VectorXd& perPoint, const Welding& weld, mdcore::IdSample* differing)
{
  if (weld.identity)
  {
    return perPoint;
  }
  const Eigen::Index nv = weld.NumberOfVertices();
  Eigen::VectorXd value(nv), sum = Eigen::VectorXd::Zero(nv), count = Eigen::VectorXd::Zero(nv);
  std::vector<char> differs(static_cast<size_t>(nv), 0);
  for (Eigen::Index v = 0; v < nv; ++v)
  {
    value[v] = perPoint[weld.firstPoint[v]];
  }
  for (Eigen::Index p = 0; p < perPoint.size(); ++p)
  {
    const int v = weld.vertexOfPoint[p];
    sum[v] += perPoint[p];
    count[v] += 1.0;
    differs[v] |= perPoint[p] != value[v] ? 1 : 0;
  }
  for (Eigen::Index v = 0; v < nv; ++v)
  {
    if (differs[v])
    {
      value[v] = sum[v] / count[v];
      if (differing)
      {
        differing->add(weld.firstPoint[v]);
      }
    }
  }
  return value;
}

Eigen::VectorXd PointValues(vtkDataArray* array, const Triangulation& tris, int component)
{
  Eigen::VectorXd values(static_cast<Eigen::Index>(tris.weld.vertexOfPoint.size()));
  for (Eigen::Index p = 0; p < values.size(); ++p)
  {
    values[p] = array->GetComponent(p, component);
  }
  return GroupValues(values, tris.weld, nullptr);
}

Eigen::VectorXd FaceValues(vtkDataArray* array, const Triangulation& tris, int component)
{
  Eigen::VectorXd values(static_cast<Eigen::Index>(tris.cellOfTriangle.size()));
  for (Eigen::Index f = 0; f < values.size(); ++f)
  {
    values[f] = array->GetComponent(tris.cellOfTriangle[f], component);
  }
  return values;
}

bool BendingFromArray(vtkDataArray* array,
  int association,
  int component,
  const Triangulation& tris,
  const mdcore::DeformProblem& problem,
  Eigen::VectorXd& bending,
  std::string& error)
{
  const int m = static_cast<int>(tris.faces.rows());
  const int c0 = component < 0 ? 0 : component;
  if (association == vtkDataObject::FIELD_ASSOCIATION_POINTS)
  {
    bending = mdcore::bending_from_points(problem.duals, PointValues(array, tris, c0));
    return true;
  }
  if (array->GetNumberOfComponents() == 3 && component < 0)
  {
    if (!tris.allTriangles)
    {
      error = mdcore::cat("Bending stiffness array '",
        array->GetName(),
        "' has 3 components (one per face edge), which needs a triangle mesh; cell ",
        tris.firstTriangulated,
        " is not a triangle.");
      return false;
    }
    Eigen::MatrixX3d perEdge(m, 3);
    for (int f = 0; f < m; ++f)
    {
      for (int c = 0; c < 3; ++c)
      {
        perEdge(f, c) = array->GetComponent(tris.cellOfTriangle[f], c);
      }
    }
    bending = mdcore::bending_from_face_edges(problem.duals, perEdge);
    return true;
  }
  bending = mdcore::bending_from_faces(problem.duals, FaceValues(array, tris, c0));
  return true;
}

void RequestWholeInput(vtkInformationVector** inputVector, int numPorts)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  for (int port = 0; port < numPorts; ++port)
  {
    for (int c = 0; c < inputVector[port]->GetNumberOfInformationObjects(); ++c)
    {
      vtkInformation* info = inputVector[port]->GetInformationObject(c);
      info->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
      info->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
      info->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    }
  }
}

int NumberOfTimeSteps(vtkInformationVector* poses)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  if (poses->GetNumberOfInformationObjects() != 1)
  {
    return 0;
  }
  vtkInformation* info = poses->GetInformationObject(0);
  return info->Has(SDDP::TIME_STEPS()) ? info->Length(SDDP::TIME_STEPS()) : 0;
}

// ---- Shared by PaintStiffness and LearnStiffness.

bool IsLaterPiece(vtkInformationVector* outputVector)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  return outInfo->Has(SDDP::UPDATE_PIECE_NUMBER()) && outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()) > 0;
}

bool FindPointBeyond(const mdcore::Faces& faces, vtkIdType numPoints, Eigen::Index& face, int& corner)
{
  for (face = 0; face < faces.rows(); ++face)
  {
    for (corner = 0; corner < 3; ++corner)
    {
      if (faces(face, corner) < 0 || faces(face, corner) >= numPoints)
      {
        return true;
      }
    }
  }
  return false;
}

// ---- The selection rule on one rank's piece (the parallel path)

bool MarksPoints(vtkSelectionNode* node)
{
  // vtkExtractSelection turns a point selection of containing cells into a cell selection.
  vtkInformation* properties = node->GetProperties();
  return node->GetFieldType() == vtkSelectionNode::POINT && !(properties->Has(vtkSelectionNode::CONTAINING_CELLS()) &&
                                                              properties->Get(vtkSelectionNode::CONTAINING_CELLS()));
}

std::vector<char> SelectedPointsOrCells(vtkPolyData* piece, vtkSelectionNode* node, bool onPoints)
{
  Triangulation tris;
  if (onPoints)
  {
    // One triangle (p, p, p) per point, unwelded: SelectedTriangles selects it when the node
    // marks point p. vtkExtractSelection marks points only then, so no cell is read.
    const vtkIdType n = piece->GetNumberOfPoints();
    tris.faces.resize(n, 3);
    for (vtkIdType p = 0; p < n; ++p)
    {
      tris.faces.row(p).setConstant(static_cast<int>(p));
    }
    tris.cellOfTriangle.assign(static_cast<size_t>(n), -1);
  }
  else
  {
    tris = Triangulate(piece);
  }
  WeldPoints(piece, false, 0.0, tris); // the identity: selections read one vertex per point
  std::vector<char> selected;
  std::string error; // one that cannot be applied selects nothing, which rank 0 reports
  SelectedTriangles(piece, node, tris, selected, error);
  if (onPoints)
  {
    return selected;
  }
  std::vector<char> cells(static_cast<size_t>(piece->GetNumberOfCells()), 0);
  for (size_t f = 0; f < selected.size(); ++f)
  {
    cells[tris.cellOfTriangle[f]] |= selected[f];
  }
  return cells;
}
} // namespace vtkMaterialDeformDetail
