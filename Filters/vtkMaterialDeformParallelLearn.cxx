// vtkLearnStiffness's parallel execution (mdparallel::LearnState, vtkMaterialDeformParallel.h).
// The first pass gathers the reference mesh to rank 0; every pass gathers its poses' points
// (one time step, or every pose connection) and rank 0 runs the filter's serial pass on the
// global reference and poses; the other ranks mirror its sequence state. After the last pass
// every rank gets the learned fields of its own points and cells, and builds port 1 (edges)
// from its own triangles.
//
// Collectives of one pass, in order (G: inside GatherMesh, S: inside ScatterResult):
// | step | collective           | who sends  | who receives | what data                                              |
// |------|----------------------|------------|--------------|--------------------------------------------------------|
// |      | steps 1-6 only on the first pass (no time steps, or time index 0)                                         |
// | 1 G  | AllReduce (MIN)      | every rank | every rank   | 1 int: the reference piece has point GlobalIds, or no  |
// |      |                      |            |              | points                                                 |
// | 2 G  | AllReduce (SUM)      | every rank | every rank   | 1 int: the reference piece has points                  |
// | 3 G  | AllReduce (MIN)      | every rank | every rank   | 6 doubles: min x, y, z, -max x, y, z of the piece;     |
// |      |                      |            |              | only if step 1 gave 0 and step 2 more than 1           |
// | 4 G  | vtkGenerateGlobalIds | every rank | every rank   | its own collectives (merged point ids); as step 3      |
// | 5 G  | Gather               | every rank | rank 0       | vtkPolyData: the reference piece's points, cells,      |
// |      |                      |            |              | global point ids, ghost flags, and a status int        |
// | 6 G  | Broadcast            | rank 0     | every rank   | 1 int: the global reference was assembled; 0 ends here |
// |      | steps 7-8 once per pose of the pass: the time step's, or each connection's in order                       |
// | 7    | AllReduce (MIN)      | every rank | every rank   | 1 int: the pose piece fits the reference piece; 0 ends |
// |      |                      |            |              | here                                                   |
// | 8    | GatherV              | every rank | rank 0       | doubles: the pose piece's points (3 per point)         |
// | 9    | Broadcast            | rank 0     | every rank   | 6 ints: serial result, CONTINUE_EXECUTING, time index, |
// |      |                      |            |              | in sequence, poses learned, has output; a failed       |
// |      |                      |            |              | result, a next time step or no output ends here        |
// | 10 S | Broadcast            | rank 0     | every rank   | vtkMultiProcessStream: ok (1), field count, each       |
// |      |                      |            |              | field's type, name, data type, components              |
// | 11 S | ScatterV             | rank 0     | every rank   | doubles: each learned field's tuples for the rank's    |
// |      |                      |            |              | own points or cells                                    |
#include "vtkMaterialDeformParallel.h"

#include "vtkMaterialDeformAdapter.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "Messages.h"

#include <algorithm>
#include <map>

namespace mdparallel
{
namespace
{
using SDDP = vtkStreamingDemandDrivenPipeline;

/// This rank's check of a pose piece against its reference piece (the pieces must be split
/// the same way: same local points and triangles). Empty string if it fits.
std::string CheckPosePiece(vtkPolyData* reference, vtkPolyData* pose)
{
  const vtkIdType np = reference ? reference->GetNumberOfPoints() : 0;
  const vtkIdType poseNp = pose ? pose->GetNumberOfPoints() : 0;
  if (poseNp != np)
  {
    return mdcore::cat("has ",
      poseNp,
      " points on this rank, the reference's piece ",
      np,
      ": in parallel the reference and the poses must be split into the same pieces (same points and triangles on "
      "each rank, e.g. the same reader of .pvtp pieces).");
  }
  if (np == 0)
  {
    return std::string();
  }
  vtkCellArray* a = reference->GetPolys();
  vtkCellArray* b = pose->GetPolys();
  if (a->GetNumberOfCells() != b->GetNumberOfCells() ||
      a->GetNumberOfConnectivityIds() != b->GetNumberOfConnectivityIds())
  {
    return mdcore::cat("has ",
      b->GetNumberOfCells(),
      " polygons on this rank, the reference's piece ",
      a->GetNumberOfCells(),
      ": poses need the reference's points and triangles, split the same way.");
  }
  vtkNew<vtkIdList> ia, ib;
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
  {
    a->GetCellAtId(c, ia);
    b->GetCellAtId(c, ib);
    bool same = ia->GetNumberOfIds() == ib->GetNumberOfIds();
    for (vtkIdType k = 0; same && k < ia->GetNumberOfIds(); ++k)
    {
      same = ia->GetId(k) == ib->GetId(k);
    }
    if (!same)
    {
      return mdcore::cat("differs from the reference in local polygon ",
        c,
        " of this rank's piece: poses need the reference's triangles, split the same way.");
    }
  }
  return std::string();
}

/// Collective (GatherV): one pose's points to rank 0, which gets the global pose (the global
/// reference's cells with them; else null).
vtkSmartPointer<vtkPolyData> GatherPose(vtkMultiProcessController* controller,
  const Assembly& reference,
  vtkPolyData* pose)
{
  const vtkIdType np = reference.localPoints;
  std::vector<double> coords(static_cast<size_t>(3 * np));
  for (vtkIdType p = 0; p < np; ++p)
  {
    pose->GetPoint(p, &coords[3 * p]);
  }
  std::vector<vtkIdType> lengths, offsets;
  std::vector<double> received;
  const bool root = controller->GetLocalProcessId() == 0;
  if (root)
  {
    for (const auto& points : reference.pointOfRank)
    {
      offsets.push_back(lengths.empty() ? 0 : offsets.back() + lengths.back());
      lengths.push_back(3 * static_cast<vtkIdType>(points.size()));
    }
    received.resize(static_cast<size_t>(std::max<vtkIdType>(offsets.back() + lengths.back(), 1)));
  }
  controller->GatherV(coords.empty() ? nullptr : coords.data(),
    received.empty() ? nullptr : received.data(),
    3 * np,
    lengths.empty() ? nullptr : lengths.data(),
    offsets.empty() ? nullptr : offsets.data(),
    0);
  if (!root)
  {
    return nullptr;
  }
  auto global = vtkSmartPointer<vtkPolyData>::New();
  global->CopyStructure(reference.mesh);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(reference.mesh->GetNumberOfPoints());
  for (size_t r = 0; r < reference.pointOfRank.size(); ++r)
  {
    const auto& pointOf = reference.pointOfRank[r];
    for (size_t p = 0; p < pointOf.size(); ++p)
    {
      points->SetPoint(pointOf[p], &received[offsets[r] + 3 * p]);
    }
  }
  global->SetPoints(points);
  return global;
}

/// Collective (per pose: AllReduce, then GatherV): this pass's poses (connection 0 at time
/// step `timeIndex`, or every connection if it is -1), each checked against the reference
/// piece on every rank (reported where it does not fit), then gathered; rank 0 gets the
/// global poses. False on every rank at the first pose that does not fit somewhere;
/// `fitsHere` tells whether it fits on this rank.
bool GatherPoses(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkPolyData* reference,
  const Assembly& assembly,
  vtkInformationVector* poses,
  int timeIndex,
  std::vector<vtkSmartPointer<vtkPolyData>>& global,
  bool& fitsHere)
{
  const int count = timeIndex >= 0 ? 1 : poses->GetNumberOfInformationObjects();
  for (int c = 0; c < count; ++c)
  {
    const int index = timeIndex >= 0 ? timeIndex : c;
    vtkPolyData* pose = vtkPolyData::GetData(poses, c);
    const std::string problem = CheckPosePiece(reference, pose);
    int mine = problem.empty() ? 1 : 0, all = 0;
    if (!problem.empty())
    {
      vtkErrorWithObjectMacro(
        self, << mdcore::cat("Pose ", index, " (rank ", controller->GetLocalProcessId(), "): ", problem));
    }
    controller->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
    if (!all)
    {
      fitsHere = problem.empty();
      return false;
    }
    global.push_back(GatherPose(controller, assembly, pose)); // null but on rank 0
  }
  return true;
}

/// Rank 0: runs the serial pass on the global reference and `poses` and fills the message
/// every rank takes: result, CONTINUE_EXECUTING, the sequence state, whether there is output.
void RunSerial(const SerialLearn& serial,
  vtkInformation* request,
  vtkInformationVector* poseInputs,
  vtkPolyData* reference,
  const std::vector<vtkSmartPointer<vtkPolyData>>& poses,
  vtkPolyData* globalOutput,
  vtkPolyData* globalEdges,
  int message[6])
{
  auto in0 = Holding(reference);
  auto in1 = vtkSmartPointer<vtkInformationVector>::New();
  const bool temporal = vtkMaterialDeformDetail::NumberOfTimeSteps(poseInputs) > 0;
  for (const auto& pose : poses)
  {
    vtkNew<vtkInformation> info;
    info->Set(vtkDataObject::DATA_OBJECT(), pose);
    if (temporal)
    {
      info->CopyEntry(poseInputs->GetInformationObject(0), SDDP::TIME_STEPS());
    }
    in1->Append(info);
  }
  vtkInformationVector* inputs[2] = { in0, in1 };
  vtkNew<vtkInformationVector> outputs;
  for (vtkPolyData* out : { globalOutput, globalEdges })
  {
    vtkNew<vtkInformation> info;
    info->Set(vtkDataObject::DATA_OBJECT(), out);
    outputs->Append(info);
  }
  const LearnPass pass = serial(request, inputs, outputs);
  message[0] = pass.result;
  message[1] = request->Has(SDDP::CONTINUE_EXECUTING()) ? request->Get(SDDP::CONTINUE_EXECUTING()) : 0;
  message[2] = pass.sequence.currentTimeIndex;
  message[3] = pass.sequence.inSequence ? 1 : 0;
  message[4] = pass.sequence.posesLearned;
  message[5] = (message[0] == 1 && !message[1] && globalOutput->GetNumberOfPoints() > 0) ? 1 : 0;
}

/// Port 1 on one rank: the edges of its own triangles, each once (sorted by local point pair);
/// a value is the mean of the per-face-edge values of the rank's faces on that edge (equal to
/// the serial mean of the edge's dual edges when all its faces are on the rank, always on a
/// manifold or boundary edge).
void LocalEdges(vtkPolyData* output, vtkPolyData* edges)
{
  std::vector<vtkDataArray*> fields;
  for (const char* name : { "BendingStiffness", "BendingStiffnessX", "BendingStiffnessY", "BendingStiffnessZ" })
  {
    vtkDataArray* a = output->GetCellData()->GetArray(name);
    if (a && a->GetNumberOfComponents() == 3)
    {
      fields.push_back(a);
    }
  }
  const vtkIdType offset = output->GetNumberOfVerts() + output->GetNumberOfLines();
  std::map<std::pair<vtkIdType, vtkIdType>, std::pair<std::vector<double>, int>> sums;
  vtkCellArray* polys = output->GetPolys();
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    polys->GetCellAtId(c, ids);
    for (int k = 0; ids->GetNumberOfIds() == 3 && k < 3; ++k)
    {
      const vtkIdType a = ids->GetId(k), b = ids->GetId((k + 1) % 3);
      auto& entry = sums[{ std::min(a, b), std::max(a, b) }];
      entry.first.resize(fields.size(), 0.0);
      for (size_t f = 0; f < fields.size(); ++f)
      {
        entry.first[f] += fields[f]->GetComponent(offset + c, k);
      }
      ++entry.second;
    }
  }
  vtkNew<vtkCellArray> lines;
  std::vector<vtkSmartPointer<vtkDoubleArray>> values;
  for (vtkDataArray* f : fields)
  {
    values.push_back(vtkSmartPointer<vtkDoubleArray>::New());
    values.back()->SetName(f->GetName());
    values.back()->SetNumberOfTuples(static_cast<vtkIdType>(sums.size()));
  }
  vtkIdType e = 0;
  for (const auto& entry : sums)
  {
    const vtkIdType pts[2] = { entry.first.first, entry.first.second };
    lines->InsertNextCell(2, pts);
    for (size_t f = 0; f < fields.size(); ++f)
    {
      values[f]->SetValue(e, entry.second.first[f] / entry.second.second);
    }
    ++e;
  }
  edges->SetPoints(output->GetPoints());
  edges->SetLines(lines);
  for (auto& v : values)
  {
    edges->GetCellData()->AddArray(v);
  }
  if (vtkDataArray* pointBending = output->GetPointData()->GetArray("BendingStiffness"))
  {
    edges->GetPointData()->AddArray(pointBending);
  }
}

/// Collective (ScatterResult): `output` becomes this rank's reference piece with its learned
/// fields, `edges` port 1 of its own triangles; rank 0 drops the global result.
bool ScatterLearned(vtkMultiProcessController* controller,
  vtkPolyData* reference,
  const Assembly& assembly,
  vtkPolyData* globalOutput,
  vtkPolyData* globalEdges,
  vtkPolyData* output,
  vtkPolyData* edges)
{
  if (reference)
  {
    output->ShallowCopy(reference);
  }
  if (!ScatterResult(controller, assembly, globalOutput, true, false, output))
  {
    return false;
  }
  if (controller->GetLocalProcessId() == 0)
  {
    globalOutput->Initialize(); // the global copy is not kept
    globalEdges->Initialize();
  }
  if (output->GetNumberOfPoints() > 0)
  {
    LocalEdges(output, edges);
  }
  return true;
}
} // namespace

LearnPass LearnState::Execute(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector,
  const SerialLearn& serial,
  LearnSequence sequence)
{
  const int rank = controller->GetLocalProcessId();
  vtkPolyData* reference = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* edges = vtkPolyData::GetData(outputVector, 1);
  const int steps = vtkMaterialDeformDetail::NumberOfTimeSteps(inputVector[1]);
  // Ends the sequence on every rank (the serial filter's stop(false)).
  const auto fail = [&](const char* what)
  {
    request->Remove(SDDP::CONTINUE_EXECUTING());
    output->Initialize();
    edges->Initialize();
    if (what)
    {
      vtkErrorWithObjectMacro(self, << mdcore::cat(what, " (rank ", rank, "); no output."));
    }
    return LearnPass{ 0, LearnSequence() };
  };
  if (steps == 0 || sequence.currentTimeIndex == 0)
  {
    output->Initialize();
    edges->Initialize();
    if (!GatherMesh(self, controller, reference, {}, true, this->Reference))
    {
      return fail(rank == 0 ? nullptr : "LearnStiffness: gathering the reference mesh failed (see rank 0)");
    }
  }

  std::vector<vtkSmartPointer<vtkPolyData>> globalPoses;
  bool fitsHere = true;
  if (!GatherPoses(self,
        controller,
        reference,
        this->Reference,
        inputVector[1],
        steps > 0 ? sequence.currentTimeIndex : -1,
        globalPoses,
        fitsHere))
  {
    return fail(fitsHere ? "LearnStiffness: a pose does not fit the reference on another rank" : nullptr);
  }

  // ---- rank 0 runs the serial pass on the global reference and poses; the others mirror it
  int message[6] = { 0, 0, 0, 0, 0, 0 };
  if (rank == 0)
  {
    RunSerial(serial,
      request,
      inputVector[1],
      this->Reference.mesh,
      globalPoses,
      this->GlobalOutput,
      this->GlobalEdges,
      message);
  }
  controller->Broadcast(message, 6, 0);
  request->Remove(SDDP::CONTINUE_EXECUTING());
  if (message[1])
  {
    request->Set(SDDP::CONTINUE_EXECUTING(), message[1]);
  }
  const LearnPass pass{ message[0], { message[2], message[3] != 0, message[4] } };
  if (message[0] != 1)
  {
    return fail(rank == 0 ? nullptr : "LearnStiffness failed on rank 0 (see its error)");
  }
  if (message[1])
  {
    return pass; // the next time step
  }
  if (!message[5])
  {
    output->Initialize(); // aborted
    edges->Initialize();
    return pass;
  }

  // ---- all poses seen: each rank's reference piece with its learned fields
  if (!ScatterLearned(controller, reference, this->Reference, this->GlobalOutput, this->GlobalEdges, output, edges))
  {
    return fail("LearnStiffness: sending the learned fields failed");
  }
  return pass;
}
} // namespace mdparallel
