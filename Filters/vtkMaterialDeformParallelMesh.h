// Private to the MaterialDeform::Filters module: what the two parallel protocols
// (vtkMaterialDeformParallelDeform.cxx, vtkMaterialDeformParallelLearn.cxx) share: every
// rank's piece to one global mesh on rank 0 (vtkMaterialDeformParallelGather.cxx), and the
// results for each rank's own points and cells back (vtkMaterialDeformParallelScatter.cxx).
//
// Global mesh (rank 0):
// - points: the union of the pieces' points, merged by global point id (the input's point
//   GlobalIds if every rank has them, else vtkGenerateGlobalIds, which merges coincident
//   points), in increasing global id order; a shared point at its first piece's position;
// - cells: vertices, then lines, then polygons, then strips (vtkPolyData's own cell order);
//   within each, rank order, then the rank's local order. Ghost cells (vtkGhostType
//   DUPLICATECELL) are left out (their owner sends them); on output a ghost cell takes the
//   values of the owned cell with the same global points.
#ifndef vtkMaterialDeformParallelMesh_h
#define vtkMaterialDeformParallelMesh_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <string>
#include <utility>
#include <vector>

class vtkDataObject;
class vtkInformationVector;
class vtkMultiProcessController;
class vtkObject;
class vtkPolyData;

namespace mdparallel
{
/// True when `controller` runs more than one process.
bool IsParallel(vtkMultiProcessController* controller);

/// (name, vtkDataObject::FIELD_ASSOCIATION_POINTS or _CELLS) of an array a filter reads.
using ArrayChoice = std::pair<std::string, int>;

/// Arrays whose names start with it are flags (per point or per cell, 0 or 1): GatherMesh
/// ORs them over the pieces sharing a point, and a piece may lack them.
constexpr const char* FlagPrefix = "vtkMDFlag";

/// The pieces of every rank, assembled on rank 0.
struct Assembly
{
  vtkSmartPointer<vtkPolyData> mesh;               ///< rank 0: the global mesh
  std::vector<std::vector<vtkIdType>> pointOfRank; ///< rank 0: per rank, global point of each local point
  std::vector<std::vector<vtkIdType>> cellOfRank;  ///< rank 0: per rank, global cell of each local cell (-1: none)
  vtkIdType localPoints = 0;                       ///< every rank: its piece's point count
  vtkIdType localCells = 0;                        ///< every rank: its piece's cell count
};

/// Collective. Gathers every rank's `input` (points, cells, ghost flags and the arrays named
/// in `arrays`) to rank 0 and assembles it there (see above). `localOk` false: this rank
/// already reported an error. Returns the collective outcome on every rank; on false rank 0
/// has reported why. Collectives: AllReduce (MIN) of whether the piece has point GlobalIds,
/// AllReduce (SUM) of whether it has points; if some rank lacks GlobalIds and more than one
/// has points, AllReduce (MIN) of the bounds and vtkGenerateGlobalIds; Gather of the pieces
/// to rank 0; Broadcast of the outcome from rank 0.
bool GatherMesh(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkPolyData* input,
  const std::vector<ArrayChoice>& arrays,
  bool localOk,
  Assembly& assembly);

/// Collective. Rank 0 sends every rank, for its own points and cells, the positions of
/// `globalOut` (if `points`) and every point or cell array of `globalOut` that is not the same
/// array object as in `assembly.mesh` (what the filter added or replaced), if `ok`; each rank
/// writes them into `output` (a shallow copy of its input). Returns `ok` (rank 0's) on every
/// rank. Collectives: Broadcast from rank 0 of `ok` and the fields; if `ok`, ScatterV from
/// rank 0 of the values.
bool ScatterResult(vtkMultiProcessController* controller,
  const Assembly& assembly,
  vtkPolyData* globalOut,
  bool ok,
  bool points,
  vtkPolyData* output);

/// An information vector holding one data object (the shape RequestData reads).
vtkSmartPointer<vtkInformationVector> Holding(vtkDataObject* data);
} // namespace mdparallel

#endif
