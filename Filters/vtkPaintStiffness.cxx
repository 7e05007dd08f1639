#include "vtkPaintStiffness.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSelection.h"
#include "vtkSelectionNode.h"
#include "vtkSmartPointer.h"

#include "vtkMaterialDeformAdapter.h"
#include "vtkPaintStiffnessHelpers.h"

#include "Girth.h"
#include "Paint.h"
#include "SurfaceDistance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkPaintStiffness);

using namespace vtkMaterialDeformDetail;

struct vtkPaintStiffness::Internals
{
  // Girth cache: the point and cell arrays it was computed from, by (object, MTime).
  std::vector<std::pair<const void*, vtkMTimeType>> girthKey;
  double girthMerge = -2.0; // MergeTolerance of the cached girth, -1 with MergePoints off
  Eigen::VectorXd girth;    // per vertex (welded points)
};

vtkPaintStiffness::vtkPaintStiffness()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(2);
  this->SetArrayName("Stiffness");
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "None");
}

vtkPaintStiffness::~vtkPaintStiffness()
{
  this->SetArrayName(nullptr);
}

int vtkPaintStiffness::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    return 1;
  }
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkSelection");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return 0;
}

int vtkPaintStiffness::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Distances along the surface need the whole mesh: every rank asks for all of it, rank 0
  // paints (RequestData).
  vtkMaterialDeformDetail::RequestWholeInput(inputVector, 2);
  return 1;
}

using namespace vtkPaintStiffnessDetail;

/// One execution's data, filled step by step by RequestData.
struct vtkPaintStiffness::Stroke
{
  vtkPolyData* input = nullptr;
  vtkSelection* selection = nullptr; ///< null: paint everything
  std::string name;                  ///< ArrayName
  bool cells = false;                ///< Association is cell data
  vtkNew<vtkPolyData> mesh;          ///< the input, for cell point queries without building links on it
  /// Every triangle of the input in point ids (the distances of cells whose corners merged).
  Triangulation unwelded;
  /// Coincident points as one vertex: the distances, the falloff and the girth cross seams.
  /// Point values live on vertices and are written to every point of a vertex at the end.
  Triangulation tris;
  mdcore::Points V;  ///< vertex positions
  vtkIdType k = 0;   ///< painted elements: cells or vertices
  vtkIdType kIn = 0; ///< the array's tuples: cells or points
  std::vector<char> selectedTriangles;
  std::vector<char> selected; ///< per painted element
  Eigen::VectorXd old;        ///< the existing values (or DefaultValue), per painted element
  Eigen::VectorXd target;     ///< the stroke's value, per painted element
  Eigen::VectorXd girth;      ///< Source = Girth: the local radius, per painted element
  Eigen::VectorXd distance;   ///< from the selection along the surface; empty: no falloff
  Eigen::VectorXd painted;
  bool aborted = false; ///< a step stopped on abort (not on an error)
};

int vtkPaintStiffness::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  output->Initialize();
  if (IsLaterPiece(outputVector))
  {
    return 1; // not rank 0 of a parallel run: rank 0 holds the result
  }
  this->UpdateProgress(0.0);
  if (!this->CheckInput(input))
  {
    return 0;
  }
  Stroke s;
  s.input = input;
  s.selection = vtkSelection::GetData(inputVector[1], 0);
  s.name = this->ArrayName;
  s.cells = this->Association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  if (!this->TriangulateAndWeld(s) || !this->ReadSelection(s) || !this->ReadExistingValues(s) ||
      !this->ComputeTarget(s))
  {
    return s.aborted ? 1 : 0; // an abort hands downstream an empty output
  }
  this->UpdateProgress(0.55);
  if (!this->ComputeDistances(s) || !this->PaintValues(s))
  {
    return s.aborted ? 1 : 0;
  }
  this->WriteOutput(s, output);
  this->UpdateProgress(1.0);
  return 1;
}

bool vtkPaintStiffness::CheckInput(vtkPolyData* input)
{
  if (!input || input->GetNumberOfPoints() == 0 || input->GetNumberOfCells() == 0)
  {
    vtkErrorMacro(<< mdcore::cat("The input mesh is empty (",
                    (input ? input->GetNumberOfPoints() : 0),
                    " points, ",
                    (input ? input->GetNumberOfCells() : 0),
                    " cells): PaintStiffness needs triangles."));
    return false;
  }
  const std::string name = this->ArrayName ? this->ArrayName : "";
  if (name.empty())
  {
    vtkErrorMacro("ArrayName is empty: give the name of the stiffness array to paint.");
    return false;
  }
  if (this->Association != vtkDataObject::FIELD_ASSOCIATION_CELLS &&
      this->Association != vtkDataObject::FIELD_ASSOCIATION_POINTS)
  {
    vtkErrorMacro(<< mdcore::cat("Association ",
                    this->Association,
                    " of array '",
                    name,
                    "' is unknown: use 0 (point data) or 1 (cell data)."));
    return false;
  }
  if (this->Source == CONSTANT && !(std::isfinite(this->Value) && this->Value > 0.0))
  {
    vtkErrorMacro(
      << mdcore::cat(
           "Value is ", this->Value, ": the stiffness painted into '", name, "' must be a finite number > 0."));
    return false;
  }
  if (!(std::isfinite(this->DefaultValue) && this->DefaultValue > 0.0))
  {
    vtkErrorMacro(<< mdcore::cat("DefaultValue is ",
                    this->DefaultValue,
                    ": the stiffness of '",
                    name,
                    "' where it did not exist must be a finite number > 0."));
    return false;
  }
  if (!std::isfinite(this->Falloff))
  {
    vtkErrorMacro(<< mdcore::cat("Falloff is ", this->Falloff, ": it must be a finite distance >= 0."));
    return false;
  }
  if (!(this->MergeTolerance >= 0.0 && this->MergeTolerance <= 1.0))
  {
    vtkErrorMacro(<< mdcore::cat("MergeTolerance is ", this->MergeTolerance, ": it must be a fraction in [0, 1]."));
    return false;
  }
  if (this->Source != CONSTANT)
  {
    for (double s : this->StiffnessRange)
    {
      if (!(std::isfinite(s) && s > 0.0))
      {
        vtkErrorMacro(<< mdcore::cat("StiffnessRange is (",
                        this->StiffnessRange[0],
                        ", ",
                        this->StiffnessRange[1],
                        "): both ends must be finite numbers > 0."));
        return false;
      }
    }
  }
  return true;
}

bool vtkPaintStiffness::TriangulateAndWeld(Stroke& s)
{
  vtkPolyData* input = s.input;
  s.tris = Triangulate(input);
  if (s.tris.faces.rows() == 0)
  {
    vtkErrorMacro(<< mdcore::cat("The input has no triangles, polygons or strips (",
                    input->GetNumberOfVerts(),
                    " vertices, ",
                    input->GetNumberOfLines(),
                    " lines): nothing to paint."));
    return false;
  }
  Eigen::Index face;
  int corner;
  if (FindPointBeyond(s.tris.faces, input->GetNumberOfPoints(), face, corner))
  {
    vtkErrorMacro(<< mdcore::cat("Cell ",
                    s.tris.cellOfTriangle[face],
                    " uses point ",
                    s.tris.faces(face, corner),
                    " beyond the ",
                    input->GetNumberOfPoints(),
                    " points of the input."));
    return false;
  }
  s.mesh->ShallowCopy(input);
  double x[3];
  if (const vtkIdType p = FirstNonFinitePoint(input, x); p >= 0)
  {
    vtkErrorMacro(<< mdcore::cat("Input point ",
                    p,
                    " is not finite (",
                    x[0],
                    " ",
                    x[1],
                    " ",
                    x[2],
                    "): PaintStiffness needs finite coordinates (fix or remove that point)."));
    return false;
  }
  s.unwelded = s.tris;
  WeldPoints(input, this->MergePoints, this->MergeTolerance, s.tris);
  if (s.tris.faces.rows() == 0)
  {
    vtkErrorMacro(<< mdcore::cat("Every triangle of the input has two corners within MergeTolerance of each other (",
                    s.tris.numCollapsed,
                    " triangles): nothing to paint; lower MergeTolerance or turn MergePoints off."));
    return false;
  }
  if (s.tris.numCollapsed > 0)
  {
    vtkWarningMacro(<< mdcore::cat(s.tris.numCollapsed,
                      " triangles have two corners merged by MergePoints (the first is cell ",
                      s.tris.firstCollapsedCell,
                      "): the distances leave them out, their cells take the distance of their corners."));
  }
  s.k = s.cells ? input->GetNumberOfCells() : s.tris.weld.NumberOfVertices();
  s.kIn = s.cells ? input->GetNumberOfCells() : input->GetNumberOfPoints();
  s.V = VertexPositions(input->GetPoints(), s.tris.weld);
  return true;
}

bool vtkPaintStiffness::ReadSelection(Stroke& s)
{
  const size_t m = static_cast<size_t>(s.tris.faces.rows());
  if (!s.selection)
  {
    s.selectedTriangles.assign(m, 1);
    s.selected.assign(static_cast<size_t>(s.k), 1);
    return true;
  }
  s.selectedTriangles.assign(m, 0);
  std::vector<char> flags;
  mdcore::IdSample beyondNodes;
  std::string firstBeyond;
  for (unsigned int node = 0; node < s.selection->GetNumberOfNodes(); ++node)
  {
    std::string error;
    if (!SelectedTriangles(s.input, s.selection->GetNode(node), s.tris, flags, error))
    {
      vtkErrorMacro(<< mdcore::cat("Selection node ", node, ": ", error, "."));
      return false;
    }
    if (const std::string beyond = IdsBeyondInput(s.input, s.selection->GetNode(node)); !beyond.empty())
    {
      beyondNodes.add(node); // one summary line, not one per node
      firstBeyond = firstBeyond.empty() ? beyond : firstBeyond;
    }
    for (size_t f = 0; f < m; ++f)
    {
      s.selectedTriangles[f] = s.selectedTriangles[f] || flags[f];
    }
  }
  if (!beyondNodes.empty())
  {
    vtkWarningMacro(<< mdcore::cat((beyondNodes.count == 1 ? "Selection node " : "Selection nodes "),
                      beyondNodes.ids(),
                      ": ",
                      firstBeyond,
                      (beyondNodes.count == 1 ? "." : " (in the first of them).")));
  }
  if (std::find(s.selectedTriangles.begin(), s.selectedTriangles.end(), 1) == s.selectedTriangles.end())
  {
    vtkErrorMacro(<< mdcore::cat("The selection (",
                    s.selection->GetNumberOfNodes(),
                    " nodes) selects no cell of the input, so there is nothing to paint into '",
                    s.name,
                    "' (a point selection selects the faces whose three points are all "
                    "selected). Disconnect it to paint everything."));
    return false;
  }
  s.selected = SelectedElements(s.selectedTriangles, s.tris, s.cells, s.k);
  return true;
}

bool vtkPaintStiffness::ReadExistingValues(Stroke& s)
{
  vtkPolyData* input = s.input;
  vtkDataSetAttributes* data = s.cells ? static_cast<vtkDataSetAttributes*>(input->GetCellData())
                                       : static_cast<vtkDataSetAttributes*>(input->GetPointData());
  vtkDataSetAttributes* other = s.cells ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
                                        : static_cast<vtkDataSetAttributes*>(input->GetCellData());
  const char* where = s.cells ? "cell" : "point";
  const std::string& name = s.name;
  s.old = Eigen::VectorXd::Constant(s.k, this->DefaultValue);
  vtkAbstractArray* existing = data->GetAbstractArray(name.c_str());
  if (!existing)
  {
    if (other->GetAbstractArray(name.c_str()))
    {
      vtkWarningMacro(<< mdcore::cat("Array '",
                        name,
                        "' exists in the input's ",
                        AssociationName(s.cells ? 0 : 1),
                        ", not in its ",
                        AssociationName(this->Association),
                        ": painting a new array there over DefaultValue ",
                        this->DefaultValue,
                        "."));
    }
    return true;
  }
  vtkDataArray* values = vtkDataArray::SafeDownCast(existing);
  if (!values || values->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro(<< mdcore::cat("Array '",
                    name,
                    "' (",
                    AssociationName(this->Association),
                    ") has ",
                    existing->GetNumberOfComponents(),
                    " components",
                    (values ? "" : " and is not numeric"),
                    "; PaintStiffness paints 1-component stiffness arrays (choose another "
                    "ArrayName)."));
    return false;
  }
  if (values->GetNumberOfTuples() != s.kIn)
  {
    vtkErrorMacro(<< mdcore::cat("Array '",
                    name,
                    "' (",
                    AssociationName(this->Association),
                    ") has ",
                    values->GetNumberOfTuples(),
                    " tuples; the input has ",
                    s.kIn,
                    " ",
                    where,
                    "s: it cannot be painted (choose another ArrayName)."));
    return false;
  }
  Eigen::VectorXd given(s.kIn);
  for (vtkIdType i = 0; i < s.kIn; ++i)
  {
    given[i] = values->GetComponent(i, 0);
    if (!(std::isfinite(given[i]) && given[i] > 0.0))
    {
      vtkErrorMacro(<< mdcore::cat("Array '",
                      name,
                      "' has the value ",
                      given[i],
                      " at ",
                      where,
                      " ",
                      i,
                      "; stiffness must be a finite number > 0."));
      return false;
    }
  }
  mdcore::IdSample differing;
  s.old = s.cells ? given : GroupValues(given, s.tris.weld, &differing);
  if (!differing.empty())
  {
    vtkWarningMacro(<< mdcore::cat("Array '",
                      name,
                      "' differs between merged points in ",
                      differing.count,
                      (differing.count == 1 ? " group (its first point: " : " groups (their first points: "),
                      differing.ids(),
                      "): each group gets the mean of its points (MergePoints)."));
  }
  return true;
}

bool vtkPaintStiffness::ComputeTarget(Stroke& s)
{
  switch (this->Source)
  {
    case GIRTH:
      return this->GirthTarget(s);
    case TEXTURE:
      return this->TextureTarget(s);
    default:
      s.target = Eigen::VectorXd::Constant(s.k, this->Value);
      return true;
  }
}

bool vtkPaintStiffness::GirthTarget(Stroke& s)
{
  if (!this->UpdateGirth(s))
  {
    return false;
  }
  const Eigen::VectorXd& girth = this->Internal->girth;
  if (s.cells)
  {
    const vtkIdType n = s.input->GetNumberOfPoints();
    vtkNew<vtkDoubleArray> radius; // per point, for Resample
    radius->SetNumberOfTuples(n);
    for (vtkIdType p = 0; p < n; ++p)
    {
      radius->SetValue(p, girth[s.tris.weld.vertexOfPoint[p]]);
    }
    s.girth = Resample(radius, vtkDataObject::FIELD_ASSOCIATION_POINTS, this->Association, s.mesh, s.tris);
  }
  else
  {
    s.girth = girth;
  }
  const double range[2] = { s.girth.minCoeff(), s.girth.maxCoeff() };
  s.target = mdcore::remap(s.girth, range, this->StiffnessRange);
  return true;
}

bool vtkPaintStiffness::UpdateGirth(Stroke& s)
{
  Internals& I = *this->Internal;
  const std::vector<std::pair<const void*, vtkMTimeType>> key = GirthKey(s.input);
  const double merge = this->MergePoints ? this->MergeTolerance : -1.0;
  if (key == I.girthKey && merge == I.girthMerge && I.girth.size() == s.tris.weld.NumberOfVertices())
  {
    return true;
  }
  I.girthKey.clear();
  this->SetProgressShiftScale(0.05, 0.5);
  const mdcore::Report report = mdcore::girth(s.V, s.tris.faces, I.girth, {}, ProgressOf(this));
  this->SetProgressShiftScale(0.0, 1.0);
  if (report.aborted || this->CheckAbort())
  {
    I.girth.resize(0);
    s.aborted = true;
    return false;
  }
  if (!report.ok)
  {
    vtkErrorMacro(<< mdcore::cat("Source Girth: ", report.error, "."));
    return false;
  }
  I.girthKey = key;
  I.girthMerge = merge;
  ++this->GirthComputations;
  return true;
}

bool vtkPaintStiffness::TextureTarget(Stroke& s)
{
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* texture = this->ReadTextureArray(s.input, association);
  if (!texture)
  {
    return false;
  }
  if (!(std::isfinite(this->TextureRange[0]) && std::isfinite(this->TextureRange[1])) ||
      this->TextureRange[0] == this->TextureRange[1])
  {
    vtkErrorMacro(<< mdcore::cat("TextureRange is (",
                    this->TextureRange[0],
                    ", ",
                    this->TextureRange[1],
                    "): it must be two different finite numbers."));
    return false;
  }
  s.target = mdcore::remap(
    Resample(texture, association, this->Association, s.mesh, s.tris), this->TextureRange, this->StiffnessRange);
  return true;
}

vtkDataArray* vtkPaintStiffness::ReadTextureArray(vtkPolyData* input, int& association)
{
  vtkInformation* info = this->GetInputArrayInformation(0);
  const char* textureName = info->Get(vtkDataObject::FIELD_NAME());
  association = info->Has(vtkDataObject::FIELD_ASSOCIATION()) ? info->Get(vtkDataObject::FIELD_ASSOCIATION())
                                                              : vtkDataObject::FIELD_ASSOCIATION_POINTS;
  if (!textureName || !*textureName || std::string(textureName) == "None")
  {
    vtkErrorMacro("Source is Texture but no TextureArray is chosen: pick a point or cell scalar array.");
    return nullptr;
  }
  const bool points = association == vtkDataObject::FIELD_ASSOCIATION_POINTS;
  if (!points && association != vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    vtkErrorMacro(<< mdcore::cat("TextureArray '",
                    textureName,
                    "' has the association ",
                    association,
                    ", which is neither point nor cell data."));
    return nullptr;
  }
  vtkDataSetAttributes* textureData = points ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
                                             : static_cast<vtkDataSetAttributes*>(input->GetCellData());
  vtkDataArray* texture = textureData->GetArray(textureName);
  if (!texture)
  {
    vtkErrorMacro(<< mdcore::cat(
                    "TextureArray '", textureName, "' is not in the input's ", AssociationName(association), "."));
    return nullptr;
  }
  if (texture->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro(<< mdcore::cat("TextureArray '",
                    textureName,
                    "' (",
                    AssociationName(association),
                    ") has ",
                    texture->GetNumberOfComponents(),
                    " components; it must be a scalar (e.g. make one with a Calculator)."));
    return nullptr;
  }
  const vtkIdType textureCount = points ? input->GetNumberOfPoints() : input->GetNumberOfCells();
  if (texture->GetNumberOfTuples() != textureCount)
  {
    vtkErrorMacro(<< mdcore::cat("TextureArray '",
                    textureName,
                    "' (",
                    AssociationName(association),
                    ") has ",
                    texture->GetNumberOfTuples(),
                    " tuples; the input has ",
                    textureCount,
                    (points ? " points." : " cells.")));
    return nullptr;
  }
  for (vtkIdType i = 0; i < texture->GetNumberOfTuples(); ++i)
  {
    if (!std::isfinite(texture->GetComponent(i, 0)))
    {
      vtkErrorMacro(<< mdcore::cat("TextureArray '",
                      textureName,
                      "' has the value ",
                      texture->GetComponent(i, 0),
                      " at ",
                      (points ? "point " : "cell "),
                      i,
                      "; texture values must be finite."));
      return nullptr;
    }
  }
  return texture;
}

bool vtkPaintStiffness::ComputeDistances(Stroke& s)
{
  if (!s.selection || !(this->Falloff > 0.0))
  {
    return true; // no falloff: a hard edge
  }
  Eigen::VectorXd D;
  this->SetProgressShiftScale(0.55, 0.4);
  const mdcore::Report report =
    mdcore::surface_distance_from_faces(s.V, s.tris.faces, s.selectedTriangles, this->Falloff, D, ProgressOf(this));
  this->SetProgressShiftScale(0.0, 1.0);
  if (report.aborted || this->CheckAbort())
  {
    s.aborted = true;
    return false;
  }
  if (!report.ok)
  {
    vtkErrorMacro(<< report.error);
    return false;
  }
  s.distance = s.cells ? CellDistances(s.unwelded, s.tris.weld, D, s.input->GetNumberOfCells()) : std::move(D);
  return true;
}

bool vtkPaintStiffness::PaintValues(Stroke& s)
{
  s.painted = mdcore::paint(s.old,
    s.target,
    s.selected,
    s.distance,
    this->Falloff,
    static_cast<mdcore::PaintMode>(this->Mode),
    static_cast<mdcore::FalloffBlend>(this->FalloffBlend));
  const vtkIdType bad = FirstNonPositive(s.painted);
  if (bad >= 0)
  {
    vtkErrorMacro(<< mdcore::cat("Painting '",
                    s.name,
                    "' gives ",
                    s.painted[bad],
                    " at ",
                    (s.cells ? "cell" : "point"),
                    " ",
                    (s.cells ? bad : s.tris.weld.firstPoint[bad]),
                    " (old value ",
                    s.old[bad],
                    ", target ",
                    s.target[bad],
                    "): the result must be a finite number > 0."));
    return false;
  }
  return true;
}

void vtkPaintStiffness::WriteOutput(const Stroke& s, vtkPolyData* output)
{
  output->ShallowCopy(s.input);
  // Cells as painted; points: every point of a vertex gets the vertex's value.
  const auto scatter = [&s](const char* name, const Eigen::VectorXd& values)
  {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfTuples(s.kIn);
    for (vtkIdType i = 0; i < s.kIn; ++i)
    {
      a->SetValue(i, values[s.cells ? i : s.tris.weld.vertexOfPoint[i]]);
    }
    return a;
  };
  vtkDataSetAttributes* outData = s.cells ? static_cast<vtkDataSetAttributes*>(output->GetCellData())
                                          : static_cast<vtkDataSetAttributes*>(output->GetPointData());
  outData->RemoveArray(s.name.c_str());
  outData->AddArray(scatter(s.name.c_str(), s.painted));
  outData->SetActiveScalars(s.name.c_str());
  if (this->OutputGirth && this->Source == GIRTH)
  {
    outData->AddArray(scatter("Girth", s.girth));
  }
}

void vtkPaintStiffness::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ArrayName: " << (this->ArrayName ? this->ArrayName : "(none)") << "\n";
  os << indent << "Association: " << this->Association << "\n";
  os << indent << "Source: " << this->Source << "\n";
  os << indent << "Value: " << this->Value << "\n";
  os << indent << "Mode: " << this->Mode << "\n";
  os << indent << "Falloff: " << this->Falloff << "\n";
  os << indent << "FalloffBlend: " << this->FalloffBlend << "\n";
  os << indent << "DefaultValue: " << this->DefaultValue << "\n";
  os << indent << "TextureRange: " << this->TextureRange[0] << " " << this->TextureRange[1] << "\n";
  os << indent << "StiffnessRange: " << this->StiffnessRange[0] << " " << this->StiffnessRange[1] << "\n";
  os << indent << "OutputGirth: " << this->OutputGirth << "\n";
  os << indent << "MergePoints: " << this->MergePoints << "\n";
  os << indent << "MergeTolerance: " << this->MergeTolerance << "\n";
  os << indent << "GirthComputations: " << this->GirthComputations << "\n";
}
