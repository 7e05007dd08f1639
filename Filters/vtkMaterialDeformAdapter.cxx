#include "vtkMaterialDeformAdapter.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkExtractSelection.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSelection.h"
#include "vtkSelectionNode.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "Stiffness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace vtkMaterialDeformDetail
{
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
