// Paper figure 4: a bar twisted and bent by rotating its far end cap, with uniform
// stiffness and with a stiff middle third (bending and shear stiffness 100, 1 elsewhere).
//
// Measured: the rotation of each lattice cross-section of the deformed bar (best-fit
// rotation of its points about the x axis for the twist, about the z axis for the bend,
// relative to the near end). Asserted: the share of the total rotation that happens across
// the middle third is close to a third with uniform stiffness and small with the stiff
// middle.
#include "FigureTestUtils.h"

#include "vtkMaterialDeform.h"
#include "vtkRegressionTestImage.h"

namespace
{
using figtest::Vec3;

constexpr double LX = 9.0, LY = 1.0, LZ = 1.0;
constexpr int NX = 36, NY = 4, NZ = 4;
constexpr double TwistDegrees = 150.0;
constexpr double BendDegrees = 90.0;

struct Result
{
  vtkSmartPointer<vtkPolyData> deformed;
  std::vector<double> ringAngles; // degrees, per lattice x index, unwrapped, ring 0 = 0
};

bool InStiffMiddle(const Vec3& c)
{
  return c.x > LX / 3.0 && c.x < 2.0 * LX / 3.0;
}

Result Deform(vtkPolyData* rest, bool stiffMiddle, const Vec3& axis, double angle)
{
  vtkNew<vtkPolyData> input;
  input->DeepCopy(rest);
  figtest::AddCellScalars(
    input, "Stiffness", [&](const Vec3& c) { return stiffMiddle && InStiffMiddle(c) ? 100.0 : 1.0; });

  vtkNew<vtkMaterialDeform> deform;
  deform->SetInputData(input);
  deform->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "Stiffness");
  deform->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "Stiffness");
  deform->AddPinnedAnchor(0);
  deform->SetAnchorRotation(1, axis.x, axis.y, axis.z, angle);
  deform->Update();

  Result r;
  r.deformed = vtkSmartPointer<vtkPolyData>::New();
  r.deformed->DeepCopy(deform->GetOutput());
  if (r.deformed->GetNumberOfPoints() != input->GetNumberOfPoints())
  {
    return r;
  }

  const std::vector<figtest::CrossSection> rings = figtest::CrossSections(input, r.deformed, NX, LX);
  double previous = 0, total = 0;
  for (int i = 0; i <= NX; ++i)
  {
    const double theta = figtest::RotationAbout(axis, rings[i].rest, rings[i].deformed);
    if (i > 0)
    {
      total += figtest::WrapAngle(theta - previous);
    }
    previous = theta;
    r.ringAngles.push_back(figtest::Degrees(total));
  }
  return r;
}

/// Share of the rotation from the near to the far end that happens across the middle third.
double MiddleShare(const Result& r)
{
  const auto& t = r.ringAngles;
  return (t[2 * NX / 3] - t[NX / 3]) / (t[NX] - t[0]);
}
} // namespace

int TestFig4BarTwistBend(int argc, char* argv[])
{
  figtest::Checker check("TestFig4BarTwistBend");
  const auto bar = figtest::ToPolyData(mdcore::make_box(LX, LY, LZ, NX, NY, NZ));
  // Anchors: the near (x = 0) and far (x = LX) end caps.
  figtest::AddEndCapAnchors(bar, LX);

  const Vec3 xAxis(1, 0, 0), zAxis(0, 0, 1);
  const Result twistUniform = Deform(bar, false, xAxis, TwistDegrees);
  const Result twistStiff = Deform(bar, true, xAxis, TwistDegrees);
  const Result bendUniform = Deform(bar, false, zAxis, BendDegrees);
  const Result bendStiff = Deform(bar, true, zAxis, BendDegrees);
  for (const Result* r : { &twistUniform, &twistStiff, &bendUniform, &bendStiff })
  {
    if (r->ringAngles.size() != NX + 1)
    {
      std::printf("TestFig4BarTwistBend: FAIL the filter produced no output\n");
      return EXIT_FAILURE;
    }
  }

  std::printf("ring rotation (deg) at x = 0, L/3, 2L/3, L:\n");
  const char* names[] = { "twist uniform", "twist stiff middle", "bend uniform", "bend stiff middle" };
  const Result* results[] = { &twistUniform, &twistStiff, &bendUniform, &bendStiff };
  for (int k = 0; k < 4; ++k)
  {
    const auto& t = results[k]->ringAngles;
    std::printf("  %-20s %8.3f %8.3f %8.3f %8.3f\n", names[k], t[0], t[NX / 3], t[2 * NX / 3], t[NX]);
  }
  check.InRange(
    "twist uniform: total twist (deg)", twistUniform.ringAngles[NX], 0.8 * TwistDegrees, 1.05 * TwistDegrees);
  check.InRange(
    "twist stiff middle: total twist (deg)", twistStiff.ringAngles[NX], 0.8 * TwistDegrees, 1.05 * TwistDegrees);
  check.InRange("bend uniform: total bend (deg)", bendUniform.ringAngles[NX], 0.8 * BendDegrees, 1.05 * BendDegrees);
  check.InRange("bend stiff middle: total bend (deg)", bendStiff.ringAngles[NX], 0.8 * BendDegrees, 1.05 * BendDegrees);
  check.InRange("twist uniform: middle-third share of the twist", MiddleShare(twistUniform), 0.25, 0.45);
  check.Below("twist stiff middle: middle-third share of the twist", MiddleShare(twistStiff), 0.15);
  check.InRange("bend uniform: middle-third share of the bend", MiddleShare(bendUniform), 0.25, 0.45);
  check.Below("bend stiff middle: middle-third share of the bend", MiddleShare(bendStiff), 0.15);

  // Rendering: top row twist, bottom row bend; left uniform, right stiff middle third.
  vtkNew<vtkRenderWindow> win;
  win->SetSize(800, 600);
  win->SetMultiSamples(0);
  auto lut = figtest::StiffnessLookupTable(1.0, 100.0, true);
  const double vp[4][4] = { { 0, 0.5, 0.5, 1 }, { 0.5, 0.5, 1, 1 }, { 0, 0, 0.5, 0.5 }, { 0.5, 0, 1, 0.5 } };
  const char* labels[] = { "twist 150 deg, uniform stiffness",
    "twist 150 deg, stiff middle third",
    "bend 90 deg, uniform stiffness",
    "bend 90 deg, stiff middle third" };
  for (int k = 0; k < 4; ++k)
  {
    auto ren = figtest::MakeRenderer(vp[k][0], vp[k][1], vp[k][2], vp[k][3]);
    vtkPolyData* mesh = results[k]->deformed;
    // The output passes the input's "Stiffness" cell array: color by it.
    ren->AddActor(figtest::MeshActor(mesh, "Stiffness", lut));
    double b[6];
    mesh->GetBounds(b);
    const Vec3 centre(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
    if (k < 2)
    {
      figtest::SetCamera(ren, centre, Vec3(0.45, -1.0, 0.8), Vec3(0, 0, 1), 3.8);
    }
    else
    {
      figtest::SetCamera(ren, centre, Vec3(0, 0, 1), Vec3(0, 1, 0), 4.2);
    }
    figtest::AddLabel(ren, labels[k]);
    win->AddRenderer(ren);
  }
  win->Render();

  const int image = vtkRegressionTestImage(win);
  check.Check(image != vtkTesting::FAILED, "image matches the baseline", image);
  return check.Ok() ? EXIT_SUCCESS : EXIT_FAILURE;
}
