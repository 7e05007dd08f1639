#include "vtkMaterialDeformInternals.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkExtractSelection.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolygon.h"
#include "vtkSelection.h"
#include "vtkSelectionNode.h"
#include "vtkSmartPointer.h"

#include "Stiffness.h"

#include <cmath>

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
  return t;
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
    for (size_t f = 0; f < m; ++f)
    {
      selected[f] = points->GetTuple1(tris.faces(f, 0)) > 0 && points->GetTuple1(tris.faces(f, 1)) > 0 &&
                        points->GetTuple1(tris.faces(f, 2)) > 0
                      ? 1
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
  return Cat(beyond,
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
    error = Cat(what, " array '", name, "': only point or cell data can hold stiffness");
    return false;
  }
  vtkDataSetAttributes* data = association == vtkDataObject::FIELD_ASSOCIATION_POINTS
                                 ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
                                 : static_cast<vtkDataSetAttributes*>(input->GetCellData());
  array = data->GetArray(name);
  if (!array)
  {
    vtkAbstractArray* other = data->GetAbstractArray(name);
    error = other ? Cat(what,
                      " array '",
                      name,
                      "' (",
                      AssociationName(association),
                      ") is not numeric (",
                      other->GetClassName(),
                      "): stiffness needs numbers")
                  : Cat(what, " array '", name, "' is not in the input's ", AssociationName(association));
    array = nullptr;
    return false;
  }
  const vtkIdType expected = association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? input->GetNumberOfPoints()
                                                                                    : input->GetNumberOfCells();
  if (array->GetNumberOfTuples() != expected)
  {
    error = Cat(what,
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
    error = Cat(what,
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
        error = Cat(what,
          " array '",
          name,
          "' has the value ",
          v,
          " at ",
          cells ? "cell " : "point ",
          t,
          nc > 1 ? Cat(" component ", c) : std::string(),
          "; stiffness must be a finite number > 0");
        return false;
      }
    }
  }
  return true;
}
Eigen::VectorXd PointValues(vtkDataArray* array, Eigen::Index numPoints, int component)
{
  Eigen::VectorXd values(numPoints);
  for (Eigen::Index p = 0; p < numPoints; ++p)
  {
    values[p] = array->GetComponent(p, component);
  }
  return values;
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
    bending = mdcore::bending_from_points(problem.duals, PointValues(array, problem.rest.rows(), c0));
    return true;
  }
  if (array->GetNumberOfComponents() == 3 && component < 0)
  {
    if (!tris.allTriangles)
    {
      error = Cat("Bending stiffness array '",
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
} // namespace vtkMaterialDeformDetail
