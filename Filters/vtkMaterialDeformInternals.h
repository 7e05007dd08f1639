// Private to the MaterialDeform::Filters module: what vtkMaterialDeform and its
// subclasses share (input triangulation, selection to anchors, stiffness arrays, the cache).
#ifndef vtkMaterialDeformInternals_h
#define vtkMaterialDeformInternals_h

#include "vtkMaterialDeform.h"

#include "DragSolver.h"
#include "MaterialDeformer.h"
#include "UnionFind.h"

#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

class vtkAlgorithm;
class vtkDataArray;
class vtkPolyData;
class vtkSelection;
class vtkSelectionNode;

namespace vtkMaterialDeformDetail
{
constexpr int ShearArrayIndex = 0;
constexpr int BendingArrayIndex = 1;

template<typename... Parts>
std::string Cat(const Parts&... parts)
{
  std::ostringstream s;
  (s << ... << parts);
  return s.str();
}

/// The input's triangles: internal triangulation of polygons and strips, with the input
/// cell id of every triangle.
struct Triangulation
{
  mdcore::Faces faces;
  std::vector<vtkIdType> cellOfTriangle;
  vtkIdType numTriangulated = 0; // non-triangle cells that were split
  vtkIdType firstTriangulated = -1;
  bool allTriangles = true;
};

/// Triangulates the input's polygons and strips (fast path for all-triangle meshes).
Triangulation Triangulate(vtkPolyData* input);

/// Per triangle flags of one selection node (a point selection selects the faces whose
/// three points are all selected). False with `error` if the selection cannot be applied.
bool SelectedTriangles(vtkPolyData* input,
  vtkSelectionNode* node,
  const Triangulation& tris,
  std::vector<char>& selected,
  std::string& error);

/// For an index selection node (cell or point ids): a warning naming the ids beyond the
/// input's cells or points, which vtkExtractSelection ignores silently; empty if none.
std::string IdsBeyondInput(vtkPolyData* input, vtkSelectionNode* node);

bool IsIntegerType(int vtkType);
std::string AssociationName(int association);

/// What a stiffness array may hold: a scalar, bending (scalar or 3-component cell "per face
/// edge"), or one component per axis (3 components, point or cell).
enum class StiffnessKind
{
  Scalar,
  Bending,
  PerAxis
};

/// The stiffness array the user picked for input array `index` (null for none), validated:
/// point or cell data, the right component count, every value finite and > 0.
bool GetStiffnessArray(vtkAlgorithm* self,
  vtkPolyData* input,
  int index,
  StiffnessKind kind,
  const char* what,
  vtkDataArray*& array,
  int& association,
  std::string& error);

/// Component `component` of a point array (#V values) or of a cell array per triangle
/// (#F values, through the triangle's input cell).
Eigen::VectorXd PointValues(vtkDataArray* array, Eigen::Index numPoints, int component);
Eigen::VectorXd FaceValues(vtkDataArray* array, const Triangulation& tris, int component);

/// Bending per dual edge (DESIGN.md section 2) from a validated array: point data -> rule 2,
/// 3-component cell data with component < 0 -> rule 1 (per face edge), cell data -> rule 3.
/// component >= 0 reads that component of a 3-component array as a scalar field.
bool BendingFromArray(vtkDataArray* array,
  int association,
  int component,
  const Triangulation& tris,
  const mdcore::DeformProblem& problem,
  Eigen::VectorXd& bending,
  std::string& error);
} // namespace vtkMaterialDeformDetail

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

    auto tie() const
    {
      return std::tie(arrays, selection, selectionTime, region, regionTime, anchorArray, arrayChoices, pinned);
    }
    bool operator==(const Key& o) const { return this->tie() == o.tie(); }
  };
  Key key;
  bool valid = false;
  mdcore::MaterialDeformer deformer;
  mdcore::DragSolver drag; ///< caches the functionals' rest data per preparation
  vtkMaterialDeformDetail::Triangulation tris;
  int numAnchors = 0;
  std::vector<std::string> prepareWarnings;
};

#endif
