#include "vtkMaterialDeformAdapter.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkExtractSelection.h"
#include "vtkIdList.h"
#include "vtkMergePoints.h"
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
#include "vtkDoubleArray.h"

#include "DualGraph.h"
#include "Stiffness.h"
#include "UnionFind.h"

#include <algorithm>
#include <cmath>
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
    WeldPoints(input, false, 0.0, t);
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
      polygon->Triangulate(triIds);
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
  WeldPoints(input, false, 0.0, t);
  return t;
}

void WeldPoints(vtkPolyData* input, bool merge, double tolerance, Triangulation& tris)
{
  Welding& weld = tris.weld;
  tris.numCollapsed = 0;
  tris.firstCollapsedCell = -1;
  const vtkIdType n = input->GetNumberOfPoints();
  weld.vertexOfPoint.resize(static_cast<size_t>(n));
  weld.firstPoint.clear();
  weld.identity = true;
  // Input the core rejects (a point id beyond the points, a non-finite or out-of-range
  // coordinate, all points in one place) is not welded, so the core's message names it.
  const double diagonal = n > 0 ? input->GetLength() : 0.0;
  bool weldable = merge && n > 0 && std::isfinite(diagonal) && diagonal > 0.0 && diagonal <= 1e50 &&
                  (tris.faces.size() == 0 || (tris.faces.minCoeff() >= 0 && tris.faces.maxCoeff() < n));
  vtkDataArray* coordinates = n > 0 ? input->GetPoints()->GetData() : nullptr;
  for (vtkIdType p = 0; weldable && p < n; ++p)
  {
    for (int c = 0; c < 3; ++c)
    {
      weldable = weldable && std::isfinite(coordinates->GetComponent(p, c)); // bounds skip NaN
    }
  }
  if (!weldable)
  {
    std::iota(weld.vertexOfPoint.begin(), weld.vertexOfPoint.end(), 0);
    weld.firstPoint.resize(static_cast<size_t>(n));
    std::iota(weld.firstPoint.begin(), weld.firstPoint.end(), vtkIdType(0));
    return;
  }
  // Two VTK locators. vtkMergePoints joins exactly coincident points (most of a soup or a
  // textured OBJ: one hash insertion per point); vtkStaticPointLocator::MergePoints (the
  // approach of vtkStaticCleanPolyData) then joins the distinct points within the tolerance.
  // Both keep the order of first occurrence, so a group's lowest-numbered point leads it.
  // Much faster than the tolerance search over every point (the bench's torus soup rows).
  double bounds[6];
  input->GetPoints()->GetBounds(bounds);
  vtkNew<vtkPoints> distinct;
  distinct->SetDataType(input->GetPoints()->GetDataType());
  vtkNew<vtkMergePoints> exact;
  exact->InitPointInsertion(distinct, bounds, n);
  std::vector<vtkIdType> distinctOfPoint(static_cast<size_t>(n));
  for (vtkIdType p = 0; p < n; ++p)
  {
    double x[3];
    coordinates->GetTuple(p, x);
    exact->InsertUniquePoint(x, distinctOfPoint[p]);
  }
  const vtkIdType numDistinct = distinct->GetNumberOfPoints();
  std::vector<vtkIdType> leader(static_cast<size_t>(numDistinct));
  std::iota(leader.begin(), leader.end(), vtkIdType(0));
  if (tolerance > 0.0 && numDistinct > 1)
  {
    vtkNew<vtkPolyData> cloud;
    cloud->SetPoints(distinct);
    vtkNew<vtkStaticPointLocator> locator;
    locator->SetDataSet(cloud);
    locator->BuildLocator();
    locator->MergePoints(tolerance * diagonal, leader.data());
  }
  std::vector<int> vertexOfLeader(static_cast<size_t>(numDistinct), -1);
  for (vtkIdType p = 0; p < n; ++p)
  {
    vtkIdType first = leader[distinctOfPoint[p]];
    while (leader[first] != first)
    {
      first = leader[first];
    }
    if (vertexOfLeader[first] < 0)
    {
      vertexOfLeader[first] = weld.NumberOfVertices();
      weld.firstPoint.push_back(p);
    }
    weld.vertexOfPoint[p] = vertexOfLeader[first];
  }
  weld.identity = weld.NumberOfVertices() == n;
  if (weld.identity)
  {
    return;
  }
  // Triangles in vertex ids; those with two corners in one vertex have no area or adjacency.
  Eigen::Index kept = 0;
  for (Eigen::Index f = 0; f < tris.faces.rows(); ++f)
  {
    const int a = weld.vertexOfPoint[tris.faces(f, 0)], b = weld.vertexOfPoint[tris.faces(f, 1)],
              c = weld.vertexOfPoint[tris.faces(f, 2)];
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

std::vector<mdcore::Attachment> SplitFreeComponents(mdcore::DeformProblem& problem,
  Triangulation& tris,
  mdcore::IdSample& followed,
  mdcore::IdSample& stranded)
{
  const mdcore::Points& rest = problem.rest;
  const mdcore::Faces& faces = problem.faces;
  const int n = static_cast<int>(rest.rows());
  const int m = static_cast<int>(faces.rows());
  const auto active = [&](int f) { return problem.region.empty() || problem.region[f] != 0; };
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int f = 0; f < m; ++f)
  {
    const int r = mdcore::find_root(parent, faces(f, 0));
    parent[mdcore::find_root(parent, faces(f, 1))] = r;
    parent[mdcore::find_root(parent, faces(f, 2))] = r;
  }
  std::vector<int> rootOfFace(m);
  std::vector<char> anchored(n, 0), keep(n, 0), used(n, 0);
  for (int f = 0; f < m; ++f)
  {
    const int r = rootOfFace[f] = mdcore::find_root(parent, faces(f, 0));
    used[r] = 1;
    anchored[r] |= (problem.anchorOfFace[f] >= 0 && active(f)) ? 1 : 0;
    keep[r] |= (anchored[r] || !active(f)) ? 1 : 0;
  }
  std::vector<int> freeRoots;
  for (int r = 0; r < n; ++r)
  {
    if (used[r] && !keep[r] && !anchored[r])
    {
      freeRoots.push_back(r);
    }
  }
  if (freeRoots.empty())
  {
    return {};
  }
  // The anchored surface: faces of positive area in anchored components, for a static
  // cell locator (vertex ids as point ids).
  const std::vector<char> positive = mdcore::positive_area_faces(rest, faces);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  std::copy_n(rest.data(), rest.size(), vtkDoubleArray::SafeDownCast(points->GetData())->GetPointer(0));
  vtkNew<vtkCellArray> polys;
  std::vector<int> faceOfSurfaceCell;
  for (int f = 0; f < m; ++f)
  {
    if (anchored[rootOfFace[f]] && positive[f])
    {
      const vtkIdType ids[3] = { faces(f, 0), faces(f, 1), faces(f, 2) };
      polys->InsertNextCell(3, ids);
      faceOfSurfaceCell.push_back(f);
    }
  }
  std::vector<long long> firstCell(n, -1);
  for (int f = m - 1; f >= 0; --f)
  {
    firstCell[rootOfFace[f]] = tris.cellOfTriangle[f];
  }
  if (faceOfSurfaceCell.empty())
  {
    for (int r : freeRoots)
    {
      stranded.add(firstCell[r]);
    }
    return {};
  }
  vtkNew<vtkPolyData> surface;
  surface->SetPoints(points);
  surface->SetPolys(polys);
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(surface);
  locator->BuildLocator();
  // Per free component: its point closest to the surface (ties: the lowest vertex id).
  std::vector<int> slot(n, -1);
  for (size_t i = 0; i < freeRoots.size(); ++i)
  {
    slot[freeRoots[i]] = static_cast<int>(i);
  }
  std::vector<double> best(freeRoots.size(), INFINITY);
  std::vector<int> bestVertex(freeRoots.size(), -1), bestFace(freeRoots.size(), -1);
  std::vector<char> vertexUsed(n, 0);
  for (int f = 0; f < m; ++f)
  {
    vertexUsed[faces(f, 0)] = vertexUsed[faces(f, 1)] = vertexUsed[faces(f, 2)] = 1;
  }
  std::vector<mdcore::Attachment> attachments(freeRoots.size());
  for (int v = 0; v < n; ++v)
  {
    const int i = vertexUsed[v] ? slot[mdcore::find_root(parent, v)] : -1;
    if (i < 0)
    {
      continue;
    }
    attachments[i].points.push_back(v);
    double x[3] = { rest(v, 0), rest(v, 1), rest(v, 2) }, closest[3], distance2;
    vtkIdType cell;
    int subId;
    locator->FindClosestPoint(x, closest, cell, subId, distance2);
    if (cell >= 0 && distance2 < best[i])
    {
      best[i] = distance2;
      bestVertex[i] = v;
      bestFace[i] = faceOfSurfaceCell[cell];
    }
  }
  // The reduced problem: the free components' faces go.
  std::vector<int> newIndex(m, -1);
  int kept = 0;
  for (int f = 0; f < m; ++f)
  {
    if (slot[rootOfFace[f]] < 0)
    {
      newIndex[f] = kept++;
    }
  }
  for (size_t i = 0; i < freeRoots.size(); ++i)
  {
    const int f = bestFace[i];
    attachments[i].face = newIndex[f];
    attachments[i].barycentric = mdcore::closest_point_barycentric(rest.row(bestVertex[i]).transpose(),
      rest.row(faces(f, 0)).transpose(),
      rest.row(faces(f, 1)).transpose(),
      rest.row(faces(f, 2)).transpose());
    followed.add(firstCell[freeRoots[i]]);
  }
  for (int f = 0; f < m; ++f)
  {
    const int g = newIndex[f];
    if (g < 0)
    {
      continue;
    }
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
  problem.duals = mdcore::dual_edges(problem.faces, n);
  return attachments;
}

mdcore::Points VertexPositions(vtkPoints* points, const Welding& weld)
{
  const Eigen::Index n = weld.NumberOfVertices();
  mdcore::Points rest(n, 3);
  vtkDoubleArray* coords = vtkDoubleArray::SafeDownCast(points->GetData());
  if (coords && weld.identity)
  {
    rest = Eigen::Map<const mdcore::Points>(coords->GetPointer(0), n, 3);
    return rest;
  }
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
  if (!array)
  {
    vtkAbstractArray* other = data->GetAbstractArray(name);
    error = other ? mdcore::cat(what,
                      " array '",
                      name,
                      "' (",
                      AssociationName(association),
                      ") is not numeric (",
                      other->GetClassName(),
                      "): stiffness needs numbers")
                  : mdcore::cat(what, " array '", name, "' is not in the input's ", AssociationName(association));
    array = nullptr;
    return false;
  }
  const vtkIdType expected =
    association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? input->GetNumberOfPoints() : input->GetNumberOfCells();
  if (array->GetNumberOfTuples() != expected)
  {
    error = mdcore::cat(what,
      " array '",
      name,
      "' (",
      AssociationName(association),
      ") has ",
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
    error = mdcore::cat(what,
      " array '",
      name,
      "' (",
      AssociationName(association),
      ") has ",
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
    WeldPoints(piece, false, 0.0, tris);
  }
  else
  {
    tris = Triangulate(piece);
  }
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
