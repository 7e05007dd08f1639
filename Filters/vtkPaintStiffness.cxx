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

#include "vtkMaterialDeformInternals.h"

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
  Eigen::VectorXd girth; // #V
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
  for (int port = 0; port < 2; ++port)
  {
    for (int c = 0; c < inputVector[port]->GetNumberOfInformationObjects(); ++c)
    {
      vtkInformation* info = inputVector[port]->GetInformationObject(c);
      info->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
      info->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
      info->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    }
  }
  return 1;
}

namespace
{
/// The value of `array` for every point (or cell) of the association `to`, from its own
/// association `from`: as is, the mean of a cell's points, or the mean of a point's cells.
Eigen::VectorXd Resample(vtkDataArray* array, int from, int to, vtkPolyData* mesh)
{
  const vtkIdType numPoints = mesh->GetNumberOfPoints(), numCells = mesh->GetNumberOfCells();
  if (from == to)
  {
    Eigen::VectorXd v(array->GetNumberOfTuples());
    for (vtkIdType i = 0; i < v.size(); ++i)
    {
      v[i] = array->GetComponent(i, 0);
    }
    return v;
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
        v[c] += array->GetComponent(ids->GetId(k), 0) / ids->GetNumberOfIds();
      }
    }
    return v;
  }
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(numPoints), count = Eigen::VectorXd::Zero(numPoints);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    mesh->GetCellPoints(c, ids);
    const double value = array->GetComponent(c, 0);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      sum[ids->GetId(k)] += value;
      count[ids->GetId(k)] += 1;
    }
  }
  // Points in no cell get the mean of all cells.
  const double mean = numCells > 0 ? sum.sum() / std::max(1.0, count.sum()) : 1.0;
  for (vtkIdType p = 0; p < numPoints; ++p)
  {
    sum[p] = count[p] > 0 ? sum[p] / count[p] : mean;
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
  const Triangulation tris = Triangulate(input);
  const int m = static_cast<int>(tris.faces.rows());
  if (m == 0)
  {
    vtkErrorMacro("The input has no triangles, polygons or strips (" << input->GetNumberOfVerts() << " vertices, "
                                                                     << input->GetNumberOfLines()
                                                                     << " lines): nothing to paint.");
    return 0;
  }
  for (int f = 0; f < m; ++f)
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
  const vtkIdType k = cells ? numCells : n;
  mdcore::Points V(n, 3);
  for (vtkIdType p = 0; p < n; ++p)
  {
    input->GetPoint(p, V.row(p).data());
    if (!V.row(p).allFinite())
    {
      vtkErrorMacro("Input point " << p << " is not finite (" << V(p, 0) << " " << V(p, 1) << " " << V(p, 2)
                                   << "): PaintStiffness needs finite coordinates (fix or remove that point).");
      return 0;
    }
  }

  // ---- selection -> triangles
  std::vector<char> selectedTriangles(static_cast<size_t>(m), selection ? 0 : 1);
  if (selection)
  {
    std::vector<char> flags;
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
        vtkWarningMacro("Selection node " << node << ": " << beyond << ".");
      }
      for (int f = 0; f < m; ++f)
      {
        selectedTriangles[f] = selectedTriangles[f] || flags[f];
      }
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
    if (values->GetNumberOfTuples() != k)
    {
      vtkErrorMacro("Array '" << name << "' (" << AssociationName(this->Association) << ") has "
                              << values->GetNumberOfTuples() << " tuples; the input has " << k << " " << where
                              << "s: it cannot be painted (choose another ArrayName).");
      return 0;
    }
    for (vtkIdType i = 0; i < k; ++i)
    {
      old[i] = values->GetComponent(i, 0);
      if (!(std::isfinite(old[i]) && old[i] > 0.0))
      {
        vtkErrorMacro("Array '" << name << "' has the value " << old[i] << " at " << where << " " << i
                                << "; stiffness must be a finite number > 0.");
        return 0;
      }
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
    if (key != I.girthKey || I.girth.size() != n)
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
      ++this->GirthComputations;
    }
    vtkNew<vtkDoubleArray> radius;
    radius->SetArray(I.girth.data(), n, 1); // a view for Resample
    girthOut = Resample(radius, vtkDataObject::FIELD_ASSOCIATION_POINTS, this->Association, mesh);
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
      vtkErrorMacro("TextureArray '" << textureName << "' (" << AssociationName(association) << ") has "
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
    target =
      mdcore::remap(Resample(texture, association, this->Association, mesh), this->TextureRange, this->StiffnessRange);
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
      distance = Eigen::VectorXd::Constant(numCells, std::numeric_limits<double>::infinity());
      const Eigen::VectorXd faceD = mdcore::face_distance(tris.faces, D);
      for (int f = 0; f < m; ++f)
      {
        double& d = distance[tris.cellOfTriangle[f]];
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
    vtkErrorMacro("Painting '" << name << "' gives " << painted[bad] << " at " << where << " " << bad << " (old value "
                               << old[bad] << ", target " << target[bad]
                               << "): the result must be a finite number > 0.");
    return 0;
  }

  output->ShallowCopy(input);
  vtkNew<vtkDoubleArray> array;
  array->SetName(name.c_str());
  array->SetNumberOfTuples(k);
  std::copy(painted.data(), painted.data() + k, array->GetPointer(0));
  vtkDataSetAttributes* outData = cells ? static_cast<vtkDataSetAttributes*>(output->GetCellData())
                                        : static_cast<vtkDataSetAttributes*>(output->GetPointData());
  outData->RemoveArray(name.c_str());
  outData->AddArray(array);
  outData->SetActiveScalars(name.c_str());
  if (this->OutputGirth && this->Source == GIRTH)
  {
    vtkNew<vtkDoubleArray> g;
    g->SetName("Girth");
    g->SetNumberOfTuples(k);
    std::copy(girthOut.data(), girthOut.data() + k, g->GetPointer(0));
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
  os << indent << "GirthComputations: " << this->GirthComputations << "\n";
}
