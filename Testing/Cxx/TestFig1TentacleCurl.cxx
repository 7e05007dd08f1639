// Paper figure 1: a tapering tentacle, base pinned, tip rotated by 300 degrees about an axis
// perpendicular to it. Uniform stiffness bends it into an arc of (roughly) constant
// curvature; bending stiffness that follows its girth (radius^3 as a point array, the
// bending stiffness of a rod) curls it into a spiral whose curvature grows toward the tip.
//
// Measured: the deformed centerline (the centroids of the tube's rings) and its curvature,
// turning angle per arc length, over the first (base) and last (tip) thirds. Asserted: the
// tip / base curvature ratio is near 1 with uniform stiffness and clearly larger than 1
// with girth stiffness.
#include "FigureTestUtils.h"

#include "vtkMaterialDeform.h"
#include "vtkRegressionTestImage.h"

namespace
{
using figtest::Vec3;

constexpr double Length = 10.0;
constexpr double BaseRadius = 1.0, TipRadius = 0.25;
constexpr int NAround = 16, NAlong = 60;
constexpr double CurlDegrees = 300.0;

double RingRadius(int i)
{
  return BaseRadius + (TipRadius - BaseRadius) * i / NAlong;
}

struct Result
{
  vtkSmartPointer<vtkPolyData> deformed;
  double baseCurvature = 0, tipCurvature = 0, totalTurn = 0; // radians per length, degrees
};

Result Deform(vtkPolyData* rest, bool girth)
{
  vtkNew<vtkPolyData> input;
  input->DeepCopy(rest);
  vtkNew<vtkMaterialDeform> deform;
  deform->SetInputData(input);
  if (girth)
  {
    // Bending stiffness radius^3 per point (the cap centres take their ring's radius).
    vtkNew<vtkDoubleArray> bending;
    bending->SetName("GirthStiffness");
    bending->SetNumberOfTuples(input->GetNumberOfPoints());
    for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
    {
      const int ring =
        p < (NAlong + 1) * NAround ? static_cast<int>(p / NAround) : (p == (NAlong + 1) * NAround ? 0 : NAlong);
      bending->SetValue(p, std::pow(RingRadius(ring), 3));
    }
    input->GetPointData()->AddArray(bending);
    deform->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "GirthStiffness");
  }
  deform->AddPinnedAnchor(0);
  deform->SetAnchorRotation(1, 0, 0, 1, CurlDegrees);
  deform->Update();

  Result r;
  r.deformed = vtkSmartPointer<vtkPolyData>::New();
  r.deformed->DeepCopy(deform->GetOutput());
  if (r.deformed->GetNumberOfPoints() != input->GetNumberOfPoints())
  {
    r.deformed = nullptr;
    return r;
  }
  // Centerline: ring centroids; tangents: the segments between them.
  std::vector<Vec3> centre(NAlong + 1);
  for (int i = 0; i <= NAlong; ++i)
  {
    for (int j = 0; j < NAround; ++j)
    {
      centre[i] = centre[i] + figtest::Point(r.deformed, i * NAround + j);
    }
    centre[i] = centre[i] * (1.0 / NAround);
  }
  std::vector<Vec3> tangent(NAlong);
  for (int i = 0; i < NAlong; ++i)
  {
    tangent[i] = centre[i + 1] - centre[i];
  }
  // Signed turning angle about z between consecutive tangents, and the curvature over the
  // segments [s0, s1): turning from segment s0 to segment s1 - 1 over the arc length between
  // their midpoints.
  const Vec3 z(0, 0, 1);
  const auto turn = [&](int s)
  {
    Vec3 a = tangent[s] - z * z.dot(tangent[s]), b = tangent[s + 1] - z * z.dot(tangent[s + 1]);
    return std::atan2(z.dot(a.cross(b)), a.dot(b));
  };
  const auto curvature = [&](int s0, int s1)
  {
    double angle = 0, length = 0.5 * (tangent[s0].norm() + tangent[s1 - 1].norm());
    for (int s = s0; s + 1 < s1; ++s)
    {
      angle += turn(s);
    }
    for (int s = s0 + 1; s + 1 < s1; ++s)
    {
      length += tangent[s].norm();
    }
    return angle / length;
  };
  r.baseCurvature = curvature(0, NAlong / 3);
  r.tipCurvature = curvature(2 * NAlong / 3, NAlong);
  for (int s = 0; s + 1 < NAlong; ++s)
  {
    r.totalTurn += figtest::Degrees(turn(s));
  }
  return r;
}
} // namespace

int TestFig1TentacleCurl(int argc, char* argv[])
{
  figtest::Checker check("TestFig1TentacleCurl");
  Eigen::VectorXd radius(NAlong + 1);
  for (int i = 0; i <= NAlong; ++i)
  {
    radius[i] = RingRadius(i);
  }
  const auto tentacle = figtest::ToPolyData(mdcore::make_tube(Length, radius, NAround, NAlong, true));
  // Anchors: the base cap (pinned) and the tip cap (rotated); make_tube appends the caps'
  // faces after the side faces, alternating base, tip.
  const vtkIdType sideFaces = 2 * NAround * NAlong;
  figtest::AddAnchorIds(
    tentacle, [&](vtkIdType f) { return f < sideFaces ? -1 : static_cast<int>((f - sideFaces) % 2); });

  const Result uniform = Deform(tentacle, false);
  const Result girth = Deform(tentacle, true);
  if (!uniform.deformed || !girth.deformed)
  {
    std::printf("TestFig1TentacleCurl: FAIL the filter produced no output\n");
    return EXIT_FAILURE;
  }
  for (const auto& [name, r] : { std::make_pair("uniform", &uniform), std::make_pair("girth", &girth) })
  {
    std::printf(
      "%-8s curvature base third %.4f /length, tip third %.4f /length, ratio %.3f, centerline turn %.1f deg\n",
      name,
      r->baseCurvature,
      r->tipCurvature,
      r->tipCurvature / r->baseCurvature,
      r->totalTurn);
  }
  check.InRange("uniform: tip/base curvature ratio", uniform.tipCurvature / uniform.baseCurvature, 0.5, 2.0);
  check.Above("girth: tip/base curvature ratio", girth.tipCurvature / girth.baseCurvature, 2.0);
  check.Above("girth ratio / uniform ratio",
    (girth.tipCurvature / girth.baseCurvature) / (uniform.tipCurvature / uniform.baseCurvature),
    2.0);
  check.InRange("uniform: centerline turning (deg)", uniform.totalTurn, 0.6 * CurlDegrees, 1.05 * CurlDegrees);
  check.InRange("girth: centerline turning (deg)", girth.totalTurn, 0.6 * CurlDegrees, 1.05 * CurlDegrees);

  // Rendering: left uniform, right girth stiffness (colored by it, log scale).
  vtkNew<vtkRenderWindow> win;
  win->SetSize(800, 400);
  win->SetMultiSamples(0);
  auto lut = figtest::StiffnessLookupTable(std::pow(TipRadius, 3), 1.0, true);
  auto left = figtest::MakeRenderer(0, 0, 0.5, 1);
  left->AddActor(figtest::MeshActor(uniform.deformed, nullptr, nullptr));
  figtest::FitTopView(left, uniform.deformed, 1.0);
  figtest::AddLabel(left, "uniform stiffness: arc");
  auto right = figtest::MakeRenderer(0.5, 0, 1, 1);
  right->AddActor(figtest::MeshActor(girth.deformed, "GirthStiffness", lut));
  figtest::FitTopView(right, girth.deformed, 1.0);
  figtest::AddLabel(right, "bending stiffness ~ radius^3: curl");
  win->AddRenderer(left);
  win->AddRenderer(right);
  win->Render();

  const int image = vtkRegressionTestImage(win);
  check.Check(image != vtkTesting::FAILED, "image matches the baseline", image);
  return check.Ok() ? EXIT_SUCCESS : EXIT_FAILURE;
}
