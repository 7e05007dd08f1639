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
#include "vtkSelection.h"
#include "vtkSelectionNode.h"

#include "vtkMaterialDeformAdapter.h"
#include "vtkMaterialDeformParallel.h"

#include "DragSolver.h"
#include "MaterialDeformer.h"
#include "Stiffness.h"
#include "Transforms.h"
#include "UnionFind.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>
#include <tuple>

struct vtkMaterialDeform::Internals
{
  struct Key
  {
    // The arrays the factorizations read, by (object, MTime). ParaView shallow-copies the
    // input on every execution (its own MTime changes), but the arrays stay the same objects
    // until upstream really changes; MTimes are global and monotonic, so no reuse aliasing.
    std::vector<std::pair<const void*, vtkMTimeType>> arrays;
    vtkSelection* selection = nullptr;
    vtkMTimeType selectionTime = 0;
    vtkSelection* region = nullptr;
    vtkMTimeType regionTime = 0;
    std::string anchorArray;
    std::vector<std::pair<std::string, int>> arrayChoices; // (name, association) per stiffness array
    std::vector<int> pinned;
    double merge = -1.0; // MergeTolerance, or -1 with MergePoints off
    int freeComponents = 0;

    auto tie() const
    {
      return std::tie(
        arrays, selection, selectionTime, region, regionTime, anchorArray, arrayChoices, pinned, merge, freeComponents);
    }
    bool operator==(const Key& o) const { return this->tie() == o.tie(); }
  };
  Key key;
  bool valid = false;
  mdcore::MaterialDeformer deformer;
  mdcore::DragSolver drag; ///< caches the functionals' rest data per preparation
  vtkMaterialDeformDetail::Triangulation tris;
  std::vector<mdcore::Attachment> follow; ///< FreeComponents = Follow: the components carried
  int numAnchors = 0;
  std::vector<std::string> prepareWarnings;
};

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
    vtkErrorMacro("SetAnchorRotation: negative anchor index " << anchor);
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
    vtkErrorMacro("SetAnchorScale: negative anchor index " << anchor);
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
    vtkErrorMacro("SetAnchorTranslation: negative anchor index " << anchor);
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
  const vtkIdType numCells = input->GetNumberOfCells();
  if (input->GetNumberOfPoints() == 0 || numCells == 0)
  {
    vtkErrorMacro("The input mesh is empty (" << input->GetNumberOfPoints() << " points, " << numCells
                                              << " cells): MaterialDeform needs triangles.");
    return false;
  }
  vtkLogScopeF(TRACE, "MaterialDeform: prepare");
  I.tris = Triangulate(input);
  WeldPoints(input, this->MergePoints, this->MergeTolerance, I.tris);
  I.follow.clear();
  Triangulation& T = I.tris;
  const int m = static_cast<int>(T.faces.rows());
  if (m == 0)
  {
    if (T.numCollapsed > 0)
    {
      vtkErrorMacro("Every triangle of the input has two corners within MergeTolerance of each other ("
                    << T.numCollapsed
                    << " triangles): nothing to deform; lower MergeTolerance or turn MergePoints off.");
      return false;
    }
    vtkErrorMacro("The input has no triangles, polygons or strips (" << input->GetNumberOfVerts() << " vertices, "
                                                                     << input->GetNumberOfLines()
                                                                     << " lines): nothing to deform.");
    return false;
  }
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (T.faces(f, c) < 0 || T.faces(f, c) >= input->GetNumberOfPoints())
      {
        vtkErrorMacro("Cell " << T.cellOfTriangle[f] << " uses point " << T.faces(f, c) << " beyond the "
                              << input->GetNumberOfPoints() << " points.");
        return false;
      }
    }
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

  mdcore::DeformProblem problem;
  const int n = T.weld.NumberOfVertices();
  problem.rest = VertexPositions(input->GetPoints(), T.weld);
  problem.faces = T.faces;
  problem.duals = mdcore::dual_edges(problem.faces, n);
  problem.faceLabel.assign(T.cellOfTriangle.begin(), T.cellOfTriangle.end());
  problem.pointLabel.assign(T.weld.firstPoint.begin(), T.weld.firstPoint.end());
  this->UpdateProgress(0.05);

  // Point messages, not scopes: a scope left open by an early error return would unbalance
  // the logger's scope stack.
  vtkLogF(TRACE, "triangulated: %d triangles, %zu dual edges", m, problem.duals.size());
  // ---- anchors
  problem.anchorOfFace = Eigen::VectorXi::Constant(m, -1);
  int k = 0;
  if (selection)
  {
    std::vector<char> selected;
    std::vector<int> parent(m);
    mdcore::IdSample beyondNodes, overlapNodes;
    std::string firstBeyond, firstOverlapText;
    for (unsigned int node = 0; node < selection->GetNumberOfNodes(); ++node)
    {
      std::string error;
      vtkSelectionNode* selNode = selection->GetNode(node);
      if (!SelectedTriangles(input, selNode, T, selected, error))
      {
        vtkErrorMacro("Selection node " << node << ": " << error);
        return false;
      }
      const std::string beyond = IdsBeyondInput(input, selNode);
      if (std::find(selected.begin(), selected.end(), 1) == selected.end())
      {
        vtkErrorMacro("Selection node " << node << " (of " << selection->GetNumberOfNodes()
                                        << ") selects no triangles of the input, so it gives no anchor"
                                        << (beyond.empty() ? "" : " (" + beyond + ")")
                                        << (selNode->GetFieldType() == vtkSelectionNode::POINT
                                               ? " (a point selection selects the faces whose three points are all "
                                                 "selected)."
                                               : "."));
        return false;
      }
      if (!beyond.empty())
      {
        beyondNodes.add(node);
        firstBeyond = firstBeyond.empty() ? beyond : firstBeyond;
      }
      // Edge-connected components of the node's faces, numbered by smallest cell id
      // (triangles are in cell id order, so by smallest triangle index).
      std::iota(parent.begin(), parent.end(), 0);
      for (const mdcore::DualEdge& e : problem.duals)
      {
        if (selected[e.face[0]] && selected[e.face[1]])
        {
          parent[mdcore::find_root(parent, e.face[0])] = mdcore::find_root(parent, e.face[1]);
        }
      }
      std::vector<int> anchorOfRoot(m, -1);
      int overlaps = 0, firstOverlap = -1;
      for (int f = 0; f < m; ++f)
      {
        if (!selected[f])
        {
          continue;
        }
        if (problem.anchorOfFace[f] >= 0)
        {
          if (overlaps++ == 0)
          {
            firstOverlap = f;
          }
          continue;
        }
        // A component numbered by its first face not taken by an earlier node (one that lies
        // wholly in earlier nodes gives no anchor, rather than an empty one).
        const int r = mdcore::find_root(parent, f);
        if (anchorOfRoot[r] < 0)
        {
          anchorOfRoot[r] = k++;
        }
        problem.anchorOfFace[f] = anchorOfRoot[r];
      }
      if (overlaps > 0)
      {
        if (overlapNodes.empty())
        {
          firstOverlapText =
            mdcore::cat(overlaps, " triangles (the first in cell ", T.cellOfTriangle[firstOverlap], ")");
        }
        overlapNodes.add(node);
      }
    }
    if (!beyondNodes.empty())
    {
      this->Warn(mdcore::cat(beyondNodes.count == 1 ? "Selection node " : "Selection nodes ",
        beyondNodes.ids(),
        ": ",
        firstBeyond,
        beyondNodes.count == 1 ? "." : " (in the first of them)."));
    }
    if (!overlapNodes.empty())
    {
      const bool one = overlapNodes.count == 1;
      this->Warn(mdcore::cat(one ? "Selection node " : "Selection nodes ",
        overlapNodes.ids(),
        one ? " overlaps an earlier node in " : " overlap earlier nodes, the first of them in ",
        firstOverlapText,
        ": they stay in the earlier anchor."));
    }
  }
  else
  {
    vtkDataArray* ids = this->AnchorIdArray ? input->GetCellData()->GetArray(this->AnchorIdArray) : nullptr;
    if (!ids && this->AnchorIdArray && input->GetCellData()->GetAbstractArray(this->AnchorIdArray))
    {
      vtkErrorMacro("Anchor id array '" << this->AnchorIdArray << "' is not numeric ("
                                        << input->GetCellData()->GetAbstractArray(this->AnchorIdArray)->GetClassName()
                                        << "): it must be an integer cell array with 1 component.");
      return false;
    }
    if (!ids)
    {
      vtkErrorMacro("No anchors: connect a selection of anchor cells to the Selection input, or give an integer "
                    "cell array named by AnchorIdArray (currently '"
                    << (this->AnchorIdArray ? this->AnchorIdArray : "") << "', not in the input's cell data).");
      return false;
    }
    if (!IsIntegerType(ids->GetDataType()) || ids->GetNumberOfComponents() != 1)
    {
      vtkErrorMacro("Anchor id array '" << this->AnchorIdArray
                                        << "' must be an integer cell array with 1 component (it is "
                                        << ids->GetDataTypeAsString() << " with " << ids->GetNumberOfComponents()
                                        << " components).");
      return false;
    }
    for (int f = 0; f < m; ++f)
    {
      const double v = ids->GetTuple1(T.cellOfTriangle[f]);
      if (v >= 0)
      {
        if (v > 1e7)
        {
          vtkErrorMacro("Anchor id array '" << this->AnchorIdArray << "' gives cell " << T.cellOfTriangle[f]
                                            << " the anchor id " << v << ": too large.");
          return false;
        }
        problem.anchorOfFace[f] = static_cast<int>(v);
        k = std::max(k, static_cast<int>(v) + 1);
      }
    }
    if (k == 0)
    {
      vtkErrorMacro("Anchor id array '" << this->AnchorIdArray << "' marks no cell as an anchor (all values < 0).");
      return false;
    }
  }
  problem.numAnchors = k;
  I.numAnchors = k;

  // ---- region of interest: the union of its nodes' triangles
  if (vtkSelection* region = vtkSelection::GetData(inputVector[2], 0))
  {
    problem.region.assign(m, 0);
    std::vector<char> selected;
    for (unsigned int node = 0; node < region->GetNumberOfNodes(); ++node)
    {
      std::string error;
      if (!SelectedTriangles(input, region->GetNode(node), T, selected, error))
      {
        vtkErrorMacro("RegionOfInterest node " << node << ": " << error);
        return false;
      }
      for (int f = 0; f < m; ++f)
      {
        problem.region[f] = problem.region[f] || selected[f];
      }
    }
    if (std::find(problem.region.begin(), problem.region.end(), 1) == problem.region.end())
    {
      vtkErrorMacro("RegionOfInterest selects no triangles of the input ("
                    << region->GetNumberOfNodes()
                    << " nodes): select the cells to deform, or disconnect it to deform the whole mesh.");
      return false;
    }
  }

  vtkLogF(TRACE, "%d anchors", k);
  // ---- components without an anchor (Follow): out of the solve, carried afterwards
  if (this->FreeComponents == FREE_FOLLOW && k > 0)
  {
    mdcore::IdSample followed, stranded;
    I.follow = SplitFreeComponents(problem, T, followed, stranded);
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
  const int numSolvedFaces = static_cast<int>(T.faces.rows());
  // ---- pinned anchors
  problem.pinned.assign(k, 0);
  if (this->DragAnchor >= k || this->DragAnchor < -1)
  {
    vtkErrorMacro("DragAnchor " << this->DragAnchor << " does not exist (there are " << k << " anchors, 0 to " << k - 1
                                << "; -1 turns dragging off).");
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
      vtkErrorMacro(
        "PinnedAnchors: anchor " << a << " does not exist (there are " << k << " anchors, 0 to " << k - 1 << ").");
      return false;
    }
    problem.pinned[a] = 1;
  }

  // ---- stiffness (docs/method.md, Stiffness rules)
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
  if (!this->CompleteProblem(input, T, problem))
  {
    return false;
  }
  this->UpdateProgress(0.1);
  if (this->CheckAbort())
  {
    return false;
  }

  // ---- factor both systems
  vtkLogScopeF(TRACE, "blend weights and factorization");
  mdcore::Report report = I.deformer.prepare(std::move(problem),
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

bool vtkMaterialDeform::Deform(vtkPolyData* input, vtkPolyData* output)
{
  Internals& I = *this->Internal;
  const int k = I.numAnchors;
  const std::vector<Eigen::Vector3d>& centroids = I.deformer.anchorCentroids();
  this->AnchorCentroids->SetNumberOfTuples(static_cast<vtkIdType>(centroids.size()));
  for (std::size_t a = 0; a < centroids.size(); ++a)
  {
    this->AnchorCentroids->SetTypedTuple(static_cast<vtkIdType>(a), centroids[a].data());
  }
  if (this->GetNumberOfAnchorRotations() > k || this->GetNumberOfAnchorScales() > k ||
      this->GetNumberOfAnchorTranslations() > k)
  {
    this->Warn(mdcore::cat("More transforms than anchors (",
      this->GetNumberOfAnchorRotations(),
      " rotations, ",
      this->GetNumberOfAnchorScales(),
      " scales, ",
      this->GetNumberOfAnchorTranslations(),
      " translations for ",
      k,
      " anchors): the extra entries are ignored."));
  }
  std::vector<mdcore::AnchorTransform> transforms(k);
  for (int a = 0; a < k; ++a)
  {
    if (a < this->GetNumberOfAnchorRotations())
    {
      const double* r = &this->Rotations[4 * a];
      transforms[a].axis = Eigen::Vector3d(r[0], r[1], r[2]);
      transforms[a].angleDegrees = r[3];
    }
    if (a < this->GetNumberOfAnchorScales())
    {
      transforms[a].scale = this->Scales[a];
    }
    if (a < this->GetNumberOfAnchorTranslations())
    {
      transforms[a].translation = Eigen::Map<const Eigen::Vector3d>(&this->Translations[3 * a]);
    }
  }
  if (this->ActiveAnchor >= k)
  {
    vtkErrorMacro("ActiveAnchor " << this->ActiveAnchor << " does not exist (there are " << k << " anchors, 0 to "
                                  << k - 1 << ").");
    return false;
  }
  if (this->ActiveAnchor >= 0)
  {
    // The box's orientation: R = Rz Rx Ry (vtkTransform RotateZ, RotateX, RotateY).
    const double* e = this->ActiveAnchorRotation;
    const double* sc = this->ActiveAnchorScale;
    if (!(std::isfinite(e[0]) && std::isfinite(e[1]) && std::isfinite(e[2])) ||
        !(sc[0] > 0 && sc[1] > 0 && sc[2] > 0 && std::isfinite(sc[0] * sc[1] * sc[2])))
    {
      vtkErrorMacro("ActiveAnchorRotation must be finite and ActiveAnchorScale > 0 (rotation "
                    << e[0] << " " << e[1] << " " << e[2] << ", scale " << sc[0] << " " << sc[1] << " " << sc[2]
                    << ").");
      return false;
    }
    const mdcore::AxisAngleDegrees R = mdcore::axis_angle_from_euler_zxy_degrees(Eigen::Map<const Eigen::Vector3d>(e));
    mdcore::AnchorTransform& t = transforms[this->ActiveAnchor];
    t.axis = R.axis;
    t.angleDegrees = R.angleDegrees;
    t.scale = std::cbrt(sc[0] * sc[1] * sc[2]);
    t.translation = Eigen::Map<const Eigen::Vector3d>(this->ActiveAnchorPosition);
  }
  this->EffectiveRotations.clear();
  this->EffectiveScales.clear();
  for (const mdcore::AnchorTransform& t : transforms)
  {
    this->EffectiveRotations.insert(
      this->EffectiveRotations.end(), { t.axis[0], t.axis[1], t.axis[2], t.angleDegrees });
    this->EffectiveScales.push_back(t.scale);
  }
  mdcore::Points deformed;
  double axes[9];
  if (!this->ComputeAxes(this->Internal->deformer.problem(), axes))
  {
    return false;
  }
  // The drag search on the prepared deformer (docs/method.md, Drag); false after an error.
  const auto solveDrag = [&](const Eigen::Matrix3d& axes, mdcore::DragResult& result)
  {
    const int d = this->DragAnchor;
    const Eigen::Vector3d centroid = I.deformer.anchorCentroids()[d];
    std::copy_n(centroid.data(), 3, this->DragAnchorCentroid);
    for (int c = 0; c < 4; ++c)
    {
      if (!(this->Functional[c] >= 0.0) || !std::isfinite(this->Functional[c]))
      {
        vtkErrorMacro("Functional: the weight of " << mdcore::drag_term_name(c) << " is " << this->Functional[c]
                                                   << "; weights must be finite and >= 0.");
        return false;
      }
    }
    mdcore::DragOptions o;
    o.dragAnchor = d;
    o.target = Eigen::Map<const Eigen::Vector3d>(this->TargetPosition);
    o.axisMode =
      this->RotationAxisMode == AXIS_FIXED
        ? mdcore::RotationAxisMode::Fixed
        : (this->RotationAxisMode == AXIS_FREE ? mdcore::RotationAxisMode::Free : mdcore::RotationAxisMode::Auto);
    o.fixedAxis = Eigen::Map<const Eigen::Vector3d>(this->RotationAxis);
    o.functional = Eigen::Map<const Eigen::Vector4d>(this->Functional);
    o.solver = this->AngleSolver == SOLVER_BRUTE_FORCE
                 ? mdcore::AngleSolver::BruteForce
                 : (this->AngleSolver == SOLVER_BINARY_SEARCH ? mdcore::AngleSolver::BinarySearch
                                                              : mdcore::AngleSolver::Parabolic);
    o.bruteForceSamples = this->BruteForceSamples;
    o.angleMin = this->AngleRange[0];
    o.angleMax = this->AngleRange[1];
    o.coarseSamples = this->CoarseSamples;
    const mdcore::Report report = I.drag.solve(I.deformer, transforms, o, result, axes);
    for (const std::string& w : report.warnings)
    {
      this->Warn("Drag: " + w);
    }
    if (!report.ok)
    {
      vtkErrorMacro(<< "Drag (DragAnchor " << d << "): " << report.error);
      return false;
    }
    return true;
  };
  const Eigen::Matrix3d frame = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(axes);
  mdcore::DragResult drag;
  if (this->DragAnchor >= 0)
  {
    if (!solveDrag(frame, drag))
    {
      return false;
    }
    deformed = std::move(drag.positions);
    transforms[this->DragAnchor] = drag.transform;
    const double toDegrees = 180.0 / vtkMath::Pi();
    std::copy_n(std::begin({ drag.axis[0], drag.axis[1], drag.axis[2], drag.angle * toDegrees }),
      4,
      this->EffectiveRotations.begin() + 4 * this->DragAnchor);
  }
  else
  {
    mdcore::Report report = I.deformer.deform(transforms, deformed, frame);
    if (!report.ok)
    {
      vtkErrorMacro(<< "AnchorRotations/AnchorScales/AnchorTranslations: " << report.error);
      return false;
    }
  }
  carry_points(I.deformer.problem().rest, I.deformer.problem().faces, I.follow, deformed);
  for (Eigen::Index v = 0; v < deformed.rows(); ++v)
  {
    if (!deformed.row(v).allFinite())
    {
      vtkErrorMacro("The solve produced a non-finite position at point "
                    << I.tris.weld.firstPoint[v]
                    << " (the transforms or coordinates overflow double precision); no output.");
      return false;
    }
  }
  this->UpdateProgress(0.95);

  output->ShallowCopy(input);
  vtkNew<vtkPoints> points;
  points->SetDataType(this->OutputPointsPrecision == vtkAlgorithm::DEFAULT_PRECISION ? input->GetPoints()->GetDataType()
                      : this->OutputPointsPrecision == vtkAlgorithm::SINGLE_PRECISION ? VTK_FLOAT
                                                                                      : VTK_DOUBLE);
  ScatterPositions(deformed, I.tris.weld, points);
  output->SetPoints(points);

  const vtkIdType numCells = input->GetNumberOfCells();
  vtkNew<vtkIntArray> anchorId;
  anchorId->SetName("AnchorId");
  anchorId->SetNumberOfTuples(numCells);
  anchorId->FillValue(-1);
  const Eigen::VectorXi& anchorOfFace = I.deformer.problem().anchorOfFace;
  for (size_t f = 0; f < I.tris.cellOfTriangle.size(); ++f)
  {
    anchorId->SetValue(I.tris.cellOfTriangle[f], anchorOfFace[static_cast<Eigen::Index>(f)]);
  }
  output->GetCellData()->AddArray(anchorId);
  if (this->DragAnchor >= 0)
  {
    vtkNew<vtkDoubleArray> angle;
    angle->SetName("DragAngle");
    angle->InsertNextValue(drag.angle);
    vtkNew<vtkDoubleArray> axis;
    axis->SetName("DragAxis");
    axis->SetNumberOfComponents(3);
    axis->InsertNextTuple(drag.axis.data());
    vtkNew<vtkIntArray> evaluations;
    evaluations->SetName("DragEvaluations");
    evaluations->InsertNextValue(drag.evaluations);
    output->GetFieldData()->AddArray(angle);
    output->GetFieldData()->AddArray(axis);
    output->GetFieldData()->AddArray(evaluations);
  }
  if (this->OutputWeights)
  {
    vtkNew<vtkDoubleArray> weights;
    weights->SetName("BlendWeights");
    weights->SetNumberOfComponents(k);
    weights->SetNumberOfTuples(numCells);
    weights->Fill(0.0);
    std::vector<int> count(numCells, 0);
    const mdcore::Weights& W = I.deformer.weights();
    for (size_t f = 0; f < I.tris.cellOfTriangle.size(); ++f)
    {
      const vtkIdType c = I.tris.cellOfTriangle[f];
      ++count[c];
      for (int a = 0; a < k; ++a)
      {
        weights->SetComponent(c, a, weights->GetComponent(c, a) + W(static_cast<Eigen::Index>(f), a));
      }
    }
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      if (count[c] > 1)
      {
        for (int a = 0; a < k; ++a)
        {
          weights->SetComponent(c, a, weights->GetComponent(c, a) / count[c]);
        }
      }
    }
    output->GetCellData()->AddArray(weights);
  }
  this->UpdateProgress(1.0);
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
    vtkWarningMacro("More warnings in this execution are not shown (at most " << MaxWarnings << " are).");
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
}
