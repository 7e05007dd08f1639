#include "vtkAnisotropicDeform.h"

#include "vtkDataArray.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

#include "vtkMaterialDeformAdapter.h"

#include "PrincipalAxes.h"

#include <algorithm>
#include <cmath>
#include <iterator>

vtkStandardNewMacro(vtkAnisotropicDeform);

using namespace vtkMaterialDeformDetail;

namespace
{
constexpr int AxisArrayIndex[3] = { 2, 3, 4 };
constexpr int XYZArrayIndex = 5;
} // namespace

vtkAnisotropicDeform::vtkAnisotropicDeform()
{
  for (int index : { 2, 3, 4, 5 })
  {
    this->SetInputArrayToProcess(index, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "None");
  }
}

void vtkAnisotropicDeform::SetAxesFrame(double a1x,
  double a1y,
  double a1z,
  double a2x,
  double a2y,
  double a2z,
  double a3x,
  double a3y,
  double a3z)
{
  const double frame[9] = { a1x, a1y, a1z, a2x, a2y, a2z, a3x, a3y, a3z };
  this->SetAxesFrame(frame);
}

bool vtkAnisotropicDeform::CompleteProblem(vtkPolyData* input, const Triangulation& T, mdcore::DeformProblem& problem)
{
  std::string error;
  vtkDataArray* xyz = nullptr;
  int xyzAssociation = 0;
  if (!GetStiffnessArray(
        this, input, XYZArrayIndex, StiffnessKind::PerAxis, "BendingStiffnessXYZ", xyz, xyzAssociation, error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  const char* names[3] = { "BendingStiffnessX", "BendingStiffnessY", "BendingStiffnessZ" };
  problem.axisBending.assign(3, Eigen::VectorXd());
  for (int axis = 0; axis < 3; ++axis)
  {
    vtkDataArray* array = nullptr;
    int association = 0;
    if (!GetStiffnessArray(
          this, input, AxisArrayIndex[axis], StiffnessKind::Bending, names[axis], array, association, error))
    {
      vtkErrorMacro(<< error);
      return false;
    }
    Eigen::VectorXd& phi = problem.axisBending[axis];
    if (array)
    {
      if (!BendingFromArray(array, association, -1, T, problem, phi, error))
      {
        vtkErrorMacro(<< error);
        return false;
      }
    }
    else if (xyz)
    {
      if (!BendingFromArray(xyz, xyzAssociation, axis, T, problem, phi, error))
      {
        vtkErrorMacro(<< error);
        return false;
      }
    }
    else
    {
      phi = problem.bending; // the isotropic field (or its fallback to shear or 1)
    }
  }
  return true;
}

bool vtkAnisotropicDeform::ComputeAxes(const mdcore::DeformProblem& problem, double axes[9])
{
  Eigen::Matrix3d frame;
  if (this->AxesFromPrincipalAxes)
  {
    std::string warning;
    frame = mdcore::principal_axes(problem.rest, problem.faces, &warning);
    if (!warning.empty())
    {
      this->Warn("AxesFromPrincipalAxes: " + warning + "; the result may depend on the input's orientation.");
    }
  }
  else
  {
    frame = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(this->AxesFrame);
    const double error = (frame * frame.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!frame.allFinite() || !(error <= 1e-6))
    {
      vtkErrorMacro(<< mdcore::cat("AxesFrame is not orthonormal (max |F F^T - I| = ",
                      error,
                      "): give three orthogonal unit axes, row after row."));
      return false;
    }
  }
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rows(axes);
  rows = frame;
  std::copy(axes, axes + 9, this->UsedAxesFrame);
  return true;
}

void vtkAnisotropicDeform::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "AxesFrame:";
  for (double v : this->AxesFrame)
  {
    os << " " << v;
  }
  os << "\n" << indent << "AxesFromPrincipalAxes: " << this->AxesFromPrincipalAxes << "\n";
  os << indent << "UsedAxesFrame:";
  for (double v : this->UsedAxesFrame)
  {
    os << " " << v;
  }
  os << "\n";
}
