/**
 * @class   vtkAnisotropicDeform
 * @brief   vtkMaterialDeform with per-axis bending stiffness
 *
 * The anchors' rotations are decomposed into rotations about three orthonormal axes (the
 * AxesFrame, global X, Y, Z by default), and step 1 computes one set of blending weights per
 * axis from its own bending field (docs/method.md, Anisotropic bending): a material can be stiff against
 * twisting about one axis and flexible against bending about another. Everything else
 * (anchors, shear, pins, caching, messages) is vtkMaterialDeform's.
 *
 * Input arrays (in addition to vtkMaterialDeform's 0 = shear, 1 = isotropic bending):
 * 2, 3, 4 = bending about the first, second, third axis, each read like the isotropic
 * bending (point scalar, cell scalar or 3-component cell "per face edge"); 5 = one
 * 3-component point or cell array with one component per axis, used for the axes whose own
 * array is not set. An axis with neither uses the isotropic bending field (or 1).
 *
 * With φx = φy = φz the result equals vtkMaterialDeform's.
 *
 * @warning The three weight systems share one symbolic analysis. The frame does not affect
 * the factorizations: changing AxesFrame is an update, not a re-preparation.
 *
 * @sa vtkMaterialDeform
 */
#ifndef vtkAnisotropicDeform_h
#define vtkAnisotropicDeform_h

#include "vtkMaterialDeform.h"
#include "vtkMaterialDeformFiltersModule.h" // for export macro

class VTKMATERIALDEFORMFILTERS_EXPORT vtkAnisotropicDeform : public vtkMaterialDeform
{
public:
  static vtkAnisotropicDeform* New();
  vtkTypeMacro(vtkAnisotropicDeform, vtkMaterialDeform);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The three orthonormal axes, row after row (a1x a1y a1z a2x ... a3z), the rotations are
   * decomposed in. Default identity (global X, Y, Z). Validated to be orthonormal (1e-6).
   */
  void SetAxesFrame(double a1x,
    double a1y,
    double a1z,
    double a2x,
    double a2y,
    double a2z,
    double a3x,
    double a3y,
    double a3z);
  vtkSetVectorMacro(AxesFrame, double, 9);
  vtkGetVectorMacro(AxesFrame, double, 9);
  ///@}

  ///@{
  /**
   * Use the principal axes of the rest mesh (area-weighted second moments of its surface,
   * largest first, signs fixed by the third moments) instead of AxesFrame, so that the result
   * does not depend on the orientation of the input. Default off.
   */
  vtkSetMacro(AxesFromPrincipalAxes, bool);
  vtkGetMacro(AxesFromPrincipalAxes, bool);
  vtkBooleanMacro(AxesFromPrincipalAxes, bool);
  ///@}

  /**
   * The frame used by the last execution (rows are the axes), for display and tests.
   */
  vtkGetVectorMacro(UsedAxesFrame, double, 9);

protected:
  vtkAnisotropicDeform();
  ~vtkAnisotropicDeform() override = default;

  int GetNumberOfStiffnessArrays() const override { return 6; }
  bool CompleteProblem(vtkPolyData* input,
    const vtkMaterialDeformDetail::Triangulation& triangles,
    mdcore::DeformProblem& problem) override;
  bool ComputeAxes(const mdcore::DeformProblem& problem, double axes[9]) override;

  double AxesFrame[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  bool AxesFromPrincipalAxes = false;
  double UsedAxesFrame[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };

private:
  vtkAnisotropicDeform(const vtkAnisotropicDeform&) = delete;
  void operator=(const vtkAnisotropicDeform&) = delete;
};

#endif
