/**
 * @class   vtkPaintStiffness
 * @brief   paint a stiffness field on a triangle mesh: a brush stroke over a selection
 *
 * vtkPaintStiffness is the stiffness paint brush of Popa, Julius and Sheffer: it writes a
 * 1-component double array (ArrayName, point or cell data by Association) that
 * vtkMaterialDeform and vtkAnisotropicDeform read directly as shear or bending stiffness.
 *
 * Input port 0: vtkPolyData (polygons and strips are triangulated internally for the
 * distances; the output keeps the input's cells). Input port 1 (optional): a vtkSelection,
 * converted to cells as vtkMaterialDeform does (a point selection selects the faces whose
 * three points are all selected); with Association = points the painted points are the
 * points of the selected cells. Without a selection every cell (or point) is painted, so
 * chained filters layer strokes.
 *
 * The stroke's target is Value (Source = Constant), a value derived from the shape's girth
 * (Source = Girth: the local radius, the radius of the largest inscribed ball touching the
 * surface at each point, mapped linearly from the mesh's [min, max] girth to StiffnessRange,
 * so thick parts are stiff and thin ones bend, as the tentacle of the paper's Fig. 1), or a
 * scalar array (Source = Texture: the input array TextureArray, point or cell data, remapped
 * linearly from TextureRange to StiffnessRange, clamped, as the paper's cloth letters).
 * The target combines with the existing value by Mode (Set, Multiply, Min, Max) and blends
 * from the selection out to the Falloff distance, measured along the surface (fast
 * marching; accurate to < 1 % on flat grids and cylinders), with a smoothstep weight, in
 * linear or geometric (even ratio) steps (FalloffBlend). Falloff 0 is a hard edge. Values at
 * and beyond the falloff distance, and every value outside the stroke, are bit-identical to
 * the input's. A cell's distance is the one of its centroid. Cells that are vertices or lines
 * are painted only without a selection.
 *
 * Coincident points (MergePoints, MergeTolerance) are one vertex (welded with
 * vtkStaticPointLocator): the falloff crosses the seams of textured meshes.
 *
 * The existing array (if any) must have 1 component with values finite and > 0; if it is
 * missing, the stroke paints over DefaultValue. The output array is double, and is made the
 * active scalars. With OutputGirth on (Source = Girth), also the array "Girth" (local radius).
 *
 * Errors (no output): an empty or triangle-free mesh, Value <= 0, DefaultValue <= 0, an
 * Association other than points (0) or cells (1), a NaN parameter, a selection that selects no
 * cells, an existing array with several components or a value <= 0 or NaN (naming the cell or
 * point), a TextureArray missing or with more than one component or a NaN value, an
 * empty TextureRange, a StiffnessRange with a value <= 0. Long computations (distances, girth)
 * report progress and stop on abort with an empty output.
 *
 * Parallel (pvbatch/pvserver under MPI): every rank requests the whole input and rank 0 paints
 * and holds the output (surface distances need the whole mesh); the others are empty.
 *
 * @warning The girth is cached: it is recomputed only when the points, the cells, MergePoints
 * or MergeTolerance change. Its shrinking-ball search is O(#V log #V) on elongated shapes;
 * each nearest-point query visits at most 4096 tree nodes, so a near-sphere (every point about
 * equally far from the centre, where an exact query visits the whole tree) stays linear too
 * (the README gives timings).
 *
 * @sa vtkMaterialDeform vtkAnisotropicDeform vtkLearnStiffness
 */
#ifndef vtkPaintStiffness_h
#define vtkPaintStiffness_h

#include "vtkMaterialDeformFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <memory> // for std::unique_ptr

class vtkDataArray;

class VTKMATERIALDEFORMFILTERS_EXPORT vtkPaintStiffness : public vtkPolyDataAlgorithm
{
public:
  static vtkPaintStiffness* New();
  vtkTypeMacro(vtkPaintStiffness, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SourceType
  {
    CONSTANT = 0,
    GIRTH = 1,
    TEXTURE = 2
  };
  enum ModeType
  {
    SET = 0,
    MULTIPLY = 1,
    MIN = 2,
    MAX = 3
  };
  enum BlendType
  {
    LINEAR = 0,
    GEOMETRIC = 1
  };

  /**
   * Connect the selection to paint (input port 1, optional).
   */
  void SetSelectionConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

  ///@{
  /**
   * Name of the array painted (created if missing). Default "Stiffness".
   */
  vtkSetStringMacro(ArrayName);
  vtkGetStringMacro(ArrayName);
  ///@}

  ///@{
  /**
   * vtkDataObject::FIELD_ASSOCIATION_POINTS (0) or FIELD_ASSOCIATION_CELLS (1, default).
   * Other values are an error at execution (not clamped, so a mistake is reported).
   */
  vtkSetMacro(Association, int);
  vtkGetMacro(Association, int);
  ///@}

  ///@{
  /**
   * Where the stroke's target comes from: CONSTANT (Value, default), GIRTH, TEXTURE.
   */
  vtkSetClampMacro(Source, int, CONSTANT, TEXTURE);
  vtkGetMacro(Source, int);
  ///@}

  ///@{
  /**
   * The stiffness painted with Source = CONSTANT; must be > 0 (checked at execution).
   * Default 10.
   */
  vtkSetMacro(Value, double);
  vtkGetMacro(Value, double);
  ///@}

  ///@{
  /**
   * How the target combines with the existing value: SET (default), MULTIPLY, MIN, MAX.
   */
  vtkSetClampMacro(Mode, int, SET, MAX);
  vtkGetMacro(Mode, int);
  ///@}

  ///@{
  /**
   * Distance along the surface over which the stroke fades to the existing value (>= 0;
   * 0 = hard edge, default).
   */
  vtkSetClampMacro(Falloff, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Falloff, double);
  ///@}

  ///@{
  /**
   * Interpolation inside the falloff: LINEAR (default) or GEOMETRIC (even ratio steps).
   */
  vtkSetClampMacro(FalloffBlend, int, LINEAR, GEOMETRIC);
  vtkGetMacro(FalloffBlend, int);
  ///@}

  ///@{
  /**
   * The value under the stroke where the array did not exist yet (> 0). Default 1.
   */
  vtkSetMacro(DefaultValue, double);
  vtkGetMacro(DefaultValue, double);
  ///@}

  ///@{
  /**
   * Source = TEXTURE: texture values TextureRange[0] .. [1] map linearly to StiffnessRange
   * (clamped; a reversed range inverts the map). Default 0 1. The texture array is input
   * array 0 (SetInputArrayToProcess).
   */
  vtkSetVector2Macro(TextureRange, double);
  vtkGetVector2Macro(TextureRange, double);
  ///@}

  ///@{
  /**
   * Source = GIRTH or TEXTURE: the stiffness at the low and high end (both > 0; the low end
   * may be the larger one). Default 0.1 1.
   */
  vtkSetVector2Macro(StiffnessRange, double);
  vtkGetVector2Macro(StiffnessRange, double);
  ///@}

  ///@{
  /**
   * Source = GIRTH: also output the local radius as the array "Girth" (same association).
   * Default off.
   */
  vtkSetMacro(OutputGirth, bool);
  vtkGetMacro(OutputGirth, bool);
  vtkBooleanMacro(OutputGirth, bool);
  ///@}

  ///@{
  /**
   * Treat coincident input points, and those on open edges closer than MergeTolerance, as one vertex (default on), so
   * the seams of textured OBJ files (one point per vertex and texture coordinate), triangle soups and meshes split into
   * patches paint as one surface: the distances, the falloff and the girth cross the seams. With Association = points
   * every point of a group gets the same value (the existing array's values of a group are averaged, a warning names
   * the groups where they differed; a point selection selects a group if it selects any of its points). Triangles whose
   * corners merge are left out of the distances (a warning names them): their cells take the distance of their corners.
   * The output keeps the input's points and cells. Off: every point is its own vertex.
   */
  vtkSetMacro(MergePoints, bool);
  vtkGetMacro(MergePoints, bool);
  vtkBooleanMacro(MergePoints, bool);
  ///@}

  ///@{
  /**
   * The merge distance of MergePoints as a fraction of the input's bounding-box diagonal, like
   * vtkCleanPolyData's Tolerance (default 1e-6; 0 merges exactly coincident points only).
   */
  vtkSetClampMacro(MergeTolerance, double, 0.0, 1.0);
  vtkGetMacro(MergeTolerance, double);
  ///@}

  /**
   * How many times the girth was computed (cache misses), for tests.
   */
  int GetGirthComputations() const { return this->GirthComputations; }

protected:
  vtkPaintStiffness();
  ~vtkPaintStiffness() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* ArrayName = nullptr;
  int Association = 1;
  int Source = CONSTANT;
  double Value = 10.0;
  int Mode = SET;
  double Falloff = 0.0;
  int FalloffBlend = LINEAR;
  double DefaultValue = 1.0;
  double TextureRange[2] = { 0.0, 1.0 };
  double StiffnessRange[2] = { 0.1, 1.0 };
  bool OutputGirth = false;
  bool MergePoints = true;
  double MergeTolerance = 1e-6;
  int GirthComputations = 0;

  struct Internals;
  std::unique_ptr<Internals> Internal;

private:
  vtkPaintStiffness(const vtkPaintStiffness&) = delete;
  void operator=(const vtkPaintStiffness&) = delete;

  ///@{
  /**
   * The steps of RequestData, in order. Each reads what the earlier steps left in the Stroke
   * (one execution's data, vtkPaintStiffness.cxx) and adds its own result; false stops the
   * execution: an error (reported) or, with Stroke::aborted, an abort.
   * - CheckInput: a non-empty input and valid parameters.
   * - TriangulateAndWeld: the triangles (in range, on finite points), welded into vertices,
   *   the vertex positions and the number of painted elements.
   * - ReadSelection: the selected triangles, and the painted elements they select.
   * - ReadExistingValues: the values under the stroke (the array, or DefaultValue).
   * - ComputeTarget: the stroke's value per element, from Value, the girth (GirthTarget,
   *   UpdateGirth: the cached girth per vertex) or the texture (TextureTarget, ReadTextureArray:
   *   the validated TextureArray and its association).
   * - ComputeDistances: the distance from the selection along the surface (with a falloff).
   * - PaintValues: the painted values, each finite and > 0.
   * - WriteOutput: the input with the painted array (and "Girth").
   */
  struct Stroke;
  bool CheckInput(vtkPolyData* input);
  bool TriangulateAndWeld(Stroke& s);
  bool ReadSelection(Stroke& s);
  bool ReadExistingValues(Stroke& s);
  bool ComputeTarget(Stroke& s);
  bool GirthTarget(Stroke& s);
  bool UpdateGirth(Stroke& s);
  bool TextureTarget(Stroke& s);
  vtkDataArray* ReadTextureArray(vtkPolyData* input, int& association);
  bool ComputeDistances(Stroke& s);
  bool PaintValues(Stroke& s);
  void WriteOutput(const Stroke& s, vtkPolyData* output);
  ///@}
};

#endif
