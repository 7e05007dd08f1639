// vtkMaterialDeform::Deform and its steps: the anchors' transforms, the drag search or the
// solve on the prepared factorizations, and the output.
#include "vtkMaterialDeform.h"

#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIntArray.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include "vtkMaterialDeformInternals.h"

#include "Transforms.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace vtkMaterialDeformDetail;

bool vtkMaterialDeform::Deform(vtkPolyData* input, vtkPolyData* output)
{
  Execution run;
  this->PublishAnchorCentroids();
  double axes[9];
  if (!this->ResolveTransforms(run) || !this->ComputeAxes(this->Internal->deformer.problem(), axes))
  {
    return false;
  }
  run.frame = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(axes);
  if (!(this->DragAnchor >= 0 ? this->SolveDrag(run) : this->SolvePositions(run)) || !this->CheckPositions(run))
  {
    return false;
  }
  this->UpdateProgress(0.95);
  this->WriteOutput(input, run, output);
  this->UpdateProgress(1.0);
  return true;
}

void vtkMaterialDeform::PublishAnchorCentroids()
{
  const std::vector<Eigen::Vector3d>& centroids = this->Internal->deformer.anchorCentroids();
  this->AnchorCentroids->SetNumberOfTuples(static_cast<vtkIdType>(centroids.size()));
  for (std::size_t a = 0; a < centroids.size(); ++a)
  {
    this->AnchorCentroids->SetTypedTuple(static_cast<vtkIdType>(a), centroids[a].data());
  }
}

bool vtkMaterialDeform::ResolveTransforms(Execution& run)
{
  const int k = this->Internal->numAnchors;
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
  std::vector<mdcore::AnchorTransform>& transforms = run.transforms;
  transforms.assign(k, mdcore::AnchorTransform());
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
    vtkErrorMacro(
      << mdcore::cat(
           "ActiveAnchor ", this->ActiveAnchor, " does not exist (there are ", k, " anchors, 0 to ", k - 1, ")."));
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
      vtkErrorMacro(<< mdcore::cat("ActiveAnchorRotation must be finite and ActiveAnchorScale > 0 (rotation ",
                      e[0],
                      " ",
                      e[1],
                      " ",
                      e[2],
                      ", scale ",
                      sc[0],
                      " ",
                      sc[1],
                      " ",
                      sc[2],
                      ")."));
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
  return true;
}

bool vtkMaterialDeform::MakeDragOptions(mdcore::DragOptions& o)
{
  for (int c = 0; c < 4; ++c)
  {
    if (!(this->Functional[c] >= 0.0) || !std::isfinite(this->Functional[c]))
    {
      vtkErrorMacro(<< mdcore::cat("Functional: the weight of ",
                      mdcore::drag_term_name(c),
                      " is ",
                      this->Functional[c],
                      "; weights must be finite and >= 0."));
      return false;
    }
  }
  o.dragAnchor = this->DragAnchor;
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
  return true;
}

bool vtkMaterialDeform::SolveDrag(Execution& run)
{
  // docs/method.md, Drag.
  Internals& I = *this->Internal;
  const int d = this->DragAnchor;
  const Eigen::Vector3d centroid = I.deformer.anchorCentroids()[d];
  std::copy_n(centroid.data(), 3, this->DragAnchorCentroid);
  mdcore::DragOptions o;
  if (!this->MakeDragOptions(o))
  {
    return false;
  }
  const mdcore::Report report = I.drag.solve(I.deformer, run.transforms, o, run.drag, run.frame);
  for (const std::string& w : report.warnings)
  {
    this->Warn("Drag: " + w);
  }
  if (!report.ok)
  {
    vtkErrorMacro(<< mdcore::cat("Drag (DragAnchor ", d, "): ", report.error));
    return false;
  }
  run.deformed = std::move(run.drag.positions);
  run.transforms[d] = run.drag.transform;
  const double toDegrees = 180.0 / vtkMath::Pi();
  std::copy_n(std::begin({ run.drag.axis[0], run.drag.axis[1], run.drag.axis[2], run.drag.angle * toDegrees }),
    4,
    this->EffectiveRotations.begin() + 4 * d);
  return true;
}

bool vtkMaterialDeform::SolvePositions(Execution& run)
{
  const mdcore::Report report = this->Internal->deformer.deform(run.transforms, run.deformed, run.frame);
  if (!report.ok)
  {
    vtkErrorMacro(<< mdcore::cat("AnchorRotations/AnchorScales/AnchorTranslations: ", report.error));
    return false;
  }
  return true;
}

bool vtkMaterialDeform::CheckPositions(Execution& run)
{
  // The components taken out of the solve (FreeComponents = Follow) follow their faces first.
  Internals& I = *this->Internal;
  carry_points(I.deformer.problem().rest, I.deformer.problem().faces, I.follow, run.deformed);
  for (Eigen::Index v = 0; v < run.deformed.rows(); ++v)
  {
    if (!run.deformed.row(v).allFinite())
    {
      vtkErrorMacro(<< mdcore::cat("The solve produced a non-finite position at point ",
                      I.tris.weld.firstPoint[v],
                      " (the transforms or coordinates overflow double precision); no output."));
      return false;
    }
  }
  return true;
}

void vtkMaterialDeform::WriteOutput(vtkPolyData* input, const Execution& run, vtkPolyData* output)
{
  Internals& I = *this->Internal;
  output->ShallowCopy(input);
  vtkNew<vtkPoints> points;
  points->SetDataType(this->OutputPointsPrecision == vtkAlgorithm::DEFAULT_PRECISION ? input->GetPoints()->GetDataType()
                      : this->OutputPointsPrecision == vtkAlgorithm::SINGLE_PRECISION ? VTK_FLOAT
                                                                                      : VTK_DOUBLE);
  ScatterPositions(run.deformed, I.tris.weld, points);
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
    const mdcore::DragResult& drag = run.drag;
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
    output->GetCellData()->AddArray(this->BlendWeightsArray(numCells));
  }
}

vtkSmartPointer<vtkDoubleArray> vtkMaterialDeform::BlendWeightsArray(vtkIdType numCells)
{
  // Per input cell: the mean over its triangles (a polygon triangulated for the solve).
  Internals& I = *this->Internal;
  const int k = I.numAnchors;
  auto weights = vtkSmartPointer<vtkDoubleArray>::New();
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
  return weights;
}
