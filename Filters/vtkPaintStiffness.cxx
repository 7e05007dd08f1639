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
#include "vtkStreamingDemandDrivenPipeline.h"

#include "vtkMaterialDeformAdapter.h"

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
using SDDP = vtkStreamingDemandDrivenPipeline;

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

namespace
{
/// The value of `array` (point values: one per input point) for every element of the
/// association `to` (cells, or vertices of the welding), from its own association `from`: as
/// is (points to vertices: GroupValues), the mean of a cell's points, or the mean of the cells
/// that use any point of a vertex.
Eigen::VectorXd Resample(vtkDataArray* array, int from, int to, vtkPolyData* mesh, const Welding& weld)
{
  const vtkIdType numPoints = mesh->GetNumberOfPoints(), numCells = mesh->GetNumberOfCells();
  const Eigen::Index numVertices = weld.NumberOfVertices();
  if (from == to)
  {
    Eigen::VectorXd v(array->GetNumberOfTuples());
    for (vtkIdType i = 0; i < v.size(); ++i)
    {
      v[i] = array->GetComponent(i, 0);
    }
    return from == vtkDataObject::FIELD_ASSOCIATION_POINTS ? GroupValues(v, weld, nullptr) : v;
  }
  vtkNew<vtkIdList> ids;
  if (to == vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(numCells);
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      mesh->GetCellPoints(c, ids);
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      {
        const vtkIdType p = ids->GetId(k);
        v[c] += (p >= 0 && p < numPoints ? array->GetComponent(p, 0) : 0.0) / ids->GetNumberOfIds();
      }
    }
    return v;
  }
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(numVertices), count = Eigen::VectorXd::Zero(numVertices);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    mesh->GetCellPoints(c, ids);
    const double value = array->GetComponent(c, 0);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      const vtkIdType p = ids->GetId(k);
      if (p < 0 || p >= numPoints)
      {
        continue; // a vertex or line cell naming a missing point (triangles are checked)
      }
      const int v = weld.vertexOfPoint[p];
      sum[v] += value;
      count[v] += 1;
    }
  }
  // Vertices in no cell get the mean of all cells.
  const double mean = numCells > 0 ? sum.sum() / std::max(1.0, count.sum()) : 1.0;
  for (Eigen::Index v = 0; v < numVertices; ++v)
  {
    sum[v] = count[v] > 0 ? sum[v] / count[v] : mean;
  }
  return sum;
}

/// The first value that is not finite and > 0, or -1.
vtkIdType FirstNonPositive(const Eigen::VectorXd& v)
{
  for (Eigen::Index i = 0; i < v.size(); ++i)
  {
    if (!(std::isfinite(v[i]) && v[i] > 0.0))
    {
      return i;
    }
  }
  return -1;
}
} // namespace

int vtkPaintStiffness::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkSelection* selection = vtkSelection::GetData(inputVector[1], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  output->Initialize();
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (outInfo->Has(SDDP::UPDATE_PIECE_NUMBER()) && outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()) > 0)
  {
    return 1; // not rank 0 of a parallel run: rank 0 holds the result
  }
  this->UpdateProgress(0.0);
  if (!input || input->GetNumberOfPoints() == 0 || input->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("The input mesh is empty (" << (input ? input->GetNumberOfPoints() : 0) << " points, "
                                              << (input ? input->GetNumberOfCells() : 0)
                                              << " cells): PaintStiffness needs triangles.");
    return 0;
  }

  // ---- parameters
  const std::string name = this->ArrayName ? this->ArrayName : "";
  if (name.empty())
  {
    vtkErrorMacro("ArrayName is empty: give the name of the stiffness array to paint.");
    return 0;
  }
  const bool cells = this->Association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  if (!cells && this->Association != vtkDataObject::FIELD_ASSOCIATION_POINTS)
  {
    vtkErrorMacro("Association " << this->Association << " of array '" << name
                                 << "' is unknown: use 0 (point data) or 1 (cell data).");
    return 0;
  }
  if (this->Source == CONSTANT && !(std::isfinite(this->Value) && this->Value > 0.0))
  {
    vtkErrorMacro(
      "Value is " << this->Value << ": the stiffness painted into '" << name << "' must be a finite number > 0.");
    return 0;
  }
  if (!(std::isfinite(this->DefaultValue) && this->DefaultValue > 0.0))
  {
    vtkErrorMacro("DefaultValue is " << this->DefaultValue << ": the stiffness of '" << name
                                     << "' where it did not exist must be a finite number > 0.");
    return 0;
  }
  if (!std::isfinite(this->Falloff))
  {
    vtkErrorMacro("Falloff is " << this->Falloff << ": it must be a finite distance >= 0.");
    return 0;
  }
  if (!(this->MergeTolerance >= 0.0 && this->MergeTolerance <= 1.0))
  {
    vtkErrorMacro("MergeTolerance is " << this->MergeTolerance << ": it must be a fraction in [0, 1].");
    return 0;
  }
  if (this->Source != CONSTANT)
  {
    for (double s : this->StiffnessRange)
    {
      if (!(std::isfinite(s) && s > 0.0))
      {
        vtkErrorMacro("StiffnessRange is (" << this->StiffnessRange[0] << ", " << this->StiffnessRange[1]
                                            << "): both ends must be finite numbers > 0.");
        return 0;
      }
    }
  }

  // ---- mesh
  Triangulation tris = Triangulate(input);
  if (tris.faces.rows() == 0)
  {
    vtkErrorMacro("The input has no triangles, polygons or strips (" << input->GetNumberOfVerts() << " vertices, "
                                                                     << input->GetNumberOfLines()
                                                                     << " lines): nothing to paint.");
    return 0;
  }
  for (Eigen::Index f = 0; f < tris.faces.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (tris.faces(f, c) < 0 || tris.faces(f, c) >= input->GetNumberOfPoints())
      {
        vtkErrorMacro("Cell " << tris.cellOfTriangle[f] << " uses point " << tris.faces(f, c) << " beyond the "
                              << input->GetNumberOfPoints() << " points of the input.");
        return 0;
      }
    }
  }
  vtkNew<vtkPolyData> mesh; // for cell point queries without building links on the input
  mesh->ShallowCopy(input);
  const vtkIdType n = input->GetNumberOfPoints(), numCells = input->GetNumberOfCells();
  for (vtkIdType p = 0; p < n; ++p)
  {
    double x[3];
    input->GetPoint(p, x);
    if (!(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2])))
    {
      vtkErrorMacro("Input point " << p << " is not finite (" << x[0] << " " << x[1] << " " << x[2]
                                   << "): PaintStiffness needs finite coordinates (fix or remove that point).");
      return 0;
    }
  }

  // ---- coincident points -> one vertex: the distances, the falloff and the girth cross seams.
  // Point values live on vertices (nv) and are written to every point of a vertex at the end.
  const Triangulation unwelded = tris; // every triangle, in point ids (collapsed cells' distances)
  WeldPoints(input, this->MergePoints, this->MergeTolerance, tris);
  const Welding& weld = tris.weld;
  const int m = static_cast<int>(tris.faces.rows());
  if (m == 0)
  {
    vtkErrorMacro("Every triangle of the input has two corners within MergeTolerance of each other ("
                  << tris.numCollapsed
                  << " triangles): nothing to paint; lower MergeTolerance or turn MergePoints off.");
    return 0;
  }
  if (tris.numCollapsed > 0)
  {
    vtkWarningMacro(<< tris.numCollapsed << " triangles have two corners merged by MergePoints (the first is cell "
                    << tris.firstCollapsedCell
                    << "): the distances leave them out, their cells take the distance of their corners.");
  }
  const vtkIdType nv = weld.NumberOfVertices();
  const vtkIdType k = cells ? numCells : nv;  // painted elements: cells or vertices
  const vtkIdType kIn = cells ? numCells : n; // the array's tuples: cells or points
  const mdcore::Points V = VertexPositions(input->GetPoints(), weld);

  // ---- selection -> triangles
  std::vector<char> selectedTriangles(static_cast<size_t>(m), selection ? 0 : 1);
  if (selection)
  {
    std::vector<char> flags;
    mdcore::IdSample beyondNodes;
    std::string firstBeyond;
    for (unsigned int node = 0; node < selection->GetNumberOfNodes(); ++node)
    {
      std::string error;
      if (!SelectedTriangles(input, selection->GetNode(node), tris, flags, error))
      {
        vtkErrorMacro("Selection node " << node << ": " << error << ".");
        return 0;
      }
      if (const std::string beyond = IdsBeyondInput(input, selection->GetNode(node)); !beyond.empty())
      {
        beyondNodes.add(node); // one summary line, not one per node
        firstBeyond = firstBeyond.empty() ? beyond : firstBeyond;
      }
      for (int f = 0; f < m; ++f)
      {
        selectedTriangles[f] = selectedTriangles[f] || flags[f];
      }
    }
    if (!beyondNodes.empty())
    {
      vtkWarningMacro(<< (beyondNodes.count == 1 ? "Selection node " : "Selection nodes ") << beyondNodes.ids() << ": "
                      << firstBeyond << (beyondNodes.count == 1 ? "." : " (in the first of them)."));
    }
    if (std::find(selectedTriangles.begin(), selectedTriangles.end(), 1) == selectedTriangles.end())
    {
      vtkErrorMacro("The selection (" << selection->GetNumberOfNodes()
                                      << " nodes) selects no cell of the input, so there is nothing to paint into '"
                                      << name
                                      << "' (a point selection selects the faces whose three points are all "
                                         "selected). Disconnect it to paint everything.");
      return 0;
    }
  }
  std::vector<char> selected(static_cast<size_t>(k), selection ? 0 : 1);
  if (selection)
  {
    for (int f = 0; f < m; ++f)
    {
      if (selectedTriangles[f])
      {
        if (cells)
        {
          selected[tris.cellOfTriangle[f]] = 1;
        }
        else
        {
          for (int c = 0; c < 3; ++c)
          {
            selected[tris.faces(f, c)] = 1;
          }
        }
      }
    }
  }

  // ---- existing values
  vtkDataSetAttributes* data = cells ? static_cast<vtkDataSetAttributes*>(input->GetCellData())
                                     : static_cast<vtkDataSetAttributes*>(input->GetPointData());
  vtkDataSetAttributes* other = cells ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
                                      : static_cast<vtkDataSetAttributes*>(input->GetCellData());
  const char* where = cells ? "cell" : "point";
  Eigen::VectorXd old = Eigen::VectorXd::Constant(k, this->DefaultValue);
  if (vtkAbstractArray* existing = data->GetAbstractArray(name.c_str()))
  {
    vtkDataArray* values = vtkDataArray::SafeDownCast(existing);
    if (!values || values->GetNumberOfComponents() != 1)
    {
      vtkErrorMacro("Array '" << name << "' (" << AssociationName(this->Association) << ") has "
                              << existing->GetNumberOfComponents() << " components"
                              << (values ? "" : " and is not numeric")
                              << "; PaintStiffness paints 1-component stiffness arrays (choose another "
                                 "ArrayName).");
      return 0;
    }
    if (values->GetNumberOfTuples() != kIn)
    {
      vtkErrorMacro("Array '" << name << "' (" << AssociationName(this->Association) << ") has "
                              << values->GetNumberOfTuples() << " tuples; the input has " << kIn << " " << where
                              << "s: it cannot be painted (choose another ArrayName).");
      return 0;
    }
    Eigen::VectorXd given(kIn);
    for (vtkIdType i = 0; i < kIn; ++i)
    {
      given[i] = values->GetComponent(i, 0);
      if (!(std::isfinite(given[i]) && given[i] > 0.0))
      {
        vtkErrorMacro("Array '" << name << "' has the value " << given[i] << " at " << where << " " << i
                                << "; stiffness must be a finite number > 0.");
        return 0;
      }
    }
    mdcore::IdSample differing;
    old = cells ? given : GroupValues(given, weld, &differing);
    if (!differing.empty())
    {
      vtkWarningMacro(
        "Array '" << name << "' differs between merged points in " << differing.count
                  << (differing.count == 1 ? " group (its first point: " : " groups (their first points: ")
                  << differing.ids() << "): each group gets the mean of its points (MergePoints).");
    }
  }
  else if (other->GetAbstractArray(name.c_str()))
  {
    vtkWarningMacro("Array '" << name << "' exists in the input's " << AssociationName(cells ? 0 : 1) << ", not in its "
                              << AssociationName(this->Association) << ": painting a new array there over DefaultValue "
                              << this->DefaultValue << ".");
  }

  // ---- target
  Eigen::VectorXd target = Eigen::VectorXd::Constant(k, this->Value);
  Eigen::VectorXd girthOut;
  if (this->Source == GIRTH)
  {
    Internals& I = *this->Internal;
    std::vector<std::pair<const void*, vtkMTimeType>> key;
    const auto addArray = [&key](vtkObject* o) { key.emplace_back(o, o ? o->GetMTime() : 0); };
    addArray(input->GetPoints()->GetData());
    for (vtkCellArray* c : { input->GetPolys(), input->GetStrips() })
    {
      addArray(c ? c->GetOffsetsArray() : nullptr);
      addArray(c ? c->GetConnectivityArray() : nullptr);
    }
    const double merge = this->MergePoints ? this->MergeTolerance : -1.0;
    if (key != I.girthKey || merge != I.girthMerge || I.girth.size() != nv)
    {
      I.girthKey.clear();
      this->SetProgressShiftScale(0.05, 0.5);
      const mdcore::Report report = mdcore::girth(V,
        tris.faces,
        I.girth,
        {},
        [this](double f)
        {
          this->UpdateProgress(f);
          return !this->CheckAbort();
        });
      this->SetProgressShiftScale(0.0, 1.0);
      if (report.aborted || this->CheckAbort())
      {
        I.girth.resize(0);
        output->Initialize();
        return 1;
      }
      if (!report.ok)
      {
        vtkErrorMacro("Source Girth: " << report.error << ".");
        return 0;
      }
      I.girthKey = key;
      I.girthMerge = merge;
      ++this->GirthComputations;
    }
    if (cells)
    {
      vtkNew<vtkDoubleArray> radius; // per point, for Resample
      radius->SetNumberOfTuples(n);
      for (vtkIdType p = 0; p < n; ++p)
      {
        radius->SetValue(p, I.girth[weld.vertexOfPoint[p]]);
      }
      girthOut = Resample(radius, vtkDataObject::FIELD_ASSOCIATION_POINTS, this->Association, mesh, weld);
    }
    else
    {
      girthOut = I.girth;
    }
    const double range[2] = { girthOut.minCoeff(), girthOut.maxCoeff() };
    target = mdcore::remap(girthOut, range, this->StiffnessRange);
  }
  else if (this->Source == TEXTURE)
  {
    vtkInformation* info = this->GetInputArrayInformation(0);
    const char* textureName = info->Get(vtkDataObject::FIELD_NAME());
    const int association = info->Has(vtkDataObject::FIELD_ASSOCIATION())
                              ? info->Get(vtkDataObject::FIELD_ASSOCIATION())
                              : vtkDataObject::FIELD_ASSOCIATION_POINTS;
    if (!textureName || !*textureName || std::string(textureName) == "None")
    {
      vtkErrorMacro("Source is Texture but no TextureArray is chosen: pick a point or cell scalar array.");
      return 0;
    }
    if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS && association != vtkDataObject::FIELD_ASSOCIATION_CELLS)
    {
      vtkErrorMacro("TextureArray '" << textureName << "' has the association " << association
                                     << ", which is neither point nor cell data.");
      return 0;
    }
    vtkDataSetAttributes* textureData = association == vtkDataObject::FIELD_ASSOCIATION_POINTS
                                          ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
                                          : static_cast<vtkDataSetAttributes*>(input->GetCellData());
    vtkDataArray* texture = textureData->GetArray(textureName);
    if (!texture)
    {
      vtkErrorMacro(
        "TextureArray '" << textureName << "' is not in the input's " << AssociationName(association) << ".");
      return 0;
    }
    if (texture->GetNumberOfComponents() != 1)
    {
      vtkErrorMacro("TextureArray '" << textureName << "' (" << AssociationName(association) << ") has "
                                     << texture->GetNumberOfComponents()
                                     << " components; it must be a scalar (e.g. make one with a Calculator).");
      return 0;
    }
    const vtkIdType textureCount =
      association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? input->GetNumberOfPoints() : input->GetNumberOfCells();
    if (texture->GetNumberOfTuples() != textureCount)
    {
      vtkErrorMacro(
        "TextureArray '" << textureName << "' (" << AssociationName(association) << ") has "
                         << texture->GetNumberOfTuples() << " tuples; the input has " << textureCount
                         << (association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? " points." : " cells."));
      return 0;
    }
    for (vtkIdType i = 0; i < texture->GetNumberOfTuples(); ++i)
    {
      if (!std::isfinite(texture->GetComponent(i, 0)))
      {
        vtkErrorMacro("TextureArray '" << textureName << "' has the value " << texture->GetComponent(i, 0) << " at "
                                       << (association == vtkDataObject::FIELD_ASSOCIATION_POINTS ? "point " : "cell ")
                                       << i << "; texture values must be finite.");
        return 0;
      }
    }
    if (!(std::isfinite(this->TextureRange[0]) && std::isfinite(this->TextureRange[1])) ||
        this->TextureRange[0] == this->TextureRange[1])
    {
      vtkErrorMacro("TextureRange is (" << this->TextureRange[0] << ", " << this->TextureRange[1]
                                        << "): it must be two different finite numbers.");
      return 0;
    }
    target = mdcore::remap(
      Resample(texture, association, this->Association, mesh, weld), this->TextureRange, this->StiffnessRange);
  }
  this->UpdateProgress(0.55);

  // ---- distance from the selection along the surface
  Eigen::VectorXd distance;
  if (selection && this->Falloff > 0.0)
  {
    Eigen::VectorXd D;
    this->SetProgressShiftScale(0.55, 0.4);
    const mdcore::Report report = mdcore::surface_distance_from_faces(V,
      tris.faces,
      selectedTriangles,
      this->Falloff,
      D,
      [this](double f)
      {
        this->UpdateProgress(f);
        return !this->CheckAbort();
      });
    this->SetProgressShiftScale(0.0, 1.0);
    if (report.aborted || this->CheckAbort())
    {
      output->Initialize();
      return 1;
    }
    if (!report.ok)
    {
      vtkErrorMacro(<< report.error);
      return 0;
    }
    if (cells)
    {
      // Every triangle of the input (also those whose corners merged) in vertex ids: a
      // cell's distance is the least of its triangles' centroid distances.
      mdcore::Faces corners(unwelded.faces.rows(), 3);
      for (Eigen::Index f = 0; f < corners.rows(); ++f)
      {
        for (int c = 0; c < 3; ++c)
        {
          corners(f, c) = weld.vertexOfPoint[unwelded.faces(f, c)];
        }
      }
      distance = Eigen::VectorXd::Constant(numCells, std::numeric_limits<double>::infinity());
      const Eigen::VectorXd faceD = mdcore::face_distance(corners, D);
      for (Eigen::Index f = 0; f < corners.rows(); ++f)
      {
        double& d = distance[unwelded.cellOfTriangle[f]];
        d = std::min(d, faceD[f]);
      }
    }
    else
    {
      distance = std::move(D);
    }
  }

  // ---- paint
  const Eigen::VectorXd painted = mdcore::paint(old,
    target,
    selected,
    distance,
    this->Falloff,
    static_cast<mdcore::PaintMode>(this->Mode),
    static_cast<mdcore::FalloffBlend>(this->FalloffBlend));
  const vtkIdType bad = FirstNonPositive(painted);
  if (bad >= 0)
  {
    vtkErrorMacro("Painting '" << name << "' gives " << painted[bad] << " at " << where << " "
                               << (cells ? bad : weld.firstPoint[bad]) << " (old value " << old[bad] << ", target "
                               << target[bad] << "): the result must be a finite number > 0.");
    return 0;
  }

  output->ShallowCopy(input);
  // Cells as painted; points: every point of a vertex gets the vertex's value.
  const auto scatter = [&](vtkDoubleArray* a, const Eigen::VectorXd& values)
  {
    a->SetNumberOfTuples(kIn);
    for (vtkIdType i = 0; i < kIn; ++i)
    {
      a->SetValue(i, values[cells ? i : weld.vertexOfPoint[i]]);
    }
  };
  vtkNew<vtkDoubleArray> array;
  array->SetName(name.c_str());
  scatter(array, painted);
  vtkDataSetAttributes* outData = cells ? static_cast<vtkDataSetAttributes*>(output->GetCellData())
                                        : static_cast<vtkDataSetAttributes*>(output->GetPointData());
  outData->RemoveArray(name.c_str());
  outData->AddArray(array);
  outData->SetActiveScalars(name.c_str());
  if (this->OutputGirth && this->Source == GIRTH)
  {
    vtkNew<vtkDoubleArray> g;
    g->SetName("Girth");
    scatter(g, girthOut);
    outData->AddArray(g);
  }
  this->UpdateProgress(1.0);
  return 1;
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
