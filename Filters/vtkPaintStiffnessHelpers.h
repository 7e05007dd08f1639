// Private to vtkPaintStiffness: the helpers of its steps (resampling arrays, selected
// elements, cell distances, the girth cache key, progress).
#ifndef vtkPaintStiffnessHelpers_h
#define vtkPaintStiffnessHelpers_h

#include "vtkMaterialDeformAdapter.h"

#include "MeshTypes.h"

#include <utility>
#include <vector>

class vtkAlgorithm;
class vtkDataArray;
class vtkPolyData;

namespace vtkPaintStiffnessDetail
{
/// The value of `array` (point values: one per input point) for every element of the
/// association `to` (cells, or vertices of the welding), from its own association `from`: as
/// is (points to vertices: PointValues), the mean of a cell's points, or the mean of the cells
/// that use any point of a vertex.
Eigen::VectorXd Resample(vtkDataArray* array,
  int from,
  int to,
  vtkPolyData* mesh,
  const vtkMaterialDeformDetail::Triangulation& tris);

/// The first value that is not finite and > 0, or -1.
vtkIdType FirstNonPositive(const Eigen::VectorXd& v);

/// The first point with a non-finite coordinate (its coordinates in x), or -1.
vtkIdType FirstNonFinitePoint(vtkPolyData* input, double x[3]);

/// The painted elements (cells, or vertices of the welding; `count` of them) of the selected
/// triangles: a triangle's cell, or its three vertices.
std::vector<char> SelectedElements(const std::vector<char>& selectedTriangles,
  const vtkMaterialDeformDetail::Triangulation& tris,
  bool cells,
  vtkIdType count);

/// What the girth was computed from: the points' and cells' arrays, by (object, MTime).
std::vector<std::pair<const void*, vtkMTimeType>> GirthKey(vtkPolyData* input);

/// A cell's distance is the least of its triangles' centroid distances, over every triangle of
/// the input (`unwelded`, in point ids; also those whose corners merged), from the distances D
/// of the vertices of `weld`.
Eigen::VectorXd CellDistances(const vtkMaterialDeformDetail::Triangulation& unwelded,
  const vtkMaterialDeformDetail::Welding& weld,
  const Eigen::VectorXd& D,
  vtkIdType numCells);

/// The progress of a core computation as the filter's (within its progress shift and scale);
/// false (stop) once the filter is aborted.
mdcore::ProgressFunction ProgressOf(vtkAlgorithm* self);
} // namespace vtkPaintStiffnessDetail

#endif
