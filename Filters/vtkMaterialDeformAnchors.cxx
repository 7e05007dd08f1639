// vtkMaterialDeform's anchor step of Prepare: anchors from a selection (one per
// edge-connected component of each node's triangles) or from an integer cell array.
#include "vtkMaterialDeform.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkPolyData.h"
#include "vtkSelection.h"
#include "vtkSelectionNode.h"

#include "vtkMaterialDeformInternals.h"

#include "UnionFind.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

using namespace vtkMaterialDeformDetail;

bool vtkMaterialDeform::ReadAnchors(vtkPolyData* input, vtkSelection* selection, mdcore::DeformProblem& problem)
{
  const Triangulation& T = this->Internal->tris;
  problem.anchorOfFace = Eigen::VectorXi::Constant(T.faces.rows(), -1);
  problem.numAnchors = 0;
  const bool ok =
    selection ? this->AnchorsFromSelection(input, selection, problem) : this->AnchorsFromArray(input, problem);
  this->Internal->numAnchors = problem.numAnchors;
  return ok;
}

namespace
{
/// Numbers the edge-connected components of the `selected` faces that no earlier node took
/// as anchors numAnchors, numAnchors + 1, ... (by their first face; faces are in cell id
/// order), in anchorOfFace. Faces an earlier node took stay in its anchor: returns how many,
/// and the first in `firstOverlap`.
int AddSelectedAnchors(const std::vector<char>& selected,
  const std::vector<mdcore::DualEdge>& duals,
  Eigen::VectorXi& anchorOfFace,
  int& numAnchors,
  int& firstOverlap)
{
  const int m = static_cast<int>(anchorOfFace.size());
  std::vector<int> parent(m);
  std::iota(parent.begin(), parent.end(), 0);
  for (const mdcore::DualEdge& e : duals)
  {
    if (selected[e.face[0]] && selected[e.face[1]])
    {
      parent[mdcore::find_root(parent, e.face[0])] = mdcore::find_root(parent, e.face[1]);
    }
  }
  std::vector<int> anchorOfRoot(m, -1);
  int overlaps = 0;
  for (int f = 0; f < m; ++f)
  {
    if (!selected[f])
    {
      continue;
    }
    if (anchorOfFace[f] >= 0)
    {
      firstOverlap = overlaps++ == 0 ? f : firstOverlap;
      continue;
    }
    // A component numbered by its first face not taken by an earlier node (one that lies
    // wholly in earlier nodes gives no anchor, rather than an empty one).
    const int r = mdcore::find_root(parent, f);
    if (anchorOfRoot[r] < 0)
    {
      anchorOfRoot[r] = numAnchors++;
    }
    anchorOfFace[f] = anchorOfRoot[r];
  }
  return overlaps;
}
} // namespace

bool vtkMaterialDeform::AnchorsFromSelection(vtkPolyData* input,
  vtkSelection* selection,
  mdcore::DeformProblem& problem)
{
  const Triangulation& T = this->Internal->tris;
  std::vector<char> selected;
  mdcore::IdSample beyondNodes, overlapNodes;
  std::string firstBeyond, firstOverlapText;
  for (unsigned int node = 0; node < selection->GetNumberOfNodes(); ++node)
  {
    std::string error;
    vtkSelectionNode* selNode = selection->GetNode(node);
    if (!SelectedTriangles(input, selNode, T, selected, error))
    {
      vtkErrorMacro(<< mdcore::cat("Selection node ", node, ": ", error));
      return false;
    }
    const std::string beyond = IdsBeyondInput(input, selNode);
    if (std::find(selected.begin(), selected.end(), 1) == selected.end())
    {
      vtkErrorMacro(<< mdcore::cat("Selection node ",
                      node,
                      " (of ",
                      selection->GetNumberOfNodes(),
                      ") selects no triangles of the input, so it gives no anchor",
                      (beyond.empty() ? "" : " (" + beyond + ")"),
                      (selNode->GetFieldType() == vtkSelectionNode::POINT
                          ? " (a point selection selects the faces whose three points are all "
                            "selected)."
                          : ".")));
      return false;
    }
    if (!beyond.empty())
    {
      beyondNodes.add(node);
      firstBeyond = firstBeyond.empty() ? beyond : firstBeyond;
    }
    int firstOverlap = -1;
    const int overlaps =
      AddSelectedAnchors(selected, problem.duals, problem.anchorOfFace, problem.numAnchors, firstOverlap);
    if (overlaps > 0)
    {
      if (overlapNodes.empty())
      {
        firstOverlapText = mdcore::cat(overlaps, " triangles (the first in cell ", T.cellOfTriangle[firstOverlap], ")");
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
  return true;
}

bool vtkMaterialDeform::AnchorsFromArray(vtkPolyData* input, mdcore::DeformProblem& problem)
{
  const Triangulation& T = this->Internal->tris;
  vtkDataArray* ids = this->AnchorIdArray ? input->GetCellData()->GetArray(this->AnchorIdArray) : nullptr;
  if (!ids && this->AnchorIdArray && input->GetCellData()->GetAbstractArray(this->AnchorIdArray))
  {
    vtkErrorMacro(<< mdcore::cat("Anchor id array '",
                    this->AnchorIdArray,
                    "' is not numeric (",
                    input->GetCellData()->GetAbstractArray(this->AnchorIdArray)->GetClassName(),
                    "): it must be an integer cell array with 1 component."));
    return false;
  }
  if (!ids)
  {
    vtkErrorMacro(<< mdcore::cat(
                    "No anchors: connect a selection of anchor cells to the Selection input, or give an integer "
                    "cell array named by AnchorIdArray (currently '",
                    (this->AnchorIdArray ? this->AnchorIdArray : ""),
                    "', not in the input's cell data)."));
    return false;
  }
  if (!IsIntegerType(ids->GetDataType()) || ids->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro(<< mdcore::cat("Anchor id array '",
                    this->AnchorIdArray,
                    "' must be an integer cell array with 1 component (it is ",
                    ids->GetDataTypeAsString(),
                    " with ",
                    ids->GetNumberOfComponents(),
                    " components)."));
    return false;
  }
  for (Eigen::Index f = 0; f < problem.anchorOfFace.size(); ++f)
  {
    const double v = ids->GetTuple1(T.cellOfTriangle[f]);
    if (v >= 0)
    {
      if (v > 1e7)
      {
        vtkErrorMacro(<< mdcore::cat("Anchor id array '",
                        this->AnchorIdArray,
                        "' gives cell ",
                        T.cellOfTriangle[f],
                        " the anchor id ",
                        v,
                        ": too large."));
        return false;
      }
      problem.anchorOfFace[f] = static_cast<int>(v);
      problem.numAnchors = std::max(problem.numAnchors, static_cast<int>(v) + 1);
    }
  }
  if (problem.numAnchors == 0)
  {
    vtkErrorMacro(<< mdcore::cat(
                    "Anchor id array '", this->AnchorIdArray, "' marks no cell as an anchor (all values < 0)."));
    return false;
  }
  return true;
}
