#include "vtkMaterialDeform.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkLogger.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSelection.h"
#include "vtkSelectionNode.h"

#include "vtkMaterialDeformAdapter.h"
#include "vtkMaterialDeformInternals.h"
#include "vtkMaterialDeformParallel.h"

#include "DragSolver.h"
#include "MaterialDeformer.h"
#include "Parallel.h"
#include "Stiffness.h"
#include "Transforms.h"
#include "UnionFind.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>
#include <tuple>

vtkStandardNewMacro(vtkMaterialDeform);
vtkCxxSetObjectMacro(vtkMaterialDeform, Controller, vtkMultiProcessController);

using namespace vtkMaterialDeformDetail;

vtkMaterialDeform::vtkMaterialDeform()
  : Internal(new Internals)
  , Parallel(new mdparallel::DeformState)
{
  this->SetNumberOfInputPorts(3);
  this->AnchorCentroids = vtkSmartPointer<vtkDoubleArray>::New();
  this->AnchorCentroids->SetNumberOfComponents(3);
  this->AnchorCentroids->SetName("AnchorCentroids");
  this->SetController(vtkMultiProcessController::GetGlobalController());
  this->SetAnchorIdArray("AnchorId");
  this->SetInputArrayToProcess(ShearArrayIndex, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "None");
  this->SetInputArrayToProcess(BendingArrayIndex, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "None");
}

vtkMaterialDeform::~vtkMaterialDeform()
{
  this->SetAnchorIdArray(nullptr);
  this->SetController(nullptr);
}

int vtkMaterialDeform::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    return 1;
  }
  if (port == 1 || port == 2)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkSelection");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return 0;
}

// ---- property setters (called by the proxy as clean, set-number, then per-index set)
void vtkMaterialDeform::SetNumberOfAnchorRotations(int n)
{
  this->Rotations.resize(static_cast<size_t>(std::max(n, 0)) * 4, 0.0);
  this->Modified();
}
void vtkMaterialDeform::SetAnchorRotation(int anchor, double x, double y, double z, double angleDegrees)
{
  if (anchor < 0)
  {
    vtkErrorMacro(<< mdcore::cat("SetAnchorRotation: negative anchor index ", anchor));
    return;
  }
  if (static_cast<size_t>(anchor) * 4 >= this->Rotations.size())
  {
    // Grow, filling identity (axis z, angle 0) for anchors in between.
    while (this->Rotations.size() < static_cast<size_t>(anchor + 1) * 4)
    {
      this->Rotations.insert(this->Rotations.end(), { 0.0, 0.0, 1.0, 0.0 });
    }
  }
  std::copy_n(std::begin({ x, y, z, angleDegrees }), 4, this->Rotations.begin() + 4 * anchor);
  this->Modified();
}
void vtkMaterialDeform::RemoveAllAnchorRotations()
{
  this->Rotations.clear();
  this->Modified();
}
void vtkMaterialDeform::SetNumberOfAnchorScales(int n)
{
  this->Scales.resize(static_cast<size_t>(std::max(n, 0)), 1.0);
  this->Modified();
}
void vtkMaterialDeform::SetAnchorScale(int anchor, double scale)
{
  if (anchor < 0)
  {
    vtkErrorMacro(<< mdcore::cat("SetAnchorScale: negative anchor index ", anchor));
    return;
  }
  if (static_cast<size_t>(anchor) >= this->Scales.size())
  {
    this->Scales.resize(static_cast<size_t>(anchor) + 1, 1.0);
  }
  this->Scales[anchor] = scale;
  this->Modified();
}
void vtkMaterialDeform::RemoveAllAnchorScales()
{
  this->Scales.clear();
  this->Modified();
}
void vtkMaterialDeform::SetNumberOfAnchorTranslations(int n)
{
  this->Translations.resize(static_cast<size_t>(std::max(n, 0)) * 3, 0.0);
  this->Modified();
}
void vtkMaterialDeform::SetAnchorTranslation(int anchor, double x, double y, double z)
{
  if (anchor < 0)
  {
    vtkErrorMacro(<< mdcore::cat("SetAnchorTranslation: negative anchor index ", anchor));
    return;
  }
  if (static_cast<size_t>(anchor) * 3 >= this->Translations.size())
  {
    this->Translations.resize(static_cast<size_t>(anchor + 1) * 3, 0.0);
  }
  std::copy_n(std::begin({ x, y, z }), 3, this->Translations.begin() + 3 * anchor);
  this->Modified();
}
void vtkMaterialDeform::RemoveAllAnchorTranslations()
{
  this->Translations.clear();
  this->Modified();
}
void vtkMaterialDeform::AddPinnedAnchor(int anchor)
{
  this->Pinned.push_back(anchor);
  this->Modified();
}
void vtkMaterialDeform::RemoveAllPinnedAnchors()
{
  this->Pinned.clear();
  this->Modified();
}

int vtkMaterialDeform::GetFactorizationCount() const
{
  return this->Internal->deformer.statistics().factorizations;
}

bool vtkMaterialDeform::UseDistributedSolver()
{
  if (this->ParallelSolver != PARALLEL_DISTRIBUTED)
  {
    return false;
  }
  if (mdparallel::DistributedComm(this->Controller))
  {
    return true;
  }
  if (!this->WarnedNoDistributed)
  {
    this->WarnedNoDistributed = true;
    vtkWarningMacro("ParallelSolver is Distributed, but this build has no MUMPS (or the controller is not MPI's): "
                    "rank 0 gathers the mesh and solves it alone (Gather).");
  }
  return false;
}

int vtkMaterialDeform::GetNumberOfAnchors() const
{
  return this->Internal->numAnchors;
}

vtkDoubleArray* vtkMaterialDeform::GetAnchorCentroids()
{
  return this->AnchorCentroids;
}

int vtkMaterialDeform::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkSelection* selection = vtkSelection::GetData(inputVector[1], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  Internals& I = *this->Internal;
  // The core's loops use as many threads as ParaView's SMP tools are configured for
  // (MDCORE_NUM_THREADS overrides it).
  mdcore::set_thread_count(vtkSMPTools::GetEstimatedNumberOfThreads());
  this->WarningsThisExecution = 0;
  this->AnchorCentroids->SetNumberOfTuples(0); // filled by Deform once the anchors are known
  if (!input || !output)
  {
    vtkErrorMacro("MaterialDeform needs a vtkPolyData input.");
    return 0;
  }

  // ---- the cache key: exactly what the factorizations depend on
  Internals::Key key;
  const auto addArray = [&key](vtkObject* o) { key.arrays.emplace_back(o, o ? o->GetMTime() : 0); };
  addArray(input->GetPoints() ? input->GetPoints()->GetData() : nullptr);
  for (vtkCellArray* cells : { input->GetVerts(), input->GetLines(), input->GetPolys(), input->GetStrips() })
  {
    addArray(cells ? cells->GetOffsetsArray() : nullptr);
    addArray(cells ? cells->GetConnectivityArray() : nullptr);
  }
  key.selection = selection;
  key.selectionTime = selection ? selection->GetMTime() : 0;
  vtkSelection* region = vtkSelection::GetData(inputVector[2], 0);
  key.region = region;
  key.regionTime = region ? region->GetMTime() : 0;
  key.anchorArray = (!selection && this->AnchorIdArray) ? this->AnchorIdArray : "";
  for (int index = 0; index < this->GetNumberOfStiffnessArrays(); ++index)
  {
    vtkInformation* info = this->GetInputArrayInformation(index);
    const char* name = info->Get(vtkDataObject::FIELD_NAME());
    const int association =
      info->Has(vtkDataObject::FIELD_ASSOCIATION()) ? info->Get(vtkDataObject::FIELD_ASSOCIATION()) : -1;
    key.arrayChoices.emplace_back(name ? name : "", association);
    addArray(association == vtkDataObject::FIELD_ASSOCIATION_POINTS
               ? input->GetPointData()->GetAbstractArray(name ? name : "")
               : input->GetCellData()->GetAbstractArray(name ? name : ""));
  }
  addArray(key.anchorArray.empty() ? nullptr : input->GetCellData()->GetAbstractArray(key.anchorArray.c_str()));
  key.merge = this->MergePoints ? this->MergeTolerance : -1.0;
  key.freeComponents = this->FreeComponents;
  key.pinned = this->Pinned;
  if (this->DragAnchor >= 0)
  {
    key.pinned.push_back(this->DragAnchor); // the drag anchor is pinned
  }
  std::sort(key.pinned.begin(), key.pinned.end());
  key.pinned.erase(std::unique(key.pinned.begin(), key.pinned.end()), key.pinned.end());

  if (mdparallel::IsParallel(this->Controller))
  {
    // MPI: one global solve on rank 0 over every rank's piece; see vtkMaterialDeformParallel.h.
    std::vector<mdparallel::ArrayChoice> arrays = key.arrayChoices;
    if (!key.anchorArray.empty())
    {
      arrays.emplace_back(key.anchorArray, vtkDataObject::FIELD_ASSOCIATION_CELLS);
    }
    mdparallel::DeformSteps steps;
    steps.distributed = this->UseDistributedSolver();
    key.parallelSolver = steps.distributed ? PARALLEL_DISTRIBUTED : PARALLEL_GATHER;
    this->ParallelSolverInUse = key.parallelSolver;
    steps.prepare = [this](vtkPolyData* mesh, vtkSelection* s, vtkInformationVector** in)
    { return this->Prepare(mesh, s, in); };
    steps.deform = [this](vtkPolyData* mesh, vtkPolyData* out) { return this->Deform(mesh, out); };
    steps.aborted = [this]() { return this->GetAbortOutput() != 0; };
    const int result = this->Parallel->Execute(this,
      this->Controller,
      input,
      selection,
      region,
      arrays,
      !I.valid || !(key == I.key),
      steps,
      output,
      I.valid,
      I.numAnchors);
    if (I.valid)
    {
      I.key = key;
    }
    return result;
  }
  this->ParallelSolverInUse = PARALLEL_GATHER;
  if (!I.valid || !(key == I.key))
  {
    I.valid = false;
    if (!this->Prepare(input, selection, inputVector))
    {
      return this->GetAbortOutput() ? 1 : 0;
    }
    I.key = key;
    I.valid = true;
  }
  return this->Deform(input, output) ? 1 : 0;
}

bool vtkMaterialDeform::Prepare(vtkPolyData* input, vtkSelection* selection, vtkInformationVector** inputVector)
{
  Internals& I = *this->Internal;
  I.prepareWarnings.clear();
  I.numAnchors = 0;
  this->UpdateProgress(0.0);
  vtkLogScopeF(TRACE, "MaterialDeform: prepare");
  mdcore::DeformProblem problem;
  if (!this->TriangulateInput(input))
  {
    return false;
  }
  this->InitializeProblem(input, problem);
  if (!this->ReadAnchors(input, selection, problem) ||
      !this->ReadRegion(input, vtkSelection::GetData(inputVector[2], 0), problem))
  {
    return false;
  }
  vtkLogF(TRACE, "%d anchors", problem.numAnchors);
  if (this->FreeComponents == FREE_FOLLOW && problem.numAnchors > 0)
  {
    this->FollowFreeComponents(problem);
  }
  if (!this->ReadPins(problem) || !this->ReadStiffness(input, problem) ||
      !this->CompleteProblem(input, I.tris, problem))
  {
    return false;
  }
  this->UpdateProgress(0.1);
  return !this->CheckAbort() && this->Factor(std::move(problem));
}

bool vtkMaterialDeform::TriangulateInput(vtkPolyData* input)
{
  Internals& I = *this->Internal;
  const vtkIdType numCells = input->GetNumberOfCells();
  if (input->GetNumberOfPoints() == 0 || numCells == 0)
  {
    vtkErrorMacro(<< mdcore::cat("The input mesh is empty (",
                    input->GetNumberOfPoints(),
                    " points, ",
                    numCells,
                    " cells): MaterialDeform needs triangles."));
    return false;
  }
  I.tris = Triangulate(input);
  WeldPoints(input, this->MergePoints, this->MergeTolerance, I.tris);
  I.follow.clear();
  Triangulation& T = I.tris;
  const int m = static_cast<int>(T.faces.rows());
  if (m == 0)
  {
    if (T.numCollapsed > 0)
    {
      vtkErrorMacro(<< mdcore::cat("Every triangle of the input has two corners within MergeTolerance of each other (",
                      T.numCollapsed,
                      " triangles): nothing to deform; lower MergeTolerance or turn MergePoints off."));
      return false;
    }
    vtkErrorMacro(<< mdcore::cat("The input has no triangles, polygons or strips (",
                    input->GetNumberOfVerts(),
                    " vertices, ",
                    input->GetNumberOfLines(),
                    " lines): nothing to deform."));
    return false;
  }
  Eigen::Index f = 0;
  int c = 0;
  if (FindPointBeyond(T.faces, input->GetNumberOfPoints(), f, c))
  {
    vtkErrorMacro(<< mdcore::cat("Cell ",
                    T.cellOfTriangle[f],
                    " uses point ",
                    T.faces(f, c),
                    " beyond the ",
                    input->GetNumberOfPoints(),
                    " points."));
    return false;
  }
  if (T.numTriangulated > 0)
  {
    this->Warn(mdcore::cat(T.numTriangulated,
      " non-triangle cells (the first is cell ",
      T.firstTriangulated,
      ") were triangulated for the solve; the output keeps the input's cells."));
  }
  if (T.numCollapsed > 0)
  {
    this->Warn(mdcore::cat(T.numCollapsed,
      " triangles have two corners merged by MergePoints (the first in cell ",
      T.firstCollapsedCell,
      "): they are left out of the solve and their points move with the vertices they merged into."));
  }
  this->UpdateProgress(0.05);
  // Point messages, not scopes: a scope left open by an early error return would unbalance
  // the logger's scope stack.
  vtkLogF(TRACE, "triangulated: %d triangles", m);
  return true;
}

void vtkMaterialDeform::InitializeProblem(vtkPolyData* input, mdcore::DeformProblem& problem)
{
  const Triangulation& T = this->Internal->tris;
  problem.rest = VertexPositions(input->GetPoints(), T.weld);
  problem.faces = T.faces;
  problem.duals = mdcore::dual_edges(problem.faces, T.weld.NumberOfVertices());
  problem.faceLabel.assign(T.cellOfTriangle.begin(), T.cellOfTriangle.end());
  problem.pointLabel.assign(T.weld.firstPoint.begin(), T.weld.firstPoint.end());
}

bool vtkMaterialDeform::ReadRegion(vtkPolyData* input, vtkSelection* region, mdcore::DeformProblem& problem)
{
  if (!region)
  {
    return true;
  }
  // The union of its nodes' triangles.
  const Triangulation& T = this->Internal->tris;
  const Eigen::Index m = T.faces.rows();
  problem.region.assign(m, 0);
  std::vector<char> selected;
  for (unsigned int node = 0; node < region->GetNumberOfNodes(); ++node)
  {
    std::string error;
    if (!SelectedTriangles(input, region->GetNode(node), T, selected, error))
    {
      vtkErrorMacro(<< mdcore::cat("RegionOfInterest node ", node, ": ", error));
      return false;
    }
    for (Eigen::Index f = 0; f < m; ++f)
    {
      problem.region[f] = problem.region[f] || selected[f];
    }
  }
  if (std::find(problem.region.begin(), problem.region.end(), 1) == problem.region.end())
  {
    vtkErrorMacro(<< mdcore::cat("RegionOfInterest selects no triangles of the input (",
                    region->GetNumberOfNodes(),
                    " nodes): select the cells to deform, or disconnect it to deform the whole mesh."));
    return false;
  }
  return true;
}

void vtkMaterialDeform::FollowFreeComponents(mdcore::DeformProblem& problem)
{
  // Components without an anchor leave the solve; Deform carries them afterwards.
  mdcore::IdSample followed, stranded;
  this->Internal->follow = SplitFreeComponents(problem, this->Internal->tris, followed, stranded);
  if (!followed.empty())
  {
    const bool one = followed.count == 1;
    this->Warn(mdcore::cat(followed.count,
      one ? " connected component" : " connected components",
      " without an anchor (the first cell of each: ",
      followed.ids(),
      one ? ") follows the anchored surface nearest to it" : ") follow the anchored surface nearest to them",
      " (FreeComponents = Follow)."));
  }
  if (!stranded.empty())
  {
    this->Warn(mdcore::cat(stranded.count,
      " connected components without an anchor (the first cell of each: ",
      stranded.ids(),
      ") keep their rest positions: no anchored face has a positive area to follow."));
  }
}

bool vtkMaterialDeform::ReadPins(mdcore::DeformProblem& problem)
{
  const int k = problem.numAnchors;
  problem.pinned.assign(k, 0);
  if (this->DragAnchor >= k || this->DragAnchor < -1)
  {
    vtkErrorMacro(<< mdcore::cat("DragAnchor ",
                    this->DragAnchor,
                    " does not exist (there are ",
                    k,
                    " anchors, 0 to ",
                    k - 1,
                    "; -1 turns dragging off)."));
    return false;
  }
  if (this->DragAnchor >= 0)
  {
    problem.pinned[this->DragAnchor] = 1;
  }
  for (int a : this->Pinned)
  {
    if (a < 0 || a >= k)
    {
      vtkErrorMacro(<< mdcore::cat(
                      "PinnedAnchors: anchor ", a, " does not exist (there are ", k, " anchors, 0 to ", k - 1, ")."));
      return false;
    }
    problem.pinned[a] = 1;
  }
  return true;
}

bool vtkMaterialDeform::ReadStiffness(vtkPolyData* input, mdcore::DeformProblem& problem)
{
  // docs/method.md, Stiffness rules.
  const Triangulation& T = this->Internal->tris;
  const int numSolvedFaces = static_cast<int>(T.faces.rows());
  vtkDataArray* shearArray = nullptr;
  vtkDataArray* bendingArray = nullptr;
  int shearAssociation = 0, bendingAssociation = 0;
  std::string error;
  if (!GetStiffnessArray(
        this, input, ShearArrayIndex, StiffnessKind::Scalar, "Shear stiffness", shearArray, shearAssociation, error) ||
      !GetStiffnessArray(this,
        input,
        BendingArrayIndex,
        StiffnessKind::Bending,
        "Bending stiffness",
        bendingArray,
        bendingAssociation,
        error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  if (!shearArray)
  {
    problem.shear = Eigen::VectorXd::Ones(numSolvedFaces);
  }
  else if (shearAssociation == vtkDataObject::FIELD_ASSOCIATION_POINTS)
  {
    problem.shear = mdcore::shear_from_points(problem.faces, PointValues(shearArray, T, 0));
  }
  else
  {
    problem.shear = FaceValues(shearArray, T, 0);
  }
  if (!bendingArray)
  {
    problem.bending = shearArray ? mdcore::bending_from_faces(problem.duals, problem.shear)
                                 : Eigen::VectorXd::Ones(static_cast<Eigen::Index>(problem.duals.size()));
  }
  else if (!BendingFromArray(bendingArray, bendingAssociation, -1, T, problem, problem.bending, error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  return true;
}

bool vtkMaterialDeform::Factor(mdcore::DeformProblem problem)
{
  vtkLogScopeF(TRACE, "blend weights and factorization");
  mdcore::Report report = this->Internal->deformer.prepare(std::move(problem),
    [this](double f)
    {
      this->UpdateProgress(0.1 + 0.8 * f);
      return !this->CheckAbort();
    });
  for (const std::string& w : report.warnings)
  {
    this->Warn(w);
  }
  if (!report.ok)
  {
    if (!report.aborted)
    {
      vtkErrorMacro(<< report.error);
    }
    return false;
  }
  return true;
}

void vtkMaterialDeform::Warn(const std::string& text)
{
  // Real meshes can raise many warnings; a handful per execution says what matters.
  constexpr int MaxWarnings = 4;
  if (this->WarningsThisExecution < MaxWarnings)
  {
    vtkWarningMacro(<< text);
  }
  else if (this->WarningsThisExecution == MaxWarnings)
  {
    vtkWarningMacro(<< mdcore::cat("More warnings in this execution are not shown (at most ", MaxWarnings, " are)."));
  }
  ++this->WarningsThisExecution;
}

bool vtkMaterialDeform::CompleteProblem(vtkPolyData*, const Triangulation&, mdcore::DeformProblem&)
{
  return true;
}

bool vtkMaterialDeform::ComputeAxes(const mdcore::DeformProblem&, double axes[9])
{
  std::fill(axes, axes + 9, 0.0);
  axes[0] = axes[4] = axes[8] = 1.0;
  return true;
}

void vtkMaterialDeform::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const auto printList = [&](const char* name, const auto& values)
  {
    os << indent << name << ":";
    for (const auto& v : values)
    {
      os << " " << v;
    }
    os << "\n";
  };
  printList("AnchorRotations", this->Rotations);
  printList("AnchorScales", this->Scales);
  printList("AnchorTranslations", this->Translations);
  printList("PinnedAnchors", this->Pinned);
  os << indent << "AnchorIdArray: " << (this->AnchorIdArray ? this->AnchorIdArray : "(none)") << "\n";
  os << indent << "OutputWeights: " << this->OutputWeights << "\n";
  os << indent << "OutputPointsPrecision: " << this->OutputPointsPrecision << "\n";
  os << indent << "MergePoints: " << this->MergePoints << "\n";
  os << indent << "MergeTolerance: " << this->MergeTolerance << "\n";
  os << indent << "FreeComponents: " << (this->FreeComponents == FREE_FOLLOW ? "Follow" : "KeepAtRest") << "\n";
  os << indent << "ActiveAnchor: " << this->ActiveAnchor << "\n";
  os << indent << "DragAnchor: " << this->DragAnchor << "\n";
  os << indent << "TargetPosition: " << this->TargetPosition[0] << " " << this->TargetPosition[1] << " "
     << this->TargetPosition[2] << "\n";
  os << indent << "RotationAxisMode: " << this->RotationAxisMode << "\n";
  os << indent << "RotationAxis: " << this->RotationAxis[0] << " " << this->RotationAxis[1] << " "
     << this->RotationAxis[2] << "\n";
  os << indent << "Functional: " << this->Functional[0] << " " << this->Functional[1] << " " << this->Functional[2]
     << " " << this->Functional[3] << "\n";
  os << indent << "AngleSolver: " << this->AngleSolver << "\n";
  os << indent << "BruteForceSamples: " << this->BruteForceSamples << "\n";
  os << indent << "AngleRange: " << this->AngleRange[0] << " " << this->AngleRange[1] << "\n";
  os << indent << "CoarseSamples: " << this->CoarseSamples << "\n";
  os << indent << "ActiveAnchorRotation: " << this->ActiveAnchorRotation[0] << " " << this->ActiveAnchorRotation[1]
     << " " << this->ActiveAnchorRotation[2] << "\n";
  os << indent << "ActiveAnchorScale: " << this->ActiveAnchorScale[0] << " " << this->ActiveAnchorScale[1] << " "
     << this->ActiveAnchorScale[2] << "\n";
  os << indent << "ActiveAnchorPosition: " << this->ActiveAnchorPosition[0] << " " << this->ActiveAnchorPosition[1]
     << " " << this->ActiveAnchorPosition[2] << "\n";
  os << indent << "DragAnchorCentroid: " << this->DragAnchorCentroid[0] << " " << this->DragAnchorCentroid[1] << " "
     << this->DragAnchorCentroid[2] << "\n";
  os << indent << "AnchorCentroids:";
  for (vtkIdType a = 0; a < this->AnchorCentroids->GetNumberOfTuples(); ++a)
  {
    const double* c = this->AnchorCentroids->GetTuple3(a);
    os << " (" << c[0] << " " << c[1] << " " << c[2] << ")";
  }
  os << "\n";
  os << indent << "FactorizationCount: " << this->GetFactorizationCount() << "\n";
  os << indent << "NumberOfAnchors: " << this->GetNumberOfAnchors() << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
  os << indent << "ParallelSolver: " << (this->ParallelSolver == PARALLEL_DISTRIBUTED ? "Distributed" : "Gather")
     << "\n";
}
