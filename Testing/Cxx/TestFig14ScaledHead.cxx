// Paper figure 14: scaling a head on a flexible neck. A tube with a body (radius 1), a thin
// neck and a round head; the body's end cap is pinned, the head's end cap is an anchor
// scaled by 2. Material-aware: body and head stiff (bending and shear stiffness 100), the
// neck flexible (1); compared with uniform stiffness.
//
// Measured: the edge length ratio (deformed / rest) of every edge of the head's faces and of
// the neck's faces. Asserted: with the stiff head the head's ratios are 2 within a few
// percent with a small spread (a uniform scale), while the neck's ratios range from about 1
// to about 2 (it absorbs the distortion); with uniform stiffness the head's ratios spread
// several times more.
#include "FigureTestUtils.h"

#include "vtkMaterialDeform.h"
#include "vtkRegressionTestImage.h"

#include <set>
#include <utility>

namespace
{
using figtest::Vec3;

constexpr double Length = 10.0;
constexpr int NAround = 20, NAlong = 50;
constexpr double HeadScale = 2.0;
constexpr double NeckStart = 4.0, HeadStart = 6.0;

double Radius(double x)
{
  const auto smooth = [](double t)
  {
    t = std::min(1.0, std::max(0.0, t));
    return t * t * (3 - 2 * t);
  };
  if (x < HeadStart)
  {
    return 1.0 - 0.55 * smooth((x - 3.4) / 1.2); // body 1.0, neck 0.45
  }
  return 0.45 + 0.65 * std::sin(M_PI * (x - HeadStart) / (Length - HeadStart + 0.6)); // round head
}

enum Region
{
  Body,
  Neck,
  Head
};

Region RegionOf(const Vec3& centroid)
{
  return centroid.x < NeckStart ? Body : (centroid.x < HeadStart ? Neck : Head);
}

struct Result
{
  vtkSmartPointer<vtkPolyData> deformed;
  figtest::Stats head, neck, body; // edge length ratios
};

Result Deform(vtkPolyData* rest, bool material)
{
  vtkNew<vtkPolyData> input;
  input->DeepCopy(rest);
  figtest::AddCellScalars(
    input, "Stiffness", [&](const Vec3& c) { return material && RegionOf(c) != Neck ? 100.0 : 1.0; });
  vtkNew<vtkMaterialDeform> deform;
  deform->SetInputData(input);
  deform->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "Stiffness");
  deform->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "Stiffness");
  deform->AddPinnedAnchor(0);
  deform->SetAnchorScale(1, HeadScale);
  deform->Update();

  Result r;
  r.deformed = vtkSmartPointer<vtkPolyData>::New();
  r.deformed->DeepCopy(deform->GetOutput());
  if (r.deformed->GetNumberOfPoints() != input->GetNumberOfPoints())
  {
    r.deformed = nullptr;
    return r;
  }
  // Each distinct edge of a region's faces once.
  std::set<std::pair<vtkIdType, vtkIdType>> edges[3];
  for (vtkIdType f = 0; f < input->GetNumberOfCells(); ++f)
  {
    const vtkIdType* pts;
    vtkIdType n;
    input->GetCellPoints(f, n, pts);
    const Region region = RegionOf(figtest::CellCentroid(input, f));
    for (vtkIdType e = 0; e < n; ++e)
    {
      const vtkIdType a = pts[e], b = pts[(e + 1) % n];
      edges[region].insert(std::minmax(a, b));
    }
  }
  std::vector<double> ratios[3];
  for (int region = 0; region < 3; ++region)
  {
    for (const auto& [a, b] : edges[region])
    {
      const double restLength = (figtest::Point(input, a) - figtest::Point(input, b)).norm();
      const double length = (figtest::Point(r.deformed, a) - figtest::Point(r.deformed, b)).norm();
      ratios[region].push_back(length / restLength);
    }
  }
  r.body = figtest::ComputeStats(ratios[Body]);
  r.neck = figtest::ComputeStats(ratios[Neck]);
  r.head = figtest::ComputeStats(ratios[Head]);
  return r;
}

void Print(const char* name, const figtest::Stats& s)
{
  std::printf("    %-5s %5zu edges: mean %.4f  std %.4f (%.2f%%)  min %.4f  max %.4f\n",
    name,
    s.count,
    s.mean,
    s.stddev,
    100.0 * s.RelativeSpread(),
    s.min,
    s.max);
}
} // namespace

int TestFig14ScaledHead(int argc, char* argv[])
{
  figtest::Checker check("TestFig14ScaledHead");
  Eigen::VectorXd radius(NAlong + 1);
  for (int i = 0; i <= NAlong; ++i)
  {
    radius[i] = Radius(Length * i / NAlong);
  }
  const auto creature = figtest::ToPolyData(mdcore::make_tube(Length, radius, NAround, NAlong, true));
  // Anchors: the body's end cap (pinned) and the head's end cap (scaled); make_tube appends
  // the caps' faces after the side faces, alternating base, tip.
  const vtkIdType sideFaces = 2 * NAround * NAlong;
  figtest::AddAnchorIds(
    creature, [&](vtkIdType f) { return f < sideFaces ? -1 : static_cast<int>((f - sideFaces) % 2); });

  const Result uniform = Deform(creature, false);
  const Result material = Deform(creature, true);
  if (!uniform.deformed || !material.deformed)
  {
    std::printf("TestFig14ScaledHead: FAIL the filter produced no output\n");
    return EXIT_FAILURE;
  }
  std::printf("edge length ratios (deformed / rest):\n  uniform stiffness\n");
  Print("body", uniform.body);
  Print("neck", uniform.neck);
  Print("head", uniform.head);
  std::printf("  stiff body and head, flexible neck\n");
  Print("body", material.body);
  Print("neck", material.neck);
  Print("head", material.head);

  check.InRange("stiff head: mean edge ratio", material.head.mean, 0.97 * HeadScale, 1.03 * HeadScale);
  check.Below("stiff head: relative spread (std/mean) of edge ratios", material.head.RelativeSpread(), 0.03);
  check.InRange("stiff head: smallest edge ratio", material.head.min, 0.9 * HeadScale, 1.1 * HeadScale);
  check.InRange("stiff head: largest edge ratio", material.head.max, 0.9 * HeadScale, 1.1 * HeadScale);
  check.Below("stiff body: relative spread of edge ratios", material.body.RelativeSpread(), 0.03);
  check.Above("flexible neck: largest - smallest edge ratio", material.neck.max - material.neck.min, 0.6);
  check.Above(
    "flexible neck / stiff head relative spread", material.neck.RelativeSpread() / material.head.RelativeSpread(), 5.0);
  check.Above(
    "uniform head / stiff head relative spread", uniform.head.RelativeSpread() / material.head.RelativeSpread(), 3.0);
  check.Above("uniform head: |mean edge ratio - 2|", std::abs(uniform.head.mean - HeadScale), 0.1);

  // Rendering, top to bottom: rest, uniform, material-aware; colored by stiffness.
  vtkNew<vtkRenderWindow> win;
  win->SetSize(800, 600);
  win->SetMultiSamples(0);
  auto lut = figtest::StiffnessLookupTable(1.0, 100.0, true);
  vtkNew<vtkPolyData> rest;
  rest->DeepCopy(creature);
  figtest::AddCellScalars(rest, "Stiffness", [&](const Vec3& c) { return RegionOf(c) != Neck ? 100.0 : 1.0; });
  vtkPolyData* meshes[3] = { rest, uniform.deformed, material.deformed };
  const char* labels[3] = { "rest, colored by the material-aware stiffness",
    "head scaled 2x, uniform",
    "head scaled 2x, stiff body and head, flexible neck" };
  // Same framing for the three: fit the largest.
  double b[6];
  material.deformed->GetBounds(b);
  const double half = 1.3 * std::max(0.5 * (b[3] - b[2]), 0.5 * (b[1] - b[0]) / 4.0);
  for (int k = 0; k < 3; ++k)
  {
    auto ren = figtest::MakeRenderer(0, (2 - k) / 3.0, 1, (3 - k) / 3.0);
    ren->AddActor(figtest::MeshActor(meshes[k], "Stiffness", lut));
    figtest::SetCamera(ren, Vec3(0.5 * (b[0] + b[1]), 0, 0), Vec3(0.25, -0.35, 1), Vec3(0, 1, 0), half);
    figtest::AddLabel(ren, labels[k]);
    win->AddRenderer(ren);
  }
  win->Render();

  const int image = vtkRegressionTestImage(win);
  check.Check(image != vtkTesting::FAILED, "image matches the baseline", image);
  return check.Ok() ? EXIT_SUCCESS : EXIT_FAILURE;
}
