// Private to the MaterialDeform::Filters module: the parallel (MPI) execution of
// vtkMaterialDeform (and its subclasses) and vtkLearnStiffness.
//
// The solves are global, so with more than one process every rank sends its piece to rank 0,
// which assembles the whole mesh, runs the filter's serial code on it, and sends every rank
// the results for its own points and cells; each rank's output is its input piece with those
// results (same cells, same points). Everything goes through vtkMultiProcessController
// collectives (Gather, GatherV, ScatterV, Broadcast, AllReduce), and every rank takes part in
// the same collectives in the same order on every path (success, error, abort).
//
// Global mesh (rank 0):
// - points: the union of the pieces' points, merged by global point id (the input's point
//   GlobalIds if every rank has them, else vtkGenerateGlobalIds, which merges coincident
//   points), in increasing global id order;
// - cells: vertices, then lines, then polygons, then strips (vtkPolyData's own cell order);
//   within each, rank order, then the rank's local order. Ghost cells (vtkGhostType
//   DUPLICATECELL) are left out (their owner sends them); on output a ghost cell takes the
//   values of the owned cell with the same global points.
#ifndef vtkMaterialDeformParallel_h
#define vtkMaterialDeformParallel_h

#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <functional>
#include <string>
#include <utility>
#include <vector>

class vtkInformation;
class vtkInformationVector;
class vtkMultiProcessController;
class vtkObject;
class vtkPolyData;
class vtkSelection;

namespace vtkMaterialDeformParallel
{
/// True when `controller` runs more than one process.
bool IsParallel(vtkMultiProcessController* controller);

/// (name, vtkDataObject::FIELD_ASSOCIATION_POINTS or _CELLS) of an array a filter reads.
using ArrayChoice = std::pair<std::string, int>;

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
/// in `arrays`, plus any point or cell array of `flags`, a polydata holding only per-point or
/// per-cell flag arrays of `input`, may be null) to rank 0 and assembles it there (see above).
/// `localOk` false: this rank already reported an error. Returns the collective outcome on
/// every rank; on false rank 0 has reported why.
bool GatherMesh(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkPolyData* input,
  const std::vector<ArrayChoice>& arrays,
  vtkPolyData* flags,
  bool localOk,
  Assembly& assembly);

/// Collective. Rank 0 broadcasts `ok`; if true, it sends every rank, for its own points and
/// cells, the positions of `globalOut` (if `points`) and every point or cell array of
/// `globalOut` that is not the same array object as in `assembly.mesh` (what the filter
/// added or replaced); each rank writes them into `output` (a shallow copy of its input).
/// Returns the broadcast `ok`.
bool ScatterResult(vtkMultiProcessController* controller,
  const Assembly& assembly,
  vtkPolyData* globalOut,
  bool ok,
  bool points,
  vtkPolyData* output);

/// vtkMaterialDeform's serial steps, called on rank 0 with the global mesh.
struct DeformSteps
{
  std::function<bool(vtkPolyData*, vtkSelection*, vtkInformationVector**)> prepare;
  std::function<bool(vtkPolyData*, vtkPolyData*)> deform;
  std::function<bool()> aborted; ///< GetAbortOutput() after a failed prepare
};

/// The parallel state of one vtkMaterialDeform: the global mesh (rank 0) between executions.
class DeformState
{
public:
  /// Collective; called by RequestData on every rank. `changed`: this rank's cache key
  /// changed (the decision to re-prepare is the OR over ranks). `valid` is set to whether
  /// the factorizations (rank 0) match the current input afterwards; `numAnchors` is
  /// broadcast from rank 0. Returns RequestData's return value.
  int Execute(vtkObject* self,
    vtkMultiProcessController* controller,
    vtkPolyData* input,
    vtkSelection* selection,
    vtkSelection* region,
    const std::vector<ArrayChoice>& arrays,
    bool changed,
    const DeformSteps& steps,
    vtkPolyData* output,
    bool& valid,
    int& numAnchors);

private:
  Assembly Mesh;
  vtkSmartPointer<vtkSelection> Selection, Region;
};

/// The parallel state of one vtkLearnStiffness.
class LearnState
{
public:
  /// The filter's state that rank 0's serial pass changes and the other ranks mirror.
  struct Members
  {
    int& currentTimeIndex;
    bool& inSequence;
    int& posesLearned;
  };
  /// Collective; called by RequestData on every rank (one call per pass of a temporal
  /// sequence). `serial` runs the filter's serial RequestData on rank 0 with the global
  /// reference and poses. Returns RequestData's return value.
  int Execute(vtkObject* self,
    vtkMultiProcessController* controller,
    vtkInformation* request,
    vtkInformationVector** inputVector,
    vtkInformationVector* outputVector,
    const std::function<int(vtkInformation*, vtkInformationVector**, vtkInformationVector*)>& serial,
    Members members);

private:
  Assembly Reference;
  vtkNew<vtkPolyData> GlobalOutput, GlobalEdges;
};
} // namespace vtkMaterialDeformParallel

#endif
