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

/// The triangles of a mesh (all its polys, in cell order), or an error naming the first cell
/// that is not a triangle. cellOffset is the id of the first poly (vertices and lines first).
bool Triangles(vtkPolyData* mesh,
  const std::string& what,
  mdcore::Faces& faces,
  vtkIdType& cellOffset,
  std::string& error)
{
  cellOffset = mesh->GetNumberOfVerts() + mesh->GetNumberOfLines();
  if (mesh->GetNumberOfStrips() > 0)
  {
    error = mdcore::cat(what,
      ": cell ",
      cellOffset + mesh->GetNumberOfPolys(),
      " is a triangle strip; LearnStiffness needs triangles (apply Triangulate first).");
    return false;
  }
  vtkCellArray* polys = mesh->GetPolys();
  const vtkIdType m = polys->GetNumberOfCells();
  if (m > 0 && polys->IsHomogeneous() != 3)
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
        error = mdcore::cat(
          what, ": cell ", id, " has ", npts, " points; LearnStiffness needs triangles (apply Triangulate first).");
        return false;
      }
    }
  }
  faces.resize(m, 3);
  const auto copy = [&](const auto* ids)
  {
    for (vtkIdType f = 0; f < m; ++f)
    {
      for (int c = 0; c < 3; ++c)
      {
        faces(f, c) = static_cast<int>(ids[3 * f + c]);
      }
    }
  };
  if (m == 0)
  {
    return true;
  }
  if (polys->IsStorage64Bit())
  {
    copy(polys->GetConnectivityArray64()->GetPointer(0));
  }
  else
  {
    copy(polys->GetConnectivityArray32()->GetPointer(0));
  }
  return true;
}

mdcore::Points PointsOf(vtkPolyData* mesh)
{
  const vtkIdType n = mesh->GetNumberOfPoints();
  mdcore::Points P(n, 3);
  if (n == 0)
  {
    return P;
  }
  if (vtkDoubleArray* coords = vtkDoubleArray::SafeDownCast(mesh->GetPoints()->GetData()))
  {
    P = Eigen::Map<const mdcore::Points>(coords->GetPointer(0), n, 3);
  }
  else
  {
    vtkDataArray* data = mesh->GetPoints()->GetData();
    for (vtkIdType p = 0; p < n; ++p)
    {
      data->GetTuple(p, P.row(p).data());
    }
  }
  return P;
}

/// A cell array from per-triangle values: row f goes to cell cellOfTriangle[f].
vtkSmartPointer<vtkDoubleArray> CellArray(const char* name,
  int components,
  vtkIdType numCells,
  const std::vector<vtkIdType>& cellOfTriangle,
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
    vtkErrorMacro("Pose at time " << this->RequestedTime << " (step " << this->CurrentTimeIndex + 1 << " of " << steps
                                  << ") failed to load (its source reported an error): no output.");
    this->InSequence = false;
    this->PassRequested = false;
    this->CurrentTimeIndex = 0;
    this->NumberOfPosesLearned = 0;
    for (int port = 0; port < outputVector->GetNumberOfInformationObjects(); ++port)
    {
      if (vtkDataObject* out = outputVector->GetInformationObject(port)->Get(vtkDataObject::DATA_OBJECT()))
      {
        out->Initialize();
      }
    }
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
    for (int port = 0; port < outputVector->GetNumberOfInformationObjects(); ++port)
    {
      if (vtkDataObject* out = outputVector->GetInformationObject(port)->Get(vtkDataObject::DATA_OBJECT()))
      {
        out->Initialize();
      }
    }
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

int vtkLearnStiffness::RequestData(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  Internals& I = *this->Internal;
  if (mdparallel::IsParallel(this->Controller) && !I.serialPass)
  {
    // MPI: gather the pieces, learn on rank 0 (this function, serially), scatter the fields.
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
  vtkPolyData* reference = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* edges = vtkPolyData::GetData(outputVector, 1);
  const int steps = vtkMaterialDeformDetail::NumberOfTimeSteps(inputVector[1]);
  const int connections = inputVector[1]->GetNumberOfInformationObjects();
  const bool firstPass = steps == 0 || this->CurrentTimeIndex == 0;
  // Ends a temporal sequence (or a plain execution): no output unless `ok`.
  this->PassRequested = false;
  const auto stop = [&](bool ok)
  {
    request->Remove(SDDP::CONTINUE_EXECUTING());
    this->CurrentTimeIndex = 0;
    this->InSequence = false;
    if (!ok)
    {
      output->Initialize();
      edges->Initialize();
      this->NumberOfPosesLearned = 0;
    }
  };
  const auto fail = [&](const std::string& message)
  {
    vtkErrorMacro(<< message);
    stop(false);
    return 0;
  };
  const auto aborted = [&]()
  {
    stop(false);
    return 1; // the executive hands downstream an empty output
  };

  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (outInfo->Has(SDDP::UPDATE_PIECE_NUMBER()) && outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()) > 0)
  {
    // Not rank 0 of a parallel run: visit the same steps (upstream may be collective), output
    // nothing; rank 0 holds the result, like the OBJ reader's output.
    if (steps > 0 && ++this->CurrentTimeIndex < steps)
    {
      request->Set(SDDP::CONTINUE_EXECUTING(), 1);
      this->InSequence = true;
      return 1;
    }
    stop(true);
    output->Initialize();
    edges->Initialize();
    return 1;
  }

  if (firstPass)
  {
    output->Initialize();
    edges->Initialize();
    this->UpdateProgress(0.0);
    if (!reference || reference->GetNumberOfPoints() == 0 || reference->GetNumberOfCells() == 0)
    {
      return fail(mdcore::cat("The reference mesh (Input) is empty (",
        reference ? reference->GetNumberOfPoints() : 0,
        " points, ",
        reference ? reference->GetNumberOfCells() : 0,
        " cells): LearnStiffness needs triangles."));
    }
    std::string error;
    if (!Triangles(reference, "The reference mesh", I.faces, I.cellOffset, error))
    {
      return fail(error);
    }
    if (I.faces.rows() == 0)
    {
      return fail(mdcore::cat("The reference mesh has no triangles (",
        reference->GetNumberOfVerts(),
        " vertices, ",
        reference->GetNumberOfLines(),
        " lines): nothing to learn."));
    }
    if (!(this->MergeTolerance >= 0.0 && this->MergeTolerance <= 1.0))
    {
      return fail(mdcore::cat("MergeTolerance is ", this->MergeTolerance, ": it must be a fraction in [0, 1]."));
    }
    if (connections == 0)
    {
      return fail("No poses: connect at least one pose to the Poses input (several connections, or one source with "
                  "time steps).");
    }
    // Weld coincident points (the groups then hold for every pose). WeldPoints leaves a
    // non-finite point or a triangle naming a missing point unwelded: the learner names it.
    vtkMaterialDeformDetail::Triangulation& T = I.tris;
    T = vtkMaterialDeformDetail::Triangulation();
    T.faces = I.faces;
    T.cellOfTriangle.resize(static_cast<size_t>(I.faces.rows()));
    for (size_t f = 0; f < T.cellOfTriangle.size(); ++f)
    {
      T.cellOfTriangle[f] = I.cellOffset + static_cast<vtkIdType>(f);
    }
    vtkMaterialDeformDetail::WeldPoints(reference, this->MergePoints, this->MergeTolerance, T);
    if (T.faces.rows() == 0)
    {
      return fail(mdcore::cat("Every triangle of the reference has two corners within MergeTolerance of each other (",
        T.numCollapsed,
        " triangles): nothing to learn; lower MergeTolerance or turn MergePoints off."));
    }
    if (T.numCollapsed > 0)
    {
      vtkWarningMacro(<< T.numCollapsed << " triangles of the reference have two corners merged by MergePoints (the "
                      << "first is cell " << T.firstCollapsedCell
                      << "): they are left out of the learning and get stiffness 1.");
    }
    if (T.weld.identity)
    {
      I.learnFaces = T.faces; // as read (the learner checks the point ids)
    }
    else
    {
      I.learnFaces.resize(T.faces.rows(), 3);
      for (Eigen::Index f = 0; f < T.faces.rows(); ++f)
      {
        for (int c = 0; c < 3; ++c)
        {
          I.learnFaces(f, c) = static_cast<int>(T.weld.firstPoint[T.faces(f, c)]);
        }
      }
    }
    mdcore::LearnOptions options;
    options.percentile = this->Percentile;
    options.epsilon = this->Epsilon;
    options.anisotropic = this->Anisotropic;
    if (std::string(vtkSMPTools::GetBackend()) != "Sequential")
    {
      options.parallelFor =
        [](Eigen::Index n, Eigen::Index grain, const std::function<void(Eigen::Index, Eigen::Index)>& body)
      { vtkSMPTools::For(0, n, grain, [&body](vtkIdType begin, vtkIdType end) { body(begin, end); }); };
    }
    const std::vector<long long> labels(T.cellOfTriangle.begin(), T.cellOfTriangle.end());
    const mdcore::Report report = I.learner.begin(PointsOf(reference), I.learnFaces, options, labels);
    if (!report.ok)
    {
      return fail(Sentence(report.error));
    }
  }

  // ---- the poses of this pass: one time step, or every connection
  const int count = steps > 0 ? steps : connections;
  std::vector<int> passPoses;
  if (steps > 0)
  {
    passPoses.push_back(this->CurrentTimeIndex);
  }
  else
  {
    for (int c = 0; c < connections; ++c)
    {
      passPoses.push_back(c);
    }
  }
  for (int index : passPoses)
  {
    vtkPolyData* pose = vtkPolyData::GetData(inputVector[1], steps > 0 ? 0 : index);
    std::string name = mdcore::cat("Pose ", index);
    if (steps > 0)
    {
      vtkInformation* info = inputVector[1]->GetInformationObject(0);
      const double t = info->Get(SDDP::TIME_STEPS())[index];
      name = mdcore::cat("Pose at time ", t, " (step ", index + 1, " of ", steps, ")");
    }
    if (!pose || pose->GetNumberOfPoints() == 0)
    {
      return fail(mdcore::cat(
        name, " did not load (", pose ? "no points" : "no poly data", "): check the file or source of that pose."));
    }
    const vtkIdType numPoints = reference->GetNumberOfPoints();
    if (pose->GetNumberOfPoints() != numPoints)
    {
      const vtkIdType first = std::min(pose->GetNumberOfPoints(), numPoints);
      return fail(mdcore::cat(name,
        " has ",
        pose->GetNumberOfPoints(),
        " points; the reference has ",
        numPoints,
        " (point ",
        first,
        pose->GetNumberOfPoints() < numPoints ? " is the first one missing" : " is the first extra one",
        "): poses need the reference's points and triangles."));
    }
    mdcore::Faces faces;
    vtkIdType offset = 0;
    std::string error;
    if (!Triangles(pose, name, faces, offset, error))
    {
      return fail(error);
    }
    if (faces.rows() != I.faces.rows())
    {
      return fail(mdcore::cat(name,
        " has ",
        faces.rows(),
        " triangles; the reference has ",
        I.faces.rows(),
        ": poses need the reference's triangles."));
    }
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
    {
      if (faces.row(f) != I.faces.row(f))
      {
        return fail(mdcore::cat(name,
          ": cell ",
          offset + f,
          " is the triangle (",
          faces(f, 0),
          ", ",
          faces(f, 1),
          ", ",
          faces(f, 2),
          "), the reference's cell ",
          I.cellOffset + f,
          " is (",
          I.faces(f, 0),
          ", ",
          I.faces(f, 1),
          ", ",
          I.faces(f, 2),
          "): poses need the reference's triangles."));
      }
    }
    const double base = static_cast<double>(index) / count;
    const mdcore::Report report = I.learner.add_pose(PointsOf(pose),
      name,
      [&](double f)
      {
        this->UpdateProgress(0.9 * (base + f / count));
        return !this->CheckAbort();
      });
    if (report.aborted || this->CheckAbort())
    {
      return aborted();
    }
    if (!report.ok)
    {
      return fail(Sentence(report.error));
    }
  }
  if (steps > 0 && ++this->CurrentTimeIndex < steps)
  {
    request->Set(SDDP::CONTINUE_EXECUTING(), 1);
    this->InSequence = true;
    return 1;
  }

  // ---- all poses seen: scale, and write both outputs
  mdcore::LearnedStiffness L;
  const mdcore::Report report = I.learner.finish(L);
  if (!report.ok)
  {
    return fail(Sentence(report.error));
  }
  stop(true);
  this->NumberOfPosesLearned = L.numPoses;
  this->UpdateProgress(0.92);

  const vtkIdType numCells = reference->GetNumberOfCells();
  const std::vector<vtkIdType>& cellOf = I.tris.cellOfTriangle;
  output->ShallowCopy(reference);
  vtkCellData* cd = output->GetCellData();
  cd->AddArray(CellArray("ShearStiffness", 1, numCells, cellOf, L.shear));
  cd->AddArray(CellArray("BendingStiffness", 3, numCells, cellOf, L.bendingFaceEdges));
  const char* axisNames[3] = { "BendingStiffnessX", "BendingStiffnessY", "BendingStiffnessZ" };
  if (this->Anisotropic)
  {
    for (int a = 0; a < 3; ++a)
    {
      cd->AddArray(CellArray(axisNames[a], 3, numCells, cellOf, L.bendingAxisFaceEdges[a]));
    }
  }
  // Every point of a group gets the value of its group (held by the group's first point).
  const vtkMaterialDeformDetail::Welding& weld = I.tris.weld;
  vtkNew<vtkDoubleArray> pointBending;
  pointBending->SetName("BendingStiffness");
  pointBending->SetNumberOfTuples(L.pointBending.size());
  for (vtkIdType p = 0; p < pointBending->GetNumberOfTuples(); ++p)
  {
    pointBending->SetValue(p, L.pointBending[weld.firstPoint[weld.vertexOfPoint[p]]]);
  }
  output->GetPointData()->AddArray(pointBending);

  // Port 1: every (welded) mesh edge once, between the groups' first points (sorted by that
  // point pair), value = mean of its dual edges, 1 on boundary edges. dual_edges orders by
  // (smaller point, larger point), the same order.
  std::vector<std::pair<int, int>> meshEdges;
  meshEdges.reserve(static_cast<size_t>(I.learnFaces.rows()) * 3);
  for (Eigen::Index f = 0; f < I.learnFaces.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = I.learnFaces(f, c), b = I.learnFaces(f, (c + 1) % 3);
      meshEdges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(meshEdges.begin(), meshEdges.end());
  meshEdges.erase(std::unique(meshEdges.begin(), meshEdges.end()), meshEdges.end());
  const int fields = this->Anisotropic ? 4 : 1;
  std::array<vtkNew<vtkDoubleArray>, 4> edgeValues;
  for (int k = 0; k < fields; ++k)
  {
    edgeValues[k]->SetName(k == 0 ? "BendingStiffness" : axisNames[k - 1]);
    edgeValues[k]->SetNumberOfTuples(static_cast<vtkIdType>(meshEdges.size()));
  }
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfTuples(static_cast<vtkIdType>(meshEdges.size()) * 2);
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfTuples(static_cast<vtkIdType>(meshEdges.size()) + 1);
  size_t d = 0;
  for (size_t e = 0; e < meshEdges.size(); ++e)
  {
    connectivity->SetValue(2 * e, meshEdges[e].first);
    connectivity->SetValue(2 * e + 1, meshEdges[e].second);
    offsets->SetValue(e, 2 * e);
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
  offsets->SetValue(static_cast<vtkIdType>(meshEdges.size()), 2 * static_cast<vtkIdType>(meshEdges.size()));
  vtkNew<vtkCellArray> lines;
  lines->SetData(offsets, connectivity);
  edges->SetPoints(reference->GetPoints());
  edges->SetLines(lines);
  for (int k = 0; k < fields; ++k)
  {
    edges->GetCellData()->AddArray(edgeValues[k]);
  }
  edges->GetPointData()->AddArray(pointBending);
  this->UpdateProgress(1.0);
  return 1;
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
