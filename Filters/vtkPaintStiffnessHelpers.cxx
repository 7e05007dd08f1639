#include "vtkPaintStiffnessHelpers.h"

#include "vtkAlgorithm.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include "SurfaceDistance.h"

#include <algorithm>
#include <cmath>
#include <limits>

using namespace vtkMaterialDeformDetail;

namespace vtkPaintStiffnessDetail
{
Eigen::VectorXd Resample(vtkDataArray* array, int from, int to, vtkPolyData* mesh, const Triangulation& tris)
{
  const vtkIdType numPoints = mesh->GetNumberOfPoints(), numCells = mesh->GetNumberOfCells();
  const Welding& weld = tris.weld;
  const Eigen::Index numVertices = weld.NumberOfVertices();
  if (from == to)
  {
    if (from == vtkDataObject::FIELD_ASSOCIATION_POINTS)
    {
      return PointValues(array, tris, 0);
    }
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

vtkIdType FirstNonFinitePoint(vtkPolyData* input, double x[3])
{
  for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
  {
    input->GetPoint(p, x);
    if (!(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2])))
    {
      return p;
    }
  }
  return -1;
}

std::vector<char> SelectedElements(const std::vector<char>& selectedTriangles,
  const Triangulation& tris,
  bool cells,
  vtkIdType count)
{
  std::vector<char> selected(static_cast<size_t>(count), 0);
  for (Eigen::Index f = 0; f < tris.faces.rows(); ++f)
  {
    if (!selectedTriangles[f])
    {
      continue;
    }
    if (cells)
    {
      selected[tris.cellOfTriangle[f]] = 1;
      continue;
    }
    for (int c = 0; c < 3; ++c)
    {
      selected[tris.faces(f, c)] = 1;
    }
  }
  return selected;
}

std::vector<std::pair<const void*, vtkMTimeType>> GirthKey(vtkPolyData* input)
{
  std::vector<std::pair<const void*, vtkMTimeType>> key;
  const auto addArray = [&key](vtkObject* o) { key.emplace_back(o, o ? o->GetMTime() : 0); };
  addArray(input->GetPoints()->GetData());
  for (vtkCellArray* c : { input->GetPolys(), input->GetStrips() })
  {
    addArray(c ? c->GetOffsetsArray() : nullptr);
    addArray(c ? c->GetConnectivityArray() : nullptr);
  }
  return key;
}

Eigen::VectorXd CellDistances(const Triangulation& unwelded,
  const Welding& weld,
  const Eigen::VectorXd& D,
  vtkIdType numCells)
{
  mdcore::Faces corners(unwelded.faces.rows(), 3);
  for (Eigen::Index f = 0; f < corners.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      corners(f, c) = weld.vertexOfPoint[unwelded.faces(f, c)];
    }
  }
  Eigen::VectorXd distance = Eigen::VectorXd::Constant(numCells, std::numeric_limits<double>::infinity());
  const Eigen::VectorXd faceD = mdcore::face_distance(corners, D);
  for (Eigen::Index f = 0; f < corners.rows(); ++f)
  {
    double& d = distance[unwelded.cellOfTriangle[f]];
    d = std::min(d, faceD[f]);
  }
  return distance;
}

mdcore::ProgressFunction ProgressOf(vtkAlgorithm* self)
{
  return [self](double f)
  {
    self->UpdateProgress(f);
    return !self->CheckAbort();
  };
}
} // namespace vtkPaintStiffnessDetail
