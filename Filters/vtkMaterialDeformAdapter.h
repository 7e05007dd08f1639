// Private to the MaterialDeform::Filters module: the one adapter between VTK data and the
// VTK-free core that all four filters and the parallel path use (triangulation and welding,
// selections to triangles, stiffness arrays, points conversion, messages, pipeline helpers).
#ifndef vtkMaterialDeformAdapter_h
#define vtkMaterialDeformAdapter_h

#include "vtkType.h"

#include "Attachment.h"
#include "LargeBuffer.h"
#include "MaterialDeformer.h"
#include "Messages.h"

#include <string>
#include <vector>

class vtkAlgorithm;
class vtkInformationVector;
class vtkDataArray;
class vtkPoints;
class vtkPolyData;
class vtkSelection;
class vtkSelectionNode;

namespace vtkMaterialDeformDetail
{
constexpr int ShearArrayIndex = 0;
constexpr int BendingArrayIndex = 1;

/// Coincident input points as one vertex of the solve (the MergePoints property): the vertex
/// of every input point, and the first (lowest-numbered) point of every vertex, which gives
/// its rest position. Vertices are numbered in the order of their first points, so a mesh
/// without coincident points (or merging off) gives vertex p = point p.
struct Welding
{
  mdcore::LargeVector<int> vertexOfPoint; ///< #points
  std::vector<vtkIdType> firstPoint;      ///< #vertices, ascending
  bool identity = true;                   ///< vertex p is point p

  int NumberOfVertices() const { return static_cast<int>(this->firstPoint.size()); }
};

/// The input's triangles as the solve sees them: polygons and strips triangulated, points
/// welded into vertices, with the input cell id of every triangle.
struct Triangulation
{
  mdcore::Faces faces; ///< #triangles by 3 vertex ids
  mdcore::LargeVector<vtkIdType> cellOfTriangle;
  vtkIdType numTriangulated = 0; // non-triangle cells that were split
  vtkIdType firstTriangulated = -1;
  bool allTriangles = true;
  Welding weld;
  vtkIdType numCollapsed = 0; ///< triangles dropped because welding merged two of their corners
  vtkIdType firstCollapsedCell = -1;
};

/// Triangulates the input's polygons and strips (fast path for all-triangle meshes), in
/// input point ids; WeldPoints then fills the welding.
Triangulation Triangulate(vtkPolyData* input);

/// Welds the input's identical points (hashing) and then its points closer than tolerance x
/// (bounding-box diagonal) on open edges (vtkStaticPointLocator::MergePoints over one point of
/// each such group) into one vertex (merge false: the identity), rewrites the
/// triangles (tris as Triangulate made it, in point ids) in vertex ids and drops those whose
/// corners merged.
void WeldPoints(vtkPolyData* input, bool merge, double tolerance, Triangulation& tris);

/// The connected components (of vertices) without an anchor that FreeComponents = Follow
/// moves: it takes them out of the problem and the triangulation (their vertices stay, unused
/// by any face) and returns how each follows the anchored surface nearest to it at rest
/// (faces numbered as in the reduced problem). A component follows if no face of it is an
/// anchor and all its faces are in the region. `followed` gets the first cell of each;
/// when no anchored face has positive area they all stay (`stranded`) and nothing changes.
/// The problem's duals are rebuilt when faces go.
std::vector<mdcore::Attachment> SplitFreeComponents(mdcore::DeformProblem& problem,
  Triangulation& tris,
  mdcore::IdSample& followed,
  mdcore::IdSample& stranded);

/// #points by 3: every point's position, unwelded.
mdcore::Points PointPositions(vtkPoints* points);

/// #vertices by 3 rest positions: each vertex at its first point.
mdcore::Points VertexPositions(vtkPoints* points, const Welding& weld);

/// Writes the positions of the vertices (#vertices by 3) to all their points.
void ScatterPositions(const mdcore::Points& vertices, const Welding& weld, vtkPoints* points);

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

/// Per vertex (group of welded points) from one value per input point: the points' value if
/// they all agree (bit for bit), else their mean; `differing` (if given) gets the first point
/// of each group that disagreed.
Eigen::VectorXd GroupValues(const Eigen::VectorXd& perPoint, const Welding& weld, mdcore::IdSample* differing);

/// Component `component` of a point array per vertex (GroupValues), or of a cell array per
/// triangle (through the triangle's input cell).
Eigen::VectorXd PointValues(vtkDataArray* array, const Triangulation& tris, int component);
Eigen::VectorXd FaceValues(vtkDataArray* array, const Triangulation& tris, int component);

/// Bending per dual edge (docs/method.md, Stiffness rules) from a validated array: point data -> rule 2,
/// 3-component cell data with component < 0 -> rule 1 (per face edge), cell data -> rule 3.
/// component >= 0 reads that component of a 3-component array as a scalar field.
bool BendingFromArray(vtkDataArray* array,
  int association,
  int component,
  const Triangulation& tris,
  const mdcore::DeformProblem& problem,
  Eigen::VectorXd& bending,
  std::string& error);
/// Asks every input connection of ports [0, numPorts) for the whole data set (piece 0 of 1,
/// no ghosts): for filters whose result is global (distances, learned percentiles).
void RequestWholeInput(vtkInformationVector** inputVector, int numPorts);

/// Temporal mode of a pose port: its number of time steps when it has exactly one connection
/// whose source has time steps, else 0.
int NumberOfTimeSteps(vtkInformationVector* poses);

// ---- Shared by PaintStiffness and LearnStiffness.

/// True when output port 0 is asked for a piece after the first: a rank > 0 of a filter whose
/// result is global, which leaves it on rank 0 and outputs nothing.
bool IsLaterPiece(vtkInformationVector* outputVector);

/// The first triangle corner (face, corner) naming a point outside [0, numPoints); false if
/// every corner is a point of the input.
bool FindPointBeyond(const mdcore::Faces& faces, vtkIdType numPoints, Eigen::Index& face, int& corner);

// ---- The selection rule on one rank's piece (the parallel path)

/// True when vtkExtractSelection marks a node's points (a point selection, unless of the
/// cells containing them), which SelectedTriangles then reads; else it marks cells or nothing.
bool MarksPoints(vtkSelectionNode* node);

/// One piece's flags of one selection node, from SelectedTriangles, for the parallel path to
/// gather onto the whole mesh by global point or cell id and select from there again: per
/// point if `onPoints` (MarksPoints: the points the node marks, so that on the whole mesh
/// SelectedTriangles joins welded points), else per cell (set when SelectedTriangles selects
/// the cell's triangles).
std::vector<char> SelectedPointsOrCells(vtkPolyData* piece, vtkSelectionNode* node, bool onPoints);
} // namespace vtkMaterialDeformDetail

#endif
