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
// The global mesh, its gather and the scatter of the results are shared
// (vtkMaterialDeformParallelMesh.h); the two protocols are vtkMaterialDeformParallelDeform.cxx
// (DeformState) and vtkMaterialDeformParallelLearn.cxx (LearnState), each with its sequence
// of collectives in its header comment.
#ifndef vtkMaterialDeformParallel_h
#define vtkMaterialDeformParallel_h

#include "vtkMaterialDeformParallelMesh.h"

#include "vtkNew.h"

#include <functional>

class vtkInformation;
class vtkInformationVector;
class vtkSelection;

namespace mdparallel
{
/// vtkMaterialDeform's serial steps, called on rank 0 with the global mesh.
struct DeformSteps
{
  std::function<bool(vtkPolyData*, vtkSelection*, vtkInformationVector**)> prepare;
  std::function<bool(vtkPolyData*, vtkPolyData*)> deform;
  std::function<bool()> aborted; ///< GetAbortOutput() after a failed prepare
  /// ParallelSolver Distributed: rank 0's serial steps solve with MUMPS over every rank
  /// (rank 0's value counts).
  bool distributed = false;
};

/// The controller's MPI_Comm (its address, for mdcore::DistributedSession) if this build has
/// MUMPS and the controller runs more than one MPI process; else nullptr.
void* DistributedComm(vtkMultiProcessController* controller);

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
  /// Collective: gathers the mesh and the selections, prepares on rank 0. Returns the
  /// broadcast status: 1 prepared, 0 failed, 2 aborted.
  int Prepare(vtkObject* self,
    vtkMultiProcessController* controller,
    vtkPolyData* input,
    vtkSelection* selection,
    vtkSelection* region,
    const std::vector<ArrayChoice>& arrays,
    const DeformSteps& steps,
    int& numAnchors);

  Assembly Mesh;
  vtkSmartPointer<vtkSelection> Selection, Region;
  void* Comm = nullptr; ///< this execution's DistributedComm, or nullptr (Gather)
};

/// vtkLearnStiffness's temporal-sequence state (CurrentTimeIndex, InSequence,
/// NumberOfPosesLearned): rank 0's serial pass changes it, and every rank takes rank 0's.
struct LearnSequence
{
  int currentTimeIndex = 0;
  bool inSequence = false;
  int posesLearned = 0;
};

/// A pass's RequestData return value and the sequence state after it.
struct LearnPass
{
  int result = 0;
  LearnSequence sequence;
};

/// The filter's serial RequestData, run on rank 0 with the global reference and poses.
using SerialLearn = std::function<LearnPass(vtkInformation*, vtkInformationVector**, vtkInformationVector*)>;

/// The parallel state of one vtkLearnStiffness.
class LearnState
{
public:
  /// Collective; called by RequestData on every rank (one call per pass of a temporal
  /// sequence) with the filter's sequence state; the filter takes the returned one.
  LearnPass Execute(vtkObject* self,
    vtkMultiProcessController* controller,
    vtkInformation* request,
    vtkInformationVector** inputVector,
    vtkInformationVector* outputVector,
    const SerialLearn& serial,
    LearnSequence sequence);

private:
  Assembly Reference;
  vtkNew<vtkPolyData> GlobalOutput, GlobalEdges;
};
} // namespace mdparallel

#endif
