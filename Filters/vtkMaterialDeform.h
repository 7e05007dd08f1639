/**
 * @class   vtkMaterialDeform
 * @brief   material-aware linear deformation of a triangle mesh driven by anchor patches
 *
 * vtkMaterialDeform implements the two-step linear method of Popa, Julius and Sheffer
 * ("Interactive and Linear Material Aware Deformations"):
 * 1. blending weights of the anchors' rotations and scales, from a bending-stiffness
 *    weighted Laplacian on the dual graph of the faces, blended in the log domain;
 * 2. vertex positions from a shear-stiffness weighted least-squares fit of the faces'
 *    deformation gradients to the blended transforms.
 *
 * Input port 0: vtkPolyData. Polygons and strips are triangulated internally (with a
 * warning); vertices and lines are carried along and not deformed. Input port 1
 * (optional): a vtkSelection of anchor cells. Each selection node is converted to cells
 * (a point selection selects the faces whose three points are all selected) and split
 * into edge-connected components; anchors are numbered by node order and, within a node,
 * by increasing smallest cell id. Without a selection, the integer cell array named by
 * AnchorIdArray gives the anchors (>= 0: anchor index, < 0: free). Input port 2
 * (optional): the region of interest, a vtkSelection converted to cells like the anchors
 * (the union of its nodes). Only its faces are solved; its boundary points (those also on
 * faces outside it) and everything outside keep their rest positions exactly, and the
 * factorizations' size is the region's.
 *
 * Stiffness: input array 0 is the shear stiffness (cell or point scalar), input array 1
 * the bending stiffness (cell scalar, cell 3-component "per face edge", or point scalar),
 * read by the stiffness rules of docs/method.md. Unset arrays mean 1 (bending falls back to shear).
 *
 * Output: the input with deformed points (same topology, all arrays passed), plus cell
 * data "AnchorId" (int, -1 for free cells) and, with OutputWeights on, cell data
 * "BlendWeights" (one component per anchor).
 *
 * @warning Caching: both factorizations are kept while the cache key is unchanged. The key
 * is what they depend on: the input's point coordinate array and its cell arrays (offsets
 * and connectivity), the chosen stiffness arrays and the anchor-id array, each by object and
 * MTime; the stiffness array choices; the selection and the region of interest (object and
 * MTime); AnchorIdArray; the pinned set (with the drag anchor); MergePoints, MergeTolerance
 * and FreeComponents. It leaves out the input data object's own MTime on purpose: ParaView
 * shallow-copies the input on every execution, which changes that MTime while its arrays
 * stay the same objects. Changing only AnchorRotations, AnchorScales, AnchorTranslations,
 * the active anchor's box or the drag target reuses them: an update is a blend plus one
 * 3-column back-substitution. GetFactorizationCount() makes this observable (see
 * docs/method.md, What a factorization depends on).
 *
 * @sa vtkDeformPointSet vtkWarpVector vtkExtractSelection
 */
#ifndef vtkMaterialDeform_h
#define vtkMaterialDeform_h

#include "vtkMaterialDeformFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"
#include "vtkSmartPointer.h" // for vtkSmartPointer

class vtkDoubleArray;
class vtkMultiProcessController;
class vtkSelection;
namespace mdparallel
{
class DeformState;
}
namespace mdcore
{
struct DeformProblem;
struct DragOptions;
}
namespace vtkMaterialDeformDetail
{
struct Triangulation;
}

#include <memory> // for std::unique_ptr
#include <string> // for std::string
#include <vector> // for std::vector

class VTKMATERIALDEFORMFILTERS_EXPORT vtkMaterialDeform : public vtkPolyDataAlgorithm
{
public:
  static vtkMaterialDeform* New();
  vtkTypeMacro(vtkMaterialDeform, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Connect the anchor selection (input port 1).
   */
  void SetSelectionConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

  /**
   * Connect the region of interest (input port 2); nullptr for the whole mesh.
   */
  void SetRegionOfInterestConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(2, output); }

  ///@{
  /**
   * Per-anchor rotation: axis (x, y, z) and angle in degrees (not wrapped: 720 is two
   * turns). Anchors without an entry are not rotated. A zero axis is only valid with a
   * zero angle.
   */
  void SetNumberOfAnchorRotations(int n);
  void SetAnchorRotation(int anchor, double x, double y, double z, double angleDegrees);
  void RemoveAllAnchorRotations();
  int GetNumberOfAnchorRotations() const { return static_cast<int>(this->Rotations.size() / 4); }
  ///@}

  ///@{
  /**
   * Per-anchor uniform scale (> 0). Anchors without an entry have scale 1.
   */
  void SetNumberOfAnchorScales(int n);
  void SetAnchorScale(int anchor, double scale);
  void RemoveAllAnchorScales();
  int GetNumberOfAnchorScales() const { return static_cast<int>(this->Scales.size()); }
  ///@}

  ///@{
  /**
   * Per-anchor translation, applied when the anchor is pinned: its points go to
   * c + t + T (x - c), c the mean of the anchor's rest points.
   */
  void SetNumberOfAnchorTranslations(int n);
  void SetAnchorTranslation(int anchor, double x, double y, double z);
  void RemoveAllAnchorTranslations();
  int GetNumberOfAnchorTranslations() const { return static_cast<int>(this->Translations.size() / 3); }
  ///@}

  ///@{
  /**
   * Anchors whose points are fixed (at c + t + T (x - c)). Unpinned anchors constrain
   * only the transform of their faces.
   */
  void AddPinnedAnchor(int anchor);
  void RemoveAllPinnedAnchors();
  int GetNumberOfPinnedAnchors() const { return static_cast<int>(this->Pinned.size()); }
  ///@}

  ///@{
  /**
   * Integer cell array giving anchors when no selection is connected (>= 0: anchor index,
   * < 0: free). Default "AnchorId".
   */
  vtkSetStringMacro(AnchorIdArray);
  vtkGetStringMacro(AnchorIdArray);
  ///@}

  ///@{
  /**
   * Also output cell data "BlendWeights" (k components). Default off.
   */
  vtkSetMacro(OutputWeights, bool);
  vtkGetMacro(OutputWeights, bool);
  vtkBooleanMacro(OutputWeights, bool);
  ///@}

  ///@{
  /**
   * Treat coincident input points, and those on open edges closer than MergeTolerance, as one vertex (default on): the
   * seams of textured OBJ files, triangle soups and patch-split meshes then deform as one surface. The output keeps the
   * input's points, cells and arrays; the points of one vertex get the same position (that of the vertex's
   * lowest-numbered point, deformed). Point stiffness arrays take the mean over each vertex's points. Off: every point
   * is its own vertex.
   */
  vtkSetMacro(MergePoints, bool);
  vtkGetMacro(MergePoints, bool);
  vtkBooleanMacro(MergePoints, bool);
  ///@}

  ///@{
  /**
   * The merge distance as a fraction of the input's bounding-box diagonal, like
   * vtkCleanPolyData's Tolerance (default 1e-6; 0 merges exactly coincident points only).
   */
  vtkSetClampMacro(MergeTolerance, double, 0.0, 1.0);
  vtkGetMacro(MergeTolerance, double);
  ///@}

  ///@{
  /**
   * The output points' precision, vtkAlgorithm::DesiredOutputPrecision: SINGLE_PRECISION,
   * DOUBLE_PRECISION (default: the solve runs in double, and readers of OBJ and STL files
   * give float points, whose rounding (1e-8 of the size) would hide the solve's accuracy) or
   * DEFAULT_PRECISION (the input's type).
   */
  vtkSetClampMacro(OutputPointsPrecision, int, vtkAlgorithm::SINGLE_PRECISION, vtkAlgorithm::DEFAULT_PRECISION);
  vtkGetMacro(OutputPointsPrecision, int);
  ///@}

  enum FreeComponentsMode
  {
    FREE_FOLLOW = 0,
    FREE_KEEP_AT_REST = 1
  };
  ///@{
  /**
   * What a connected component (of the merged mesh) without an anchor does. FREE_FOLLOW
   * (default): it moves rigidly with the anchored surface nearest to it at rest. Its point
   * x closest to that surface, and the closest surface point q on face f, fix the rule: every
   * point p goes to q' + s R (p - q), q' the deformed q and s R the similarity (polar
   * rotation and volume scale) of f's deformation. Components whose faces are not all in
   * the region of interest, and any component when no face of positive area is anchored,
   * keep their rest positions. FREE_KEEP_AT_REST: every such component keeps its rest
   * positions (the solve leaves it alone).
   */
  vtkSetClampMacro(FreeComponents, int, FREE_FOLLOW, FREE_KEEP_AT_REST);
  vtkGetMacro(FreeComponents, int);
  void SetFreeComponentsToFollow() { this->SetFreeComponents(FREE_FOLLOW); }
  void SetFreeComponentsToKeepAtRest() { this->SetFreeComponents(FREE_KEEP_AT_REST); }
  ///@}

  ///@{
  /**
   * Editing one anchor with the mouse (ParaView's InteractiveBox widget). With ActiveAnchor
   * >= 0 (default -1: off), that anchor's transform comes from the box instead of the
   * AnchorRotations/AnchorScales/AnchorTranslations tables:
   * - ActiveAnchorRotation: the box's orientation, Euler angles in degrees applied as in
   *   vtkTransform RotateZ, RotateX, RotateY (R = Rz Rx Ry, ParaView's box convention);
   * - ActiveAnchorScale: the box's scale; the anchor's uniform scale is its geometric mean
   *   (sx sy sz)^(1/3) (anchors scale uniformly);
   * - ActiveAnchorPosition: the box's translation, used as the anchor's translation when it
   *   is pinned.
   * An update, not a re-preparation. GetEffectiveAnchorRotations/Scales report the table
   * actually used. An ActiveAnchor beyond the anchors is an error.
   */
  vtkSetMacro(ActiveAnchor, int);
  vtkGetMacro(ActiveAnchor, int);
  vtkSetVector3Macro(ActiveAnchorRotation, double);
  vtkGetVector3Macro(ActiveAnchorRotation, double);
  vtkSetVector3Macro(ActiveAnchorScale, double);
  vtkGetVector3Macro(ActiveAnchorScale, double);
  vtkSetVector3Macro(ActiveAnchorPosition, double);
  vtkGetVector3Macro(ActiveAnchorPosition, double);
  ///@}

  ///@{
  /**
   * Drag-and-drop (docs/method.md, Drag). DragAnchor (default -1: off) is moved so that its
   * centroid reaches TargetPosition, and its rotation (its AnchorRotations entry is ignored)
   * is the one that minimizes the Functional of the deformed mesh. The drag anchor is pinned
   * automatically (so changing DragAnchor re-prepares; moving the target is an update: each
   * evaluation of the search is a blend plus back-substitution).
   * - RotationAxisMode: Auto (the normal of the plane through the first pinned anchor's
   *   centroid (held position; without another pinned anchor, the mean of the points), the drag
   *   anchor's centroid and the target; a warning and RotationAxis when they are collinear),
   *   Fixed (RotationAxis), Free (the full rotation, searched from the Auto result; never
   *   worse than Auto).
   * - Functional: weights (>= 0, not all 0) of Area, Volume, Shape, Angle.
   * - AngleSolver: BruteForce (BruteForceSamples over AngleRange, both ends), BinarySearch or
   *   Parabolic (default; both first bracket on CoarseSamples samples over AngleRange).
   * - AngleRange: radians, default [-pi, pi].
   * Output field data "DragAngle" (radians, about "DragAxis") and "DragEvaluations".
   */
  vtkSetMacro(DragAnchor, int);
  vtkGetMacro(DragAnchor, int);
  vtkSetVector3Macro(TargetPosition, double);
  vtkGetVector3Macro(TargetPosition, double);
  enum RotationAxisModes
  {
    AXIS_AUTO = 0,
    AXIS_FIXED = 1,
    AXIS_FREE = 2
  };
  vtkSetClampMacro(RotationAxisMode, int, AXIS_AUTO, AXIS_FREE);
  vtkGetMacro(RotationAxisMode, int);
  vtkSetVector3Macro(RotationAxis, double);
  vtkGetVector3Macro(RotationAxis, double);
  vtkSetVector4Macro(Functional, double);
  vtkGetVector4Macro(Functional, double);
  enum AngleSolvers
  {
    SOLVER_BRUTE_FORCE = 0,
    SOLVER_BINARY_SEARCH = 1,
    SOLVER_PARABOLIC = 2
  };
  vtkSetClampMacro(AngleSolver, int, SOLVER_BRUTE_FORCE, SOLVER_PARABOLIC);
  vtkGetMacro(AngleSolver, int);
  vtkSetMacro(BruteForceSamples, int);
  vtkGetMacro(BruteForceSamples, int);
  vtkSetVector2Macro(AngleRange, double);
  vtkGetVector2Macro(AngleRange, double);
  vtkSetMacro(CoarseSamples, int);
  vtkGetMacro(CoarseSamples, int);
  ///@}

  /**
   * The drag anchor's rest centroid in the last execution (where the TargetPosition handle
   * should start), or 0 0 0.
   */
  vtkGetVector3Macro(DragAnchorCentroid, double);

  /**
   * The rest centroids of all anchors found by the last execution: 3 components (x, y, z),
   * one tuple per anchor, in anchor order; empty when the anchors could not be found. The GUI
   * places the drag handle at entry DragAnchor when the drag anchor changes (the plugin's
   * pqMaterialDeformBehavior), before the next execution. Entry d equals DragAnchorCentroid
   * when DragAnchor = d.
   */
  vtkDoubleArray* GetAnchorCentroids();

  /**
   * The transforms used by the last execution, per anchor: axis x y z and angle in degrees
   * (4 values), uniform scale (1 value). They are the tables' entries with the active
   * anchor's replaced by the box's (and, for a drag, the solved rotation).
   */
  const std::vector<double>& GetEffectiveAnchorRotations() const { return this->EffectiveRotations; }
  const std::vector<double>& GetEffectiveAnchorScales() const { return this->EffectiveScales; }
  /// Element access for wrapping (ParaView information properties).
  int GetNumberOfEffectiveAnchorRotations() const { return static_cast<int>(this->EffectiveRotations.size()); }
  double GetEffectiveAnchorRotation(int i) const { return this->EffectiveRotations[i]; }
  int GetNumberOfEffectiveAnchorScales() const { return static_cast<int>(this->EffectiveScales.size()); }
  double GetEffectiveAnchorScale(int i) const { return this->EffectiveScales[i]; }

  /**
   * Number of times the two systems were factored (cache misses), for tests.
   */
  int GetFactorizationCount() const;

  /**
   * Number of anchors found in the last execution.
   */
  int GetNumberOfAnchors() const;

  ///@{
  /**
   * How a parallel run (more than one process) solves: PARALLEL_GATHER (default) factors and
   * solves the whole mesh on rank 0; PARALLEL_DISTRIBUTED spreads the factors and the solves
   * over every rank with MUMPS (Filters/Core/DistributedSolver.h; the mesh and the right-hand
   * sides stay on rank 0). Same results to rounding. A build without MUMPS warns once and
   * gathers. Part of the cache key: changing it refactors. Ignored on one process.
   */
  enum ParallelSolvers
  {
    PARALLEL_GATHER = 0,
    PARALLEL_DISTRIBUTED = 1
  };
  vtkSetClampMacro(ParallelSolver, int, PARALLEL_GATHER, PARALLEL_DISTRIBUTED);
  vtkGetMacro(ParallelSolver, int);
  ///@}

  /**
   * The last execution's solve: PARALLEL_DISTRIBUTED if it used MUMPS over the ranks, else
   * PARALLEL_GATHER (one process, Gather, or a build without MUMPS); for tests.
   */
  vtkGetMacro(ParallelSolverInUse, int);

  ///@{
  /**
   * The controller of a parallel run (pvbatch or pvserver under MPI); default: the global
   * controller. With more than one process the solve is global: rank 0 gathers every rank's
   * piece, prepares and solves the whole mesh, and each rank's output is its own piece with
   * its deformed points (see vtkMaterialDeformParallel.h and the README).
   */
  void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkMaterialDeform();
  ~vtkMaterialDeform() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /**
   * Cache miss: triangulate, read anchors and stiffness, compute the blend weights and
   * factor the position system. Returns false after a vtkErrorMacro (or on abort).
   */
  virtual bool Prepare(vtkPolyData* input, vtkSelection* selection, vtkInformationVector** inputVector);

  /**
   * Hook for subclasses, called by Prepare once anchors, shear and bending are read and
   * before the systems are factored: add fields to `problem` (the core's problem, built
   * from `triangles`, the input's triangulation and welding). Returns false after a
   * vtkErrorMacro.
   */
  virtual bool CompleteProblem(vtkPolyData* input,
    const vtkMaterialDeformDetail::Triangulation& triangles,
    mdcore::DeformProblem& problem);

  /**
   * How many input arrays (SetInputArrayToProcess indices 0..n-1) the factorizations read:
   * 2 here (shear, bending). Their choices and contents are part of the cache key.
   */
  virtual int GetNumberOfStiffnessArrays() const { return 2; }

  /**
   * The frame (rows = axes) rotations are decomposed in for anisotropic bending; identity
   * here. Returns false after a vtkErrorMacro.
   */
  virtual bool ComputeAxes(const mdcore::DeformProblem& problem, double axes[9]);

  /**
   * Cache hit or miss: blend the anchors' transforms and back-substitute into output.
   */
  virtual bool Deform(vtkPolyData* input, vtkPolyData* output);

  /**
   * Reports a warning; an execution prints at most four, then one line saying more were
   * not shown.
   */
  void Warn(const std::string& text);

  std::vector<double> Rotations;    // 4 per anchor
  std::vector<double> Scales;       // 1 per anchor
  std::vector<double> Translations; // 3 per anchor
  std::vector<int> Pinned;
  char* AnchorIdArray = nullptr;
  bool OutputWeights = false;
  bool MergePoints = true;
  double MergeTolerance = 1e-6;
  int FreeComponents = FREE_FOLLOW;
  int OutputPointsPrecision = vtkAlgorithm::DOUBLE_PRECISION;
  int ActiveAnchor = -1;
  double ActiveAnchorRotation[3] = { 0, 0, 0 };
  double ActiveAnchorScale[3] = { 1, 1, 1 };
  double ActiveAnchorPosition[3] = { 0, 0, 0 };
  int DragAnchor = -1;
  double TargetPosition[3] = { 0, 0, 0 };
  int RotationAxisMode = AXIS_AUTO;
  double RotationAxis[3] = { 0, 0, 1 };
  double Functional[4] = { 1, 0, 0, 0 };
  int AngleSolver = SOLVER_PARABOLIC;
  int BruteForceSamples = 360;
  double AngleRange[2] = { -3.141592653589793, 3.141592653589793 };
  int CoarseSamples = 13;
  double DragAnchorCentroid[3] = { 0, 0, 0 };
  int WarningsThisExecution = 0;
  vtkSmartPointer<vtkDoubleArray> AnchorCentroids; // 3 per anchor, of the last execution
  std::vector<double> EffectiveRotations;          // 4 per anchor, of the last execution
  std::vector<double> EffectiveScales;             // 1 per anchor

  vtkMultiProcessController* Controller = nullptr;
  int ParallelSolver = PARALLEL_GATHER;
  int ParallelSolverInUse = PARALLEL_GATHER;
  bool WarnedNoDistributed = false;

private:
  /// ParallelSolver is Distributed and this build and controller can do it; warns once if not.
  bool UseDistributedSolver();

  // Prepare's steps, in order; each returns false after a vtkErrorMacro.
  bool TriangulateInput(vtkPolyData* input);
  void InitializeProblem(vtkPolyData* input, mdcore::DeformProblem& problem);
  bool ReadAnchors(vtkPolyData* input, vtkSelection* selection, mdcore::DeformProblem& problem);
  bool AnchorsFromSelection(vtkPolyData* input, vtkSelection* selection, mdcore::DeformProblem& problem);
  bool AnchorsFromArray(vtkPolyData* input, mdcore::DeformProblem& problem);
  bool ReadRegion(vtkPolyData* input, vtkSelection* region, mdcore::DeformProblem& problem);
  void FollowFreeComponents(mdcore::DeformProblem& problem);
  bool ReadPins(mdcore::DeformProblem& problem);
  bool ReadStiffness(vtkPolyData* input, mdcore::DeformProblem& problem);
  bool Factor(mdcore::DeformProblem problem);

  // Deform's steps, in order, on one execution's state.
  struct Execution;
  void PublishAnchorCentroids();
  bool ResolveTransforms(Execution& run);
  bool MakeDragOptions(mdcore::DragOptions& options);
  bool SolveDrag(Execution& run);
  bool SolvePositions(Execution& run);
  bool CheckPositions(Execution& run);
  void WriteOutput(vtkPolyData* input, const Execution& run, vtkPolyData* output);
  vtkSmartPointer<vtkDoubleArray> BlendWeightsArray(vtkIdType numCells);

  struct Internals;
  std::unique_ptr<Internals> Internal;
  std::unique_ptr<mdparallel::DeformState> Parallel; // MPI: the global mesh (rank 0)

  vtkMaterialDeform(const vtkMaterialDeform&) = delete;
  void operator=(const vtkMaterialDeform&) = delete;
};

#endif
