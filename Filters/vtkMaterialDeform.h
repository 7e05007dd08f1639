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
 * read as DESIGN.md section 2 says. Unset arrays mean 1 (bending falls back to shear).
 *
 * Output: the input with deformed points (same topology, all arrays passed), plus cell
 * data "AnchorId" (int, -1 for free cells) and, with OutputWeights on, cell data
 * "BlendWeights" (one component per anchor).
 *
 * @warning Caching: both factorizations depend only on the input mesh (points, cells,
 * arrays: its MTime), the selection, the region of interest, the stiffness array choices,
 * AnchorIdArray and the pinned set. Changing only AnchorRotations, AnchorScales or AnchorTranslations reuses
 * them: an update is a blend plus one 3-column back-substitution. GetFactorizationCount()
 * makes this observable.
 *
 * @sa vtkDeformPointSet vtkWarpVector vtkExtractSelection
 */
#ifndef vtkMaterialDeform_h
#define vtkMaterialDeform_h

#include "vtkMaterialDeformFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

class vtkMultiProcessController;
class vtkSelection;
namespace vtkMaterialDeformParallel
{
class DeformState;
}

#include <memory> // for std::unique_ptr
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
   * before the systems are factored: add fields to the mdcore::DeformProblem that
   * `problem` points to (opaque here to keep Eigen out of the public header).
   * Returns false after a vtkErrorMacro.
   */
  virtual bool CompleteProblem(vtkPolyData* input, void* problem);

  /**
   * How many input arrays (SetInputArrayToProcess indices 0..n-1) the factorizations read:
   * 2 here (shear, bending). Their choices and contents are part of the cache key.
   */
  virtual int GetNumberOfStiffnessArrays() const { return 2; }

  /**
   * The frame (rows = axes) rotations are decomposed in for anisotropic bending; identity
   * here. Returns false after a vtkErrorMacro.
   */
  virtual bool ComputeAxes(vtkPolyData* input, double axes[9]);

  /**
   * Cache hit or miss: blend the anchors' transforms and back-substitute into output.
   */
  virtual bool Deform(vtkPolyData* input, vtkPolyData* output);

  std::vector<double> Rotations;    // 4 per anchor
  std::vector<double> Scales;       // 1 per anchor
  std::vector<double> Translations; // 3 per anchor
  std::vector<int> Pinned;
  char* AnchorIdArray = nullptr;
  bool OutputWeights = false;

  struct Internals;
  std::unique_ptr<Internals> Internal;
  vtkMultiProcessController* Controller = nullptr;
  std::unique_ptr<vtkMaterialDeformParallel::DeformState> Parallel; // MPI: the global mesh (rank 0)

private:
  vtkMaterialDeform(const vtkMaterialDeform&) = delete;
  void operator=(const vtkMaterialDeform&) = delete;
};

#endif
