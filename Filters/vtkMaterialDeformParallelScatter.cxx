// The scatter of the parallel path (vtkMaterialDeformParallelMesh.h): rank 0 sends every
// rank the results for its own points and cells, by the maps the gather made.
#include "vtkMaterialDeformParallelMesh.h"

#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkLogger.h"
#include "vtkMultiProcessController.h"
#include "vtkMultiProcessStream.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>

namespace mdparallel
{
namespace
{
/// What ScatterResult sends: the positions (no name) or a point or cell array.
struct Field
{
  int type;         // vtkDataObject::POINT or CELL
  std::string name; // empty: the points' positions
  int dataType;
  int components;
  vtkDataArray* source; // rank 0
};

/// Rank 0: the positions if `withPoints`, then the arrays of `globalOut` that it does not
/// pass through from `mesh`.
std::vector<Field> ResultFields(vtkPolyData* mesh, vtkPolyData* globalOut, bool withPoints)
{
  std::vector<Field> fields;
  if (withPoints)
  {
    fields.push_back({ vtkDataObject::POINT, std::string(), VTK_DOUBLE, 3, globalOut->GetPoints()->GetData() });
  }
  for (int type : { vtkDataObject::POINT, vtkDataObject::CELL })
  {
    vtkDataSetAttributes* out = globalOut->GetAttributes(type);
    for (int a = 0; a < out->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* array = out->GetArray(a);
      if (!array || !array->GetName() || mesh->GetAttributes(type)->GetAbstractArray(array->GetName()) == array)
      {
        continue; // passed through: the rank's own input has it
      }
      fields.push_back({ type, array->GetName(), array->GetDataType(), array->GetNumberOfComponents(), array });
    }
  }
  return fields;
}

/// Every rank: its positions and arrays from what ScatterV delivered (positions in the data
/// type of its own points).
void UnpackResults(const std::vector<double>& received,
  const Assembly& A,
  const std::vector<Field>& fields,
  vtkPolyData* output)
{
  size_t at = 0;
  for (const Field& f : fields)
  {
    const bool positions = f.name.empty();
    if (positions && !output->GetPoints())
    {
      continue; // no points: nothing was sent
    }
    const int dataType = positions ? output->GetPoints()->GetDataType() : f.dataType;
    vtkSmartPointer<vtkDataArray> array = vtk::TakeSmartPointer(vtkDataArray::CreateDataArray(dataType));
    array->SetName(positions ? "Points" : f.name.c_str());
    array->SetNumberOfComponents(f.components);
    const vtkIdType count = f.type == vtkDataObject::POINT ? A.localPoints : A.localCells;
    array->SetNumberOfTuples(count);
    for (vtkIdType i = 0; i < count; ++i)
    {
      for (int c = 0; c < f.components; ++c)
      {
        array->SetComponent(i, c, received[at++]);
      }
    }
    if (positions)
    {
      vtkNew<vtkPoints> points;
      points->SetData(array);
      output->SetPoints(points);
    }
    else
    {
      output->GetAttributes(f.type)->AddArray(array);
    }
  }
}
} // namespace

bool ScatterResult(vtkMultiProcessController* controller,
  const Assembly& A,
  vtkPolyData* globalOut,
  bool ok,
  bool withPoints,
  vtkPolyData* output)
{
  vtkLogScopeF(TRACE, "parallel: scatter the results");
  const int rank = controller->GetLocalProcessId();
  const int ranks = controller->GetNumberOfProcesses();
  std::vector<Field> fields = rank == 0 && ok ? ResultFields(A.mesh, globalOut, withPoints) : std::vector<Field>();
  vtkMultiProcessStream header;
  header << (ok ? 1 : 0) << static_cast<int>(fields.size());
  for (const Field& f : fields)
  {
    header << f.type << f.name << f.dataType << f.components;
  }
  controller->Broadcast(header, 0);
  int okFlag = 0, count = 0;
  header >> okFlag >> count;
  if (!okFlag)
  {
    return false;
  }
  fields.resize(static_cast<size_t>(count)); // rank 0 keeps its sources
  vtkIdType length = 0;
  for (Field& f : fields)
  {
    header >> f.type >> f.name >> f.dataType >> f.components;
    length += static_cast<vtkIdType>(f.components) * (f.type == vtkDataObject::POINT ? A.localPoints : A.localCells);
  }
  // Rank 0: per rank, each field's tuples for the rank's points or cells.
  const auto pack = [&](int r, std::vector<double>& out)
  {
    for (const Field& f : fields)
    {
      for (vtkIdType g : f.type == vtkDataObject::POINT ? A.pointOfRank[r] : A.cellOfRank[r])
      {
        for (int c = 0; c < f.components; ++c)
        {
          out.push_back(g >= 0 ? f.source->GetComponent(g, c) : 0.0);
        }
      }
    }
  };
  // The other ranks' tuples, sized once (at 1M faces a growing buffer's copies added 20 MB to
  // rank 0's peak); rank 0's own are packed after the scatter, once this buffer is freed (it
  // sends itself nothing): at 1M faces on 2 ranks, 20 MB less at rank 0's peak.
  std::vector<double> send;
  std::vector<vtkIdType> lengths(static_cast<size_t>(ranks), 0), offsets(static_cast<size_t>(ranks), 0);
  if (rank == 0)
  {
    size_t total = 0;
    for (int r = 1; r < ranks; ++r)
    {
      for (const Field& f : fields)
      {
        total += static_cast<size_t>(f.components) *
                 (f.type == vtkDataObject::POINT ? A.pointOfRank[r] : A.cellOfRank[r]).size();
      }
    }
    send.reserve(total);
    for (int r = 1; r < ranks; ++r)
    {
      offsets[r] = static_cast<vtkIdType>(send.size());
      pack(r, send);
      lengths[r] = static_cast<vtkIdType>(send.size()) - offsets[r];
    }
  }
  std::vector<double> received(static_cast<size_t>(rank == 0 ? 1 : std::max<vtkIdType>(length, 1)));
  controller->ScatterV(
    send.empty() ? nullptr : send.data(), received.data(), lengths.data(), offsets.data(), rank == 0 ? 0 : length, 0);
  if (rank == 0)
  {
    std::vector<double>().swap(send);
    received.clear();
    received.reserve(static_cast<size_t>(length));
    pack(0, received);
  }
  UnpackResults(received, A, fields, output);
  return true;
}
} // namespace mdparallel
