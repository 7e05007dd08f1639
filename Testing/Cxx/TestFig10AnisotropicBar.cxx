// Paper figure 10: anisotropic bending. A bar whose far end cap gets one transform that both
// twists it about x and bends it about z (the near cap is pinned), with three materials:
//   uniform        every axis 1: twist and bend spread along the whole bar;
//   stiff centre   the middle third 100 about every axis: it stays rigid;
//   anisotropic    the middle third stiff about x (100) and flexible about z (1), the side
//                  thirds the opposite: the sides take the twist, the centre takes the bend.
//
// Measured: each lattice cross-section's best-fit rotation (Kabsch on its points, rest to
// deformed), as a rotation vector in the global frame, whose x component is the twist and z
// component the bend (the method blends exactly these components: docs/method.md,
// Anisotropic bending).
// Asserted: per region (left, centre, right third) the share of the total twist and bend.
#include "FigureTestUtils.h"

#include "vtkAnisotropicDeform.h"
#include "vtkRegressionTestImage.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace
{
using figtest::Vec3;

constexpr double LX = 9.0, LY = 1.0, LZ = 1.0;
constexpr int NX = 36, NY = 4, NZ = 4;
constexpr double TwistDegrees = 90.0;
constexpr double BendDegrees = 60.0;

enum Material
{
  Uniform,
  StiffCentre,
  Anisotropic
};

bool InCentre(const Vec3& c)
{
  return c.x > LX / 3.0 && c.x < 2.0 * LX / 3.0;
}

struct Result
{
  vtkSmartPointer<vtkPolyData> deformed;
  std::vector<double> twist, bend; // degrees, per lattice x index
};

/// Best-fit rotation (Kabsch) taking the rest points' offsets from their centroid to the
/// deformed ones'.
Eigen::Matrix3d BestRotation(const std::vector<Vec3>& rest, const std::vector<Vec3>& deformed)
{
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1 = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < rest.size(); ++i)
  {
    c0 += Eigen::Vector3d(rest[i].x, rest[i].y, rest[i].z);
    c1 += Eigen::Vector3d(deformed[i].x, deformed[i].y, deformed[i].z);
  }
  c0 /= static_cast<double>(rest.size());
  c1 /= static_cast<double>(rest.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < rest.size(); ++i)
  {
    H += (Eigen::Vector3d(deformed[i].x, deformed[i].y, deformed[i].z) - c1) *
         (Eigen::Vector3d(rest[i].x, rest[i].y, rest[i].z) - c0).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Result Deform(vtkPolyData* rest, Material material)
{
  vtkNew<vtkPolyData> input;
  input->DeepCopy(rest);
  // Stiffness against rotation about x (twist) and about z (bend); about y 1 everywhere.
  figtest::AddCellScalars(input,
    "StiffnessX",
    [&](const Vec3& c)
    {
      const bool centre = InCentre(c);
      return material == Uniform ? 1.0 : (material == StiffCentre ? (centre ? 100.0 : 1.0) : (centre ? 100.0 : 1.0));
    });
  figtest::AddCellScalars(input,
    "StiffnessZ",
    [&](const Vec3& c)
    {
      const bool centre = InCentre(c);
      return material == Uniform ? 1.0 : (material == StiffCentre ? (centre ? 100.0 : 1.0) : (centre ? 1.0 : 100.0));
    });
  figtest::AddCellScalars(input, "One", [](const Vec3&) { return 1.0; });

  vtkNew<vtkAnisotropicDeform> deform;
  deform->SetInputData(input);
  deform->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "One");
  deform->SetInputArrayToProcess(2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "StiffnessX");
  deform->SetInputArrayToProcess(3, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "One");
  deform->SetInputArrayToProcess(4, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "StiffnessZ");
  deform->AddPinnedAnchor(0);
  // One rotation whose rotation vector is (twist, 0, bend).
  const Eigen::Vector3d r(TwistDegrees, 0.0, BendDegrees);
  deform->SetAnchorRotation(1, r.x() / r.norm(), 0.0, r.z() / r.norm(), r.norm());
  deform->Update();

  Result out;
  out.deformed = vtkSmartPointer<vtkPolyData>::New();
  out.deformed->DeepCopy(deform->GetOutput());
  if (out.deformed->GetNumberOfPoints() != input->GetNumberOfPoints())
  {
    return out;
  }
  const std::vector<figtest::CrossSection> rings = figtest::CrossSections(input, out.deformed, NX, LX);
  for (int i = 0; i <= NX; ++i)
  {
    const Eigen::AngleAxisd aa(BestRotation(rings[i].rest, rings[i].deformed));
    const Eigen::Vector3d v = aa.angle() * aa.axis();
    out.twist.push_back(figtest::Degrees(v.x()));
    out.bend.push_back(figtest::Degrees(v.z()));
  }
  return out;
}

/// Share of the change of `angle` from ring 0 to ring NX that happens across third k.
double Share(const std::vector<double>& angle, int k)
{
  return (angle[(k + 1) * NX / 3] - angle[k * NX / 3]) / (angle[NX] - angle[0]);
}
} // namespace

int TestFig10AnisotropicBar(int argc, char* argv[])
{
  figtest::Checker check("TestFig10AnisotropicBar");
  const auto bar = figtest::ToPolyData(mdcore::make_box(LX, LY, LZ, NX, NY, NZ));
  figtest::AddEndCapAnchors(bar, LX);
  const Result results[3] = { Deform(bar, Uniform), Deform(bar, StiffCentre), Deform(bar, Anisotropic) };
  const char* names[3] = { "uniform", "stiff centre", "anisotropic" };
  for (const Result& r : results)
  {
    if (r.twist.size() != NX + 1)
    {
      std::printf("TestFig10AnisotropicBar: FAIL the filter produced no output\n");
      return EXIT_FAILURE;
    }
  }
  std::printf("share of the twist / bend per third (left, centre, right), total twist / bend (deg):\n");
  for (int m = 0; m < 3; ++m)
  {
    const Result& r = results[m];
    std::printf("  %-13s twist %.3f %.3f %.3f  bend %.3f %.3f %.3f  total %.2f / %.2f\n",
      names[m],
      Share(r.twist, 0),
      Share(r.twist, 1),
      Share(r.twist, 2),
      Share(r.bend, 0),
      Share(r.bend, 1),
      Share(r.bend, 2),
      r.twist[NX],
      r.bend[NX]);
  }
  for (int m = 0; m < 3; ++m)
  {
    const std::string name = names[m];
    check.InRange(name + ": total twist (deg)", results[m].twist[NX], 0.85 * TwistDegrees, 1.05 * TwistDegrees);
    check.InRange(name + ": total bend (deg)", results[m].bend[NX], 0.85 * BendDegrees, 1.05 * BendDegrees);
  }
  const Result &uniform = results[0], &stiff = results[1], &aniso = results[2];
  for (int k = 0; k < 3; ++k)
  {
    check.InRange("uniform: twist share of third " + std::to_string(k), Share(uniform.twist, k), 0.25, 0.42);
    check.InRange("uniform: bend share of third " + std::to_string(k), Share(uniform.bend, k), 0.25, 0.42);
  }
  check.Below("stiff centre: centre's twist share", Share(stiff.twist, 1), 0.1);
  check.Below("stiff centre: centre's bend share", Share(stiff.bend, 1), 0.1);
  // A stiffness ratio of 100 leaves about a tenth in the stiff parts (as with the stiff centre).
  check.Below("anisotropic: centre's twist share", Share(aniso.twist, 1), 0.15);
  check.Above("anisotropic: centre's bend share", Share(aniso.bend, 1), 0.75);
  check.Below("anisotropic: left third's bend share", Share(aniso.bend, 0), 0.15);
  check.Below("anisotropic: right third's bend share", Share(aniso.bend, 2), 0.15);
  check.Above("anisotropic: left third's twist share", Share(aniso.twist, 0), 0.4);
  check.Above("anisotropic: right third's twist share", Share(aniso.twist, 2), 0.4);

  // Rendering: one row per material, colored by the stiffness about x (twist).
  vtkNew<vtkRenderWindow> win;
  win->SetSize(600, 720);
  win->SetMultiSamples(0);
  auto lut = figtest::StiffnessLookupTable(1.0, 100.0, true);
  const char* labels[3] = { "uniform: twist and bend everywhere (color: stiffness about x)",
    "isotropically stiff centre: centre rigid",
    "centre stiff about x, sides stiff about z: sides twist, centre bends" };
  for (int m = 0; m < 3; ++m)
  {
    auto ren = figtest::MakeRenderer(0, (2 - m) / 3.0, 1, (3 - m) / 3.0);
    vtkPolyData* mesh = results[m].deformed;
    ren->AddActor(figtest::MeshActor(mesh, "StiffnessX", lut));
    double b[6];
    mesh->GetBounds(b);
    // Focal point below the centre: the mesh clears the caption in the bottom left corner.
    const Vec3 focal(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]) - 0.6, 0.5 * (b[4] + b[5]));
    figtest::SetCamera(ren, focal, Vec3(0.3, -0.6, 1.0), Vec3(0, 1, 0), 4.0);
    figtest::AddLabel(ren, labels[m]);
    win->AddRenderer(ren);
  }
  win->Render();
  const int image = vtkRegressionTestImage(win);
  check.Check(image != vtkTesting::FAILED, "image matches the baseline", image);
  return check.Ok() ? EXIT_SUCCESS : EXIT_FAILURE;
}
