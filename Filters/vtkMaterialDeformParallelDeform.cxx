// vtkMaterialDeform's parallel execution (mdparallel::DeformState, vtkMaterialDeformParallel.h).
// A re-preparation (any rank's cache key changed) gathers the mesh and the selections to rank
// 0, which prepares on the global mesh; every execution then deforms on rank 0 and sends each
// rank its points and cell fields. Selections are evaluated on each rank (their ids are per
// process) into per-point or per-cell flags, gathered with the mesh.
//
// Collectives of one execution, in order (G: inside GatherMesh, S: inside ScatterResult):
// | step | collective           | who sends  | who receives | what data                                              |
// |------|----------------------|------------|--------------|--------------------------------------------------------|
// | 0    | Broadcast            | rank 0     | every rank   | 1 int: ParallelSolver is Distributed (MUMPS)           |
// | 1    | AllReduce (MAX)      | every rank | every rank   | 1 int: this rank's cache key changed                   |
// |      | steps 2-8 only if step 1 gave 1 (re-prepare)                                                              |
// | 2 G  | AllReduce (MIN)      | every rank | every rank   | 1 int: the piece has point GlobalIds, or no points     |
// | 3 G  | AllReduce (SUM)      | every rank | every rank   | 1 int: the piece has points                            |
// | 4 G  | AllReduce (MIN)      | every rank | every rank   | 6 doubles: min x, y, z, -max x, y, z of the piece;     |
// |      |                      |            |              | only if step 2 gave 0 and step 3 more than 1           |
// | 5 G  | vtkGenerateGlobalIds | every rank | every rank   | its own collectives (merged point ids); as step 4      |
// | 6 G  | Gather               | every rank | rank 0       | vtkPolyData: the piece's points, cells, global point   |
// |      |                      |            |              | ids, the arrays the filter reads, the selection flags, |
// |      |                      |            |              | ghost flags, and a status int                          |
// | 7 G  | Broadcast            | rank 0     | every rank   | 1 int: the global mesh was assembled                   |
// | D    | MPI_Bcast + MUMPS    | rank 0     | every rank   | Distributed only, after step 7 if the mesh was         |
// |      |                      |            |              | assembled and before step 9: rank 0's MUMPS calls, each |
// |      |                      |            |              | announced by an op code (DistributedSolver.h), ended by |
// |      |                      |            |              | `end` on every path                                    |
// | 8    | Broadcast            | rank 0     | every rank   | 2 ints: status (1 prepared, 0 failed, 2 aborted) and   |
// |      |                      |            |              | number of anchors; a status other than 1 ends here     |
// | 9 S  | Broadcast            | rank 0     | every rank   | vtkMultiProcessStream: deform ok, field count, each    |
// |      |                      |            |              | field's type, name, data type, components (the first,  |
// |      |                      |            |              | unnamed: the points); not ok ends here                 |
// | 10 S | ScatterV             | rank 0     | every rank   | doubles: each field's tuples for the rank's own points |
// |      |                      |            |              | or cells (the deformed points: 3 per point)            |
#include "vtkMaterialDeformParallel.h"

#include "vtkMaterialDeformAdapter.h"

#include "DistributedSolver.h"
#include "LargeBuffer.h"

#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkLogger.h"
#include "vtkMultiProcessController.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSelection.h"
#include "vtkSelectionNode.h"
#include "vtkUnsignedCharArray.h"

#ifdef MATERIALDEFORM_HAVE_MUMPS
#include "vtkMPI.h"
#include "vtkMPICommunicator.h"
#endif

namespace mdparallel
{
namespace
{
/// This rank's flags of one selection node, by the serial rule
/// (vtkMaterialDeformDetail::SelectedPointsOrCells), added to `piece` (a shallow copy of
/// `input`) as array `name` + "P" (per point) or "C" (per cell), listed in `arrays`. A node
/// limited to another process (PROCESS_ID) selects nothing here.
void AddFlags(vtkPolyData* input,
  vtkSelectionNode* node,
  const std::string& name,
  int rank,
  vtkPolyData* piece,
  std::vector<ArrayChoice>& arrays)
{
  const bool onPoints = vtkMaterialDeformDetail::MarksPoints(node);
  const int type = onPoints ? vtkDataObject::POINT : vtkDataObject::CELL;
  const vtkIdType count = input->GetNumberOfElements(type);
  vtkNew<vtkUnsignedCharArray> values;
  values->SetName((name + (onPoints ? "P" : "C")).c_str());
  values->SetNumberOfTuples(count);
  values->Fill(0);
  piece->GetAttributes(type)->AddArray(values);
  arrays.emplace_back(
    values->GetName(), onPoints ? vtkDataObject::FIELD_ASSOCIATION_POINTS : vtkDataObject::FIELD_ASSOCIATION_CELLS);
  vtkInformation* props = node->GetProperties();
  if (count == 0 || (props->Has(vtkSelectionNode::PROCESS_ID()) && props->Get(vtkSelectionNode::PROCESS_ID()) >= 0 &&
                      props->Get(vtkSelectionNode::PROCESS_ID()) != rank))
  {
    return;
  }
  // A standalone vtkExtractSelection runs as piece 0 and would drop a node of another
  // PROCESS_ID: the node applies to this rank, so drop the property.
  vtkNew<vtkSelectionNode> copy;
  copy->ShallowCopy(node);
  copy->GetProperties()->Remove(vtkSelectionNode::PROCESS_ID());
  const std::vector<char> selected = vtkMaterialDeformDetail::SelectedPointsOrCells(input, copy, onPoints);
  for (vtkIdType i = 0; i < count; ++i)
  {
    values->SetValue(i, selected[i]);
  }
}

/// Rank 0: the global selection from the assembled flags "<prefix><node>P|C" (removed from
/// the mesh): one INDICES node per input node, of global point or cell ids.
vtkSmartPointer<vtkSelection> GlobalSelection(vtkPolyData* mesh, const std::string& prefix)
{
  auto selection = vtkSmartPointer<vtkSelection>::New();
  for (int node = 0;; ++node)
  {
    const std::string name = prefix + std::to_string(node);
    vtkDataArray* points = mesh->GetPointData()->GetArray((name + "P").c_str());
    vtkDataArray* cells = mesh->GetCellData()->GetArray((name + "C").c_str());
    if (!points && !cells)
    {
      // A node every rank left empty still has its (empty) array unless no rank has data.
      break;
    }
    vtkNew<vtkSelectionNode> global;
    global->SetContentType(vtkSelectionNode::INDICES);
    global->SetFieldType(points ? vtkSelectionNode::POINT : vtkSelectionNode::CELL);
    vtkDataArray* flags = points ? points : cells;
    vtkNew<vtkIdTypeArray> ids;
    for (vtkIdType i = 0; i < flags->GetNumberOfTuples(); ++i)
    {
      if (flags->GetTuple1(i) != 0)
      {
        ids->InsertNextValue(i);
      }
    }
    global->SetSelectionList(ids);
    selection->AddNode(global);
    mesh->GetPointData()->RemoveArray((name + "P").c_str());
    mesh->GetCellData()->RemoveArray((name + "C").c_str());
  }
  return selection;
}

/// Rank 0 runs serial (its MUMPS calls inside a session), the other ranks serve them; without
/// comm only rank 0 runs serial. Returns serial's result on rank 0, true elsewhere.
bool RunOnRankZero(int rank, void* comm, const std::function<bool()>& serial)
{
  if (!comm)
  {
    return rank == 0 ? serial() : true;
  }
  if (rank != 0)
  {
    mdcore::distributed_serve(comm);
    return true;
  }
  mdcore::DistributedSession session(comm); // its end releases the other ranks on every path
  return serial();
}
} // namespace

void* DistributedComm(vtkMultiProcessController* controller)
{
#ifdef MATERIALDEFORM_HAVE_MUMPS
  auto* communicator = controller ? vtkMPICommunicator::SafeDownCast(controller->GetCommunicator()) : nullptr;
  if (communicator && communicator->GetNumberOfProcesses() > 1 && communicator->GetMPIComm())
  {
    return communicator->GetMPIComm()->GetHandle();
  }
#else
  (void)controller;
#endif
  return nullptr;
}

int DeformState::Prepare(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkPolyData* input,
  vtkSelection* selection,
  vtkSelection* region,
  const std::vector<ArrayChoice>& arrays,
  const DeformSteps& steps,
  int& numAnchors)
{
  const int rank = controller->GetLocalProcessId();
  // Selections are evaluated here (their ids are per process) and travel as flag arrays.
  vtkNew<vtkPolyData> piece;
  piece->ShallowCopy(input);
  std::vector<ArrayChoice> withFlags = arrays;
  const auto addAll = [&](vtkSelection* s, const char* prefix)
  {
    for (unsigned int node = 0; s && node < s->GetNumberOfNodes(); ++node)
    {
      const std::string name = std::string(FlagPrefix) + prefix + std::to_string(node);
      AddFlags(input, s->GetNode(node), name, rank, piece, withFlags);
    }
  };
  addAll(selection, "S");
  addAll(region, "R");
  int status = GatherMesh(self, controller, piece, withFlags, true, this->Mesh) ? 1 : 0;
  if (status) // the same on every rank (GatherMesh's last broadcast)
  {
    const auto serial = [&]()
    {
      this->Selection = selection ? GlobalSelection(this->Mesh.mesh, std::string(FlagPrefix) + "S") : nullptr;
      this->Region = region ? GlobalSelection(this->Mesh.mesh, std::string(FlagPrefix) + "R") : nullptr;
      auto in0 = Holding(this->Mesh.mesh), in1 = Holding(this->Selection), in2 = Holding(this->Region);
      vtkInformationVector* inputs[3] = { in0, in1, in2 };
      return steps.prepare(this->Mesh.mesh, this->Selection, inputs);
    };
    if (!RunOnRankZero(rank, this->Comm, serial))
    {
      status = steps.aborted() ? 2 : 0;
    }
  }
  // The preparation's freed analysis buffers back to the system before the solves allocate
  // theirs: at 1M faces on 2 ranks, 70 MB of rank 0's resident set (README, Distributed solve).
  mdcore::release_free_memory();
  int message[2] = { status, numAnchors };
  controller->Broadcast(message, 2, 0);
  numAnchors = message[1];
  return message[0];
}

int DeformState::Execute(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkPolyData* input,
  vtkSelection* selection,
  vtkSelection* region,
  const std::vector<ArrayChoice>& arrays,
  bool changed,
  const DeformSteps& steps,
  vtkPolyData* output,
  bool& valid,
  int& numAnchors)
{
  const int rank = controller->GetLocalProcessId();
  // The previous execution's arrays, freed before this one allocates its own.
  output->Initialize();
  // ---- rank 0's choice of solver (a rank that disagreed would wait in another collective)
  int distributed = steps.distributed ? 1 : 0;
  controller->Broadcast(&distributed, 1, 0);
  this->Comm = distributed ? DistributedComm(controller) : nullptr;
  // ---- the cache decision is collective: re-prepare if any rank's key changed
  int mine = changed ? 1 : 0, any = 0;
  controller->AllReduce(&mine, &any, 1, vtkCommunicator::MAX_OP);
  if (any)
  {
    valid = false;
    const int status = this->Prepare(self, controller, input, selection, region, arrays, steps, numAnchors);
    if (status != 1)
    {
      output->Initialize();
      if (status == 0 && rank != 0)
      {
        vtkErrorWithObjectMacro(self,
          << mdcore::cat("MaterialDeform failed on another rank (rank 0, or the rank whose error precedes this one, "
                         "says why); no "
                         "output on rank ",
               rank,
               "."));
      }
      return status == 2 ? 1 : 0;
    }
    valid = true;
  }

  // ---- blend + back-substitution on rank 0, then each rank's points and cell fields
  vtkNew<vtkPolyData> globalOut;
  bool ok = true;
  {
    vtkLogScopeF(TRACE, "parallel: deform on rank 0");
    ok = RunOnRankZero(rank, this->Comm, [&]() { return steps.deform(this->Mesh.mesh, globalOut); });
  }
  output->ShallowCopy(input);
  const bool scattered = ScatterResult(controller, this->Mesh, globalOut, ok, true, output);
  globalOut->Initialize(); // the deformed global mesh: rank 0's largest buffer of an execution
  if (!scattered)
  {
    output->Initialize();
    if (rank != 0)
    {
      vtkErrorWithObjectMacro(
        self, << mdcore::cat("The parallel solve failed on rank 0 (see its error); no output on rank ", rank, "."));
    }
    return 0;
  }
  return 1;
}
} // namespace mdparallel
