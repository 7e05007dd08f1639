/**
 * @class   vtkLearnStiffness
 * @brief   learn bending and shear stiffness of a triangle mesh from example poses
 *
 * vtkLearnStiffness implements the learning step of Popa, Julius and Sheffer ("Interactive
 * and Linear Material Aware Deformations"; docs/method.md, Learning stiffness from poses). For every face i and pose s
 * it takes the Sumner-Popovic deformation gradient T_si = Ṽ_si V_i⁻¹ and its polar
 * decomposition T_si = S_si Q_si; the raw bending of a dual edge (i, j) is
 * max_s ||Q_si − Q_sj||²_F, the raw shear of a face max_s ||S_si − I||²_F. Raw values above
 * their (100 − Percentile)-th percentile are clamped to it and everything is scaled to
 * [Epsilon, 1] (1 − (1 − ε) raw / max; raw values <= 1e-12 count as 0, so a rigid or
 * uniformly scaled pose learns bending exactly 1).
 *
 * Input port 0: the reference mesh (vtkPolyData of triangles; vertices and lines are passed
 * through and get stiffness 1; polygons and strips are an error). Input port 1 (repeatable):
 * the poses, with the reference's point count and triangles. Either several connections
 * (each one pose, at the time the pipeline asks for) or exactly one connection whose source
 * has time steps: then the filter visits every time step itself (one pose per step, in
 * order), like vtkTemporalStatistics, and its own output has no time.
 *
 * Output port 0: the reference mesh with cell data "ShearStiffness" (1 component),
 * "BendingStiffness" (3 components, one per face edge: component c of a face is its edge
 * (v_c, v_(c+1) mod 3); the mean of the two faces' values of a shared edge is the dual edge's
 * value, exactly, as vtkMaterialDeform reads it; boundary slots hold 1) and point data
 * "BendingStiffness" (mean of the incident dual edges). With Anisotropic on, also cell data
 * "BendingStiffnessX", "...Y", "...Z" (3 components each): the raw bending split over the
 * global axes by the rotation vector of Q_si Q_sjᵀ (its squared unit-axis components), on the
 * isotropic field's scale. Output port 1: the mesh edges as line cells with cell data
 * "BendingStiffness" (and X/Y/Z with Anisotropic), 1 on boundary edges, for display.
 *
 * Coincident points (MergePoints, MergeTolerance) are one vertex: the reference's points are
 * welded with vtkStaticPointLocator, and every pose is read through the reference's groups.
 *
 * Errors (no output, never partial arrays): an empty or non-triangle reference, a degenerate
 * reference face, no pose, a pose with another point count, other triangles or a non-finite
 * point, a time step that does not load; each message names the pose ("pose 2", or "time 0.5
 * (step 3 of 9)") and the first offending point or cell.
 *
 * Parallel (pvbatch/pvserver under MPI, more than one process in the Controller): every rank
 * keeps its own piece of the reference and of the poses (they must be split the same way, e.g.
 * one reader of .pvtp pieces per input); rank 0 gathers them (points merged by global id), learns
 * on the whole mesh, and sends each rank the fields of its own cells and points: each rank's
 * output port 0 is its reference piece with the learned arrays, port 1 the edges of its own
 * triangles (an edge on two ranks' pieces is on both). See vtkMaterialDeformParallel.h.
 *
 * @warning The reference and the poses must come from different pipeline outputs in temporal
 * mode (one output cannot hold two times at once). Changing Percentile, Epsilon, Anisotropic,
 * MergePoints or MergeTolerance re-learns from all poses (linear in poses and faces; the README
 * and bench_learn give timings).
 *
 * @sa vtkMaterialDeform vtkTemporalStatistics
 */
#ifndef vtkLearnStiffness_h
#define vtkLearnStiffness_h

#include "vtkMaterialDeformFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <memory> // for std::unique_ptr
#include <string> // for std::string

class vtkDoubleArray;
class vtkMultiProcessController;

class VTKMATERIALDEFORMFILTERS_EXPORT vtkLearnStiffness : public vtkPolyDataAlgorithm
{
public:
  static vtkLearnStiffness* New();
  vtkTypeMacro(vtkLearnStiffness, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Poses on input port 1 (repeatable). RemoveAllPoses only clears port 1 (the proxy's
   * clean_command; RemoveAllInputs would also cut the reference).
   */
  void AddPoseConnection(vtkAlgorithmOutput* output) { this->AddInputConnection(1, output); }
  void SetPoseConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void RemoveAllPoses() { this->RemoveAllInputConnections(1); }
  ///@}

  ///@{
  /**
   * Outlier clamp p in [0, 100]: raw values above their (100 − p)-th percentile (numpy's
   * linear interpolation) are clamped to it. Default 1 (the paper's 1 %).
   */
  vtkSetMacro(Percentile, double);
  vtkGetMacro(Percentile, double);
  ///@}

  ///@{
  /**
   * The smallest stiffness ε in (0, 1]: values are scaled to [ε, 1]. Default 0.01.
   */
  vtkSetMacro(Epsilon, double);
  vtkGetMacro(Epsilon, double);
  ///@}

  ///@{
  /**
   * Also learn per-axis bending fields BendingStiffnessX/Y/Z. Default off.
   */
  vtkSetMacro(Anisotropic, bool);
  vtkGetMacro(Anisotropic, bool);
  vtkBooleanMacro(Anisotropic, bool);
  ///@}

  ///@{
  /**
   * Treat coincident reference points, and those on open edges closer than MergeTolerance, as one vertex (default on),
   * so the seams of textured OBJ files (ParaView's OBJ reader makes one point per vertex and texture coordinate),
   * triangle soups and meshes split into patches learn as one surface: the dual edges cross the seams. The groups are
   * found on the reference and applied to every pose (a group's vertex is at its lowest-numbered point, in the
   * reference and in each pose; a pose that moves a group's points apart is still learned from the reference's groups).
   * Triangles whose corners merge are left out of the learning (a warning names them) and get stiffness
   * 1. The outputs keep the reference's points and cells: every point of a group gets the
   * group's point value; the Edges output has every welded edge once (between the groups'
   * first points). Off: every point is its own vertex.
   */
  vtkSetMacro(MergePoints, bool);
  vtkGetMacro(MergePoints, bool);
  vtkBooleanMacro(MergePoints, bool);
  ///@}

  ///@{
  /**
   * The merge distance of MergePoints as a fraction of the reference's bounding-box diagonal,
   * like vtkCleanPolyData's Tolerance (default 1e-6; 0 merges exactly coincident points only).
   */
  vtkSetClampMacro(MergeTolerance, double, 0.0, 1.0);
  vtkGetMacro(MergeTolerance, double);
  ///@}

  /**
   * Number of poses the last successful execution learned from (0 after an error).
   */
  int GetNumberOfPosesLearned() const { return this->NumberOfPosesLearned; }

  ///@{
  /**
   * The controller of a parallel run; default: the global controller.
   */
  void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkLearnStiffness();
  ~vtkLearnStiffness() override;

  /**
   * Watches the temporal sequence: if a requested time step never arrives (its source failed,
   * so RequestData is not called), reports it and stops the executive's continuation loop,
   * which would otherwise spin forever.
   */
  vtkTypeBool ProcessRequest(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Percentile = 1.0;
  double Epsilon = 0.01;
  bool Anisotropic = false;
  bool MergePoints = true;
  double MergeTolerance = 1e-6;
  int NumberOfPosesLearned = 0;
  int CurrentTimeIndex = 0;   // temporal mode: the step this pass reads
  bool InSequence = false;    // temporal mode: CONTINUE_EXECUTING was returned
  bool PassRequested = false; // RequestUpdateExtent ran, RequestData not yet
  double RequestedTime = 0.0; // the time step of that request

  vtkMultiProcessController* Controller = nullptr;

  struct Internals;
  std::unique_ptr<Internals> Internal;

private:
  vtkLearnStiffness(const vtkLearnStiffness&) = delete;
  void operator=(const vtkLearnStiffness&) = delete;

  ///@{
  /**
   * The steps of RequestData. A Pass (vtkLearnStiffness.cxx) holds one call's request, inputs
   * and outputs and what the steps found; a step returning false has ended the sequence with
   * no output: an error (reported) or, with Pass::aborted, an abort.
   * - RequestDataParallel: MPI: gathers the pieces, runs RequestData serially on rank 0 and
   *   scatters the fields.
   * - VisitStepsOnly: a rank > 0 of a piece request visits the time steps, outputs nothing.
   * - ReadReference: the reference's triangles and points (then WeldReference: the point
   *   groups and the learner's triangles; BeginLearner: the learner started on them).
   * - ReadPoses: this pass's poses (one time step, or every connection), each checked against
   *   the reference and added to the learner (ReadPose).
   * - ContinueSequence: asks the executive for the next time step, if there is one.
   * - FinishLearning: the learned fields, the sequence ended.
   * - WriteOutput: port 0, the reference with the learned arrays; returns its point array.
   * - WriteEdges: port 1, the mesh edges with their bending and that point array.
   * - EndSequence, Fail: end the temporal sequence (Fail: report an error, clear the outputs).
   */
  struct Pass;
  int RequestDataParallel(vtkInformation*, vtkInformationVector**, vtkInformationVector*);
  int VisitStepsOnly(Pass& pass);
  bool ReadReference(Pass& pass);
  bool WeldReference(Pass& pass);
  bool BeginLearner(Pass& pass);
  bool ReadPoses(Pass& pass);
  bool ReadPose(Pass& pass, int index, int count);
  bool ContinueSequence(Pass& pass);
  bool FinishLearning(Pass& pass);
  vtkDoubleArray* WriteOutput(Pass& pass);
  void WriteEdges(Pass& pass, vtkDoubleArray* pointBending);
  void EndSequence(Pass& pass, bool ok);
  bool Fail(Pass& pass, const std::string& message);
  ///@}
};

#endif
