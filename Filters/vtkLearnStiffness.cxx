#include "vtkLearnStiffness.h"

#include "vtkMaterialDeformAdapter.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkLogger.h"
#include "vtkMaterialDeformParallel.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "LearnStiffness.h"
#include "Parallel.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkLearnStiffness);
vtkCxxSetObjectMacro(vtkLearnStiffness, Controller, vtkMultiProcessController);

using SDDP = vtkStreamingDemandDrivenPipeline;

namespace
{
/// A core message as a sentence: capital first letter, final period.
std::string Sentence(std::string text)
{
  if (!text.empty())
  {
    text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
    if (text.back() != '.')
    {
      text += '.';
    }
  }
  return text;
}

/// Why `mesh` is not all triangles (a strip, or a poly of another size, naming its cell), or
/// empty if it is.
std::string NotTriangles(vtkPolyData* mesh, const std::string& what)
{
  const vtkIdType cellOffset = mesh->GetNumberOfVerts() + mesh->GetNumberOfLines();
  if (mesh->GetNumberOfStrips() > 0)
  {
    return mdcore::cat(what,
      ": cell ",
      cellOffset + mesh->GetNumberOfPolys(),
      " is a triangle strip; LearnStiffness needs triangles (apply Triangulate first).");
  }
  vtkCellArray* polys = mesh->GetPolys();
  if (polys->GetNumberOfCells() > 0 && polys->IsHomogeneous() != 3)
  {
    const auto it = vtk::TakeSmartPointer(polys->NewIterator());
    vtkIdType id = cellOffset;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++id)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      it->GetCurrentCell(npts, pts);
      if (npts != 3)
      {
        return mdcore::cat(
          what, ": cell ", id, " has ", npts, " points; LearnStiffness needs triangles (apply Triangulate first).");
      }
    }
  }
  return {};
}

/// Why a pose's triangles (`faces`, its first poly is cell `offset`) are not the reference's
/// (`reference`, from cell `referenceOffset`), or empty if they are.
std::string TriangleMismatch(const std::string& name,
  const mdcore::Faces& faces,
  vtkIdType offset,
  const mdcore::Faces& reference,
  vtkIdType referenceOffset)
{
  if (faces.rows() != reference.rows())
  {
    return mdcore::cat(name,
      " has ",
      faces.rows(),
      " triangles; the reference has ",
      reference.rows(),
      ": poses need the reference's triangles.");
  }
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
  {
    if (faces.row(f) != reference.row(f))
    {
      return mdcore::cat(name,
        ": cell ",
        offset + f,
        " is the triangle (",
        faces(f, 0),
        ", ",
        faces(f, 1),
        ", ",
        faces(f, 2),
        "), the reference's cell ",
        referenceOffset + f,
        " is (",
        reference(f, 0),
        ", ",
        reference(f, 1),
        ", ",
        reference(f, 2),
        "): poses need the reference's triangles.");
    }
  }
  return {};
}

/// The name of pose `index` in messages: its connection, or its time step.
std::string PoseName(vtkInformationVector* poses, int steps, int index)
{
  if (steps == 0)
  {
    return mdcore::cat("Pose ", index);
  }
  const double t = poses->GetInformationObject(0)->Get(SDDP::TIME_STEPS())[index];
  return mdcore::cat("Pose at time ", t, " (step ", index + 1, " of ", steps, ")");
}

/// Every (welded) mesh edge of `faces` once, as (smaller point, larger point), sorted.
std::vector<std::pair<int, int>> MeshEdges(const mdcore::Faces& faces)
{
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(faces.rows()) * 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = faces(f, c), b = faces(f, (c + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

/// Lines, one per edge (a pair of point ids).
vtkSmartPointer<vtkCellArray> Lines(const std::vector<std::pair<int, int>>& edges)
{
  const vtkIdType count = static_cast<vtkIdType>(edges.size());
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfTuples(count * 2);
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfTuples(count + 1);
  for (vtkIdType e = 0; e < count; ++e)
  {
    connectivity->SetValue(2 * e, edges[e].first);
    connectivity->SetValue(2 * e + 1, edges[e].second);
    offsets->SetValue(e, 2 * e);
  }
  offsets->SetValue(count, 2 * count);
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  lines->SetData(offsets, connectivity);
  return lines;
}

/// Clears the data objects of every output port.
void ClearOutputs(vtkInformationVector* outputVector)
{
  for (int port = 0; port < outputVector->GetNumberOfInformationObjects(); ++port)
  {
    if (vtkDataObject* out = outputVector->GetInformationObject(port)->Get(vtkDataObject::DATA_OBJECT()))
    {
      out->Initialize();
    }
  }
}

/// A cell array from per-triangle values: row f goes to cell cellOfTriangle[f].
vtkSmartPointer<vtkDoubleArray> CellArray(const char* name,
  int components,
  vtkIdType numCells,
  const mdcore::LargeVector<vtkIdType>& cellOfTriangle,
  const Eigen::Ref<const Eigen::MatrixXd>& values)
{
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(numCells);
  a->Fill(1.0); // vertices, lines and triangles whose corners merged: stiffness 1
  for (Eigen::Index f = 0; f < values.rows(); ++f)
  {
    for (int c = 0; c < components; ++c)
    {
      a->SetTypedComponent(cellOfTriangle[f], c, values(f, c));
    }
  }
  return a;
}

/// The per-axis bending arrays (Anisotropic).
const char* const AxisNames[3] = { "BendingStiffnessX", "BendingStiffnessY", "BendingStiffnessZ" };
} // namespace

struct vtkLearnStiffness::Internals
{
  mdcore::StiffnessLearner learner;
  mdcore::Faces faces; ///< the reference's triangles in point ids (the poses must have them)
  vtkIdType cellOffset = 0;
  /// The welded reference: triangles in vertex ids (those whose corners merged dropped), the
  /// cell of each, and the point groups (MergePoints).
  vtkMaterialDeformDetail::Triangulation tris;
  /// tris.faces with each vertex written as its first point: what the learner sees. The
  /// learner gets every input point (the others are unused), so its messages and its point
  /// and dual-edge numbering are in input point ids.
  mdcore::Faces learnFaces;
  mdparallel::LearnState parallel; // MPI: the gathered reference (rank 0)
  bool serialPass = false;         // MPI: rank 0 runs the serial pass on it
};

vtkLearnStiffness::vtkLearnStiffness()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(2);
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkLearnStiffness::~vtkLearnStiffness()
{
  this->SetController(nullptr);
}

int vtkLearnStiffness::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_REPEATABLE(), 1);
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1); // no pose is our own clear error
  }
  return port == 0 || port == 1 ? 1 : 0;
}

namespace
{
/// Clears the protected flag that keeps vtkStreamingDemandDrivenPipeline::Update looping
/// (a pointer to member formed through a derived class is the legal way to reach it).
struct ContinuationAccess : vtkStreamingDemandDrivenPipeline
{
  static void Stop(vtkExecutive* executive)
  {
    if (auto* sddp = vtkStreamingDemandDrivenPipeline::SafeDownCast(executive))
    {
      sddp->*(&ContinuationAccess::ContinueExecuting) = 0;
    }
  }
};
} // namespace

vtkTypeBool vtkLearnStiffness::ProcessRequest(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  // Each round of the executive's continuation loop first propagates time. Reaching it again
  // with the previous round's request unanswered means the pose source failed for that step.
  if (this->InSequence && this->PassRequested && request->Has(SDDP::REQUEST_UPDATE_TIME()))
  {
    const int steps = vtkMaterialDeformDetail::NumberOfTimeSteps(inputVector[1]);
    vtkErrorMacro(<< mdcore::cat("Pose at time ",
                    this->RequestedTime,
                    " (step ",
                    this->CurrentTimeIndex + 1,
                    " of ",
                    steps,
                    ") failed to load (its source reported an error): no output."));
    this->InSequence = false;
    this->PassRequested = false;
    this->CurrentTimeIndex = 0;
    this->NumberOfPosesLearned = 0;
    ClearOutputs(outputVector);
    ContinuationAccess::Stop(this->GetExecutive());
    return 1;
  }
  return this->Superclass::ProcessRequest(request, inputVector, outputVector);
}

int vtkLearnStiffness::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  // The learned fields do not depend on time.
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(port);
    outInfo->Remove(SDDP::TIME_STEPS());
    outInfo->Remove(SDDP::TIME_RANGE());
  }
  this->CurrentTimeIndex = 0; // a new pipeline pass starts from the first step
  this->InSequence = false;
  return 1;
}

int vtkLearnStiffness::RequestUpdateExtent(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  if (!this->InSequence)
  {
    // A new execution: drop the previous result now, so that a pose source failing upstream
    // (RequestData is then not called) leaves no stale fields behind.
    ClearOutputs(outputVector);
  }
  // The learned fields are global (percentile, max). With a parallel controller every rank keeps
  // its own piece and rank 0 learns on the gathered mesh (RequestData). Without one, a request
  // for a piece still gets the whole input (rank 0 of a piece request learns).
  if (!mdparallel::IsParallel(this->Controller))
  {
    vtkMaterialDeformDetail::RequestWholeInput(inputVector, 2);
  }
  const int steps = vtkMaterialDeformDetail::NumberOfTimeSteps(inputVector[1]);
  if (steps > 0)
  {
    vtkInformation* info = inputVector[1]->GetInformationObject(0);
    if (this->CurrentTimeIndex >= steps)
    {
      this->CurrentTimeIndex = 0;
    }
    this->RequestedTime = info->Get(SDDP::TIME_STEPS())[this->CurrentTimeIndex];
    info->Set(SDDP::UPDATE_TIME_STEP(), this->RequestedTime);
  }
  this->PassRequested = true;
  return 1;
}

/// One RequestData call: its request, inputs and outputs, and what its steps found.
struct vtkLearnStiffness::Pass
{
  vtkInformation* request = nullptr;
  vtkPolyData* reference = nullptr;
  vtkInformationVector* poses = nullptr; ///< input port 1
  vtkPolyData* output = nullptr;         ///< port 0: the reference with the learned arrays
  vtkPolyData* edges = nullptr;          ///< port 1: the mesh edges
  int steps = 0;                         ///< time steps of the one pose connection, 0: a pose per connection
  int connections = 0;
  mdcore::Points rest;              ///< every point of the reference (the learner gets them all)
  mdcore::LearnedStiffness learned; ///< once every pose is in
  bool aborted = false;             ///< a step stopped on abort (not on an error)
};

int vtkLearnStiffness::RequestData(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  if (mdparallel::IsParallel(this->Controller) && !this->Internal->serialPass)
  {
    return this->RequestDataParallel(request, inputVector, outputVector);
  }
  Pass pass;
  pass.request = request;
  pass.reference = vtkPolyData::GetData(inputVector[0], 0);
  pass.poses = inputVector[1];
  pass.output = vtkPolyData::GetData(outputVector, 0);
  pass.edges = vtkPolyData::GetData(outputVector, 1);
  pass.steps = vtkMaterialDeformDetail::NumberOfTimeSteps(inputVector[1]);
  pass.connections = inputVector[1]->GetNumberOfInformationObjects();
  this->PassRequested = false;
  if (vtkMaterialDeformDetail::IsLaterPiece(outputVector))
  {
    return this->VisitStepsOnly(pass);
  }
  const bool firstPass = pass.steps == 0 || this->CurrentTimeIndex == 0;
  if ((firstPass && !this->ReadReference(pass)) || !this->ReadPoses(pass))
  {
    return pass.aborted ? 1 : 0; // an abort hands downstream an empty output
  }
  if (this->ContinueSequence(pass))
  {
    return 1; // the next time step comes in the next pass
  }
  if (!this->FinishLearning(pass))
  {
    return 0;
  }
  this->WriteEdges(pass, this->WriteOutput(pass));
  this->UpdateProgress(1.0);
  return 1;
}

int vtkLearnStiffness::RequestDataParallel(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  // MPI: gather the pieces, learn on rank 0 (RequestData, serially), scatter the fields.
  Internals& I = *this->Internal;
  this->PassRequested = false;
  const auto serial = [this, &I](vtkInformation* r, vtkInformationVector** in, vtkInformationVector* out)
  {
    I.serialPass = true;
    const int result = this->RequestData(r, in, out);
    I.serialPass = false;
    return mdparallel::LearnPass{ result, { this->CurrentTimeIndex, this->InSequence, this->NumberOfPosesLearned } };
  };
  const mdparallel::LearnPass pass = I.parallel.Execute(this,
    this->Controller,
    request,
    inputVector,
    outputVector,
    serial,
    { this->CurrentTimeIndex, this->InSequence, this->NumberOfPosesLearned });
  this->CurrentTimeIndex = pass.sequence.currentTimeIndex;
  this->InSequence = pass.sequence.inSequence;
  this->NumberOfPosesLearned = pass.sequence.posesLearned;
  return pass.result;
}

int vtkLearnStiffness::VisitStepsOnly(Pass& pass)
{
  // Not rank 0 of a parallel run: visit the same steps (upstream may be collective), output
  // nothing; rank 0 holds the result, like the OBJ reader's output.
  if (this->ContinueSequence(pass))
  {
    return 1;
  }
  this->EndSequence(pass, true);
  pass.output->Initialize();
  pass.edges->Initialize();
  return 1;
}

bool vtkLearnStiffness::ContinueSequence(Pass& pass)
{
  if (pass.steps > 0 && ++this->CurrentTimeIndex < pass.steps)
  {
    pass.request->Set(SDDP::CONTINUE_EXECUTING(), 1);
    this->InSequence = true;
    return true;
  }
  return false;
}

void vtkLearnStiffness::EndSequence(Pass& pass, bool ok)
{
  pass.request->Remove(SDDP::CONTINUE_EXECUTING());
  this->CurrentTimeIndex = 0;
  this->InSequence = false;
  if (!ok)
  {
    pass.output->Initialize();
    pass.edges->Initialize();
    this->NumberOfPosesLearned = 0;
  }
}

bool vtkLearnStiffness::Fail(Pass& pass, const std::string& message)
{
  vtkErrorMacro(<< message);
  this->EndSequence(pass, false);
  return false;
}

bool vtkLearnStiffness::ReadReference(Pass& pass)
{
  Internals& I = *this->Internal;
  vtkPolyData* reference = pass.reference;
  pass.output->Initialize();
  pass.edges->Initialize();
  this->UpdateProgress(0.0);
  if (!reference || reference->GetNumberOfPoints() == 0 || reference->GetNumberOfCells() == 0)
  {
    return this->Fail(pass,
      mdcore::cat("The reference mesh (Input) is empty (",
        reference ? reference->GetNumberOfPoints() : 0,
        " points, ",
        reference ? reference->GetNumberOfCells() : 0,
        " cells): LearnStiffness needs triangles."));
  }
  if (const std::string error = NotTriangles(reference, "The reference mesh"); !error.empty())
  {
    return this->Fail(pass, error);
  }
  I.tris = vtkMaterialDeformDetail::Triangulate(reference); // in point ids, welded below
  I.faces = I.tris.faces;
  I.cellOffset = reference->GetNumberOfVerts() + reference->GetNumberOfLines();
  if (I.faces.rows() == 0)
  {
    return this->Fail(pass,
      mdcore::cat("The reference mesh has no triangles (",
        reference->GetNumberOfVerts(),
        " vertices, ",
        reference->GetNumberOfLines(),
        " lines): nothing to learn."));
  }
  if (!(this->MergeTolerance >= 0.0 && this->MergeTolerance <= 1.0))
  {
    return this->Fail(
      pass, mdcore::cat("MergeTolerance is ", this->MergeTolerance, ": it must be a fraction in [0, 1]."));
  }
  if (pass.connections == 0)
  {
    return this->Fail(pass,
      "No poses: connect at least one pose to the Poses input (several connections, or one source with time "
      "steps).");
  }
  // Every point, before the welding (see Internals::learnFaces).
  pass.rest = vtkMaterialDeformDetail::PointPositions(reference->GetPoints());
  return this->WeldReference(pass) && this->BeginLearner(pass);
}

bool vtkLearnStiffness::WeldReference(Pass& pass)
{
  // Weld coincident points (the groups then hold for every pose). WeldPoints leaves a
  // non-finite point or a triangle naming a missing point unwelded: the learner names it.
  Internals& I = *this->Internal;
  vtkMaterialDeformDetail::Triangulation& T = I.tris;
  vtkMaterialDeformDetail::WeldPoints(pass.reference, this->MergePoints, this->MergeTolerance, T);
  if (T.faces.rows() == 0)
  {
    return this->Fail(pass,
      mdcore::cat("Every triangle of the reference has two corners within MergeTolerance of each other (",
        T.numCollapsed,
        " triangles): nothing to learn; lower MergeTolerance or turn MergePoints off."));
  }
  if (T.numCollapsed > 0)
  {
    vtkWarningMacro(<< mdcore::cat(T.numCollapsed,
                      " triangles of the reference have two corners merged by MergePoints (the ",
                      "first is cell ",
                      T.firstCollapsedCell,
                      "): they are left out of the learning and get stiffness 1."));
  }
  if (T.weld.identity)
  {
    I.learnFaces = T.faces; // as read (the learner checks the point ids)
    return true;
  }
  I.learnFaces.resize(T.faces.rows(), 3);
  for (Eigen::Index f = 0; f < T.faces.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      I.learnFaces(f, c) = static_cast<int>(T.weld.firstPoint[T.faces(f, c)]);
    }
  }
  return true;
}

bool vtkLearnStiffness::BeginLearner(Pass& pass)
{
  Internals& I = *this->Internal;
  mdcore::LearnOptions options;
  options.percentile = this->Percentile;
  options.epsilon = this->Epsilon;
  options.anisotropic = this->Anisotropic;
  // The core's loops use as many threads as ParaView's SMP tools are configured for
  // (MDCORE_NUM_THREADS overrides it).
  mdcore::set_thread_count(vtkSMPTools::GetEstimatedNumberOfThreads());
  const std::vector<long long> labels(I.tris.cellOfTriangle.begin(), I.tris.cellOfTriangle.end());
  const mdcore::Report report = I.learner.begin(pass.rest, I.learnFaces, options, labels);
  if (!report.ok)
  {
    return this->Fail(pass, Sentence(report.error));
  }
  return true;
}

bool vtkLearnStiffness::ReadPoses(Pass& pass)
{
  // One time step per pass, or every connection at once.
  const int count = pass.steps > 0 ? pass.steps : pass.connections;
  const int first = pass.steps > 0 ? this->CurrentTimeIndex : 0;
  const int end = pass.steps > 0 ? this->CurrentTimeIndex + 1 : pass.connections;
  for (int index = first; index < end; ++index)
  {
    if (!this->ReadPose(pass, index, count))
    {
      return false;
    }
  }
  return true;
}

bool vtkLearnStiffness::ReadPose(Pass& pass, int index, int count)
{
  Internals& I = *this->Internal;
  vtkPolyData* pose = vtkPolyData::GetData(pass.poses, pass.steps > 0 ? 0 : index);
  const std::string name = PoseName(pass.poses, pass.steps, index);
  if (!pose || pose->GetNumberOfPoints() == 0)
  {
    return this->Fail(pass,
      mdcore::cat(
        name, " did not load (", pose ? "no points" : "no poly data", "): check the file or source of that pose."));
  }
  const vtkIdType numPoints = pass.reference->GetNumberOfPoints();
  if (pose->GetNumberOfPoints() != numPoints)
  {
    const vtkIdType first = std::min(pose->GetNumberOfPoints(), numPoints);
    return this->Fail(pass,
      mdcore::cat(name,
        " has ",
        pose->GetNumberOfPoints(),
        " points; the reference has ",
        numPoints,
        " (point ",
        first,
        pose->GetNumberOfPoints() < numPoints ? " is the first one missing" : " is the first extra one",
        "): poses need the reference's points and triangles."));
  }
  std::string error = NotTriangles(pose, name);
  if (!error.empty())
  {
    return this->Fail(pass, error);
  }
  const vtkMaterialDeformDetail::Triangulation tris = vtkMaterialDeformDetail::Triangulate(pose); // in point ids
  const vtkIdType offset = pose->GetNumberOfVerts() + pose->GetNumberOfLines();
  error = TriangleMismatch(name, tris.faces, offset, I.faces, I.cellOffset);
  if (!error.empty())
  {
    return this->Fail(pass, error);
  }
  const double base = static_cast<double>(index) / count;
  const mdcore::Report report = I.learner.add_pose(vtkMaterialDeformDetail::PointPositions(pose->GetPoints()),
    name,
    [&](double f)
    {
      this->UpdateProgress(0.9 * (base + f / count));
      return !this->CheckAbort();
    });
  if (report.aborted || this->CheckAbort())
  {
    pass.aborted = true;
    this->EndSequence(pass, false);
    return false;
  }
  if (!report.ok)
  {
    return this->Fail(pass, Sentence(report.error));
  }
  return true;
}

bool vtkLearnStiffness::FinishLearning(Pass& pass)
{
  const mdcore::Report report = this->Internal->learner.finish(pass.learned);
  if (!report.ok)
  {
    return this->Fail(pass, Sentence(report.error));
  }
  this->EndSequence(pass, true);
  this->NumberOfPosesLearned = pass.learned.numPoses;
  this->UpdateProgress(0.92);
  return true;
}

vtkDoubleArray* vtkLearnStiffness::WriteOutput(Pass& pass)
{
  const mdcore::LearnedStiffness& L = pass.learned;
  const vtkIdType numCells = pass.reference->GetNumberOfCells();
  const mdcore::LargeVector<vtkIdType>& cellOf = this->Internal->tris.cellOfTriangle;
  pass.output->ShallowCopy(pass.reference);
  vtkCellData* cd = pass.output->GetCellData();
  cd->AddArray(CellArray("ShearStiffness", 1, numCells, cellOf, L.shear));
  cd->AddArray(CellArray("BendingStiffness", 3, numCells, cellOf, L.bendingFaceEdges));
  if (this->Anisotropic)
  {
    for (int a = 0; a < 3; ++a)
    {
      cd->AddArray(CellArray(AxisNames[a], 3, numCells, cellOf, L.bendingAxisFaceEdges[a]));
    }
  }
  // Every point of a group gets the value of its group (held by the group's first point).
  const vtkMaterialDeformDetail::Welding& weld = this->Internal->tris.weld;
  auto pointBending = vtkSmartPointer<vtkDoubleArray>::New();
  pointBending->SetName("BendingStiffness");
  pointBending->SetNumberOfTuples(L.pointBending.size());
  for (vtkIdType p = 0; p < pointBending->GetNumberOfTuples(); ++p)
  {
    pointBending->SetValue(p, L.pointBending[weld.firstPoint[weld.vertexOfPoint[p]]]);
  }
  pass.output->GetPointData()->AddArray(pointBending);
  return pointBending;
}

void vtkLearnStiffness::WriteEdges(Pass& pass, vtkDoubleArray* pointBending)
{
  // Every (welded) mesh edge once, between the groups' first points (sorted by that point
  // pair), value = mean of its dual edges, 1 on boundary edges. dual_edges orders by
  // (smaller point, larger point), the same order.
  const mdcore::LearnedStiffness& L = pass.learned;
  const std::vector<std::pair<int, int>> meshEdges = MeshEdges(this->Internal->learnFaces);
  const int fields = this->Anisotropic ? 4 : 1;
  std::array<vtkNew<vtkDoubleArray>, 4> edgeValues;
  for (int k = 0; k < fields; ++k)
  {
    edgeValues[k]->SetName(k == 0 ? "BendingStiffness" : AxisNames[k - 1]);
    edgeValues[k]->SetNumberOfTuples(static_cast<vtkIdType>(meshEdges.size()));
  }
  size_t d = 0;
  for (size_t e = 0; e < meshEdges.size(); ++e)
  {
    std::array<double, 4> sum{ 0, 0, 0, 0 };
    int n = 0;
    while (d < L.duals.size() && std::make_pair(L.duals[d].point[0], L.duals[d].point[1]) == meshEdges[e])
    {
      sum[0] += L.bending[d];
      for (int k = 1; k < fields; ++k)
      {
        sum[k] += L.bendingAxis[k - 1][d];
      }
      ++n;
      ++d;
    }
    for (int k = 0; k < fields; ++k)
    {
      edgeValues[k]->SetValue(e, n > 0 ? sum[k] / n : 1.0);
    }
  }
  pass.edges->SetPoints(pass.reference->GetPoints());
  pass.edges->SetLines(Lines(meshEdges));
  for (int k = 0; k < fields; ++k)
  {
    pass.edges->GetCellData()->AddArray(edgeValues[k]);
  }
  pass.edges->GetPointData()->AddArray(pointBending);
}

void vtkLearnStiffness::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Percentile: " << this->Percentile << "\n";
  os << indent << "Epsilon: " << this->Epsilon << "\n";
  os << indent << "Anisotropic: " << this->Anisotropic << "\n";
  os << indent << "MergePoints: " << this->MergePoints << "\n";
  os << indent << "MergeTolerance: " << this->MergeTolerance << "\n";
  os << indent << "NumberOfPosesLearned: " << this->NumberOfPosesLearned << "\n";
  os << indent << "CurrentTimeIndex: " << this->CurrentTimeIndex << "\n";
  os << indent << "InSequence: " << this->InSequence << "\n";
  os << indent << "PassRequested: " << this->PassRequested << "\n";
  os << indent << "RequestedTime: " << this->RequestedTime << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
