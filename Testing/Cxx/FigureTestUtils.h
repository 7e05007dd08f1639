// Shared helpers of the figure regression tests: core meshes to vtkPolyData, arrays,
// measurements, a deterministic renderer and a pass/fail checker.
#pragma once

#include "Shapes.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkIntArray.h"
#include "vtkLookupTable.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTextActor.h"
#include "vtkTextProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace figtest
{
struct Vec3
{
  double x = 0, y = 0, z = 0;
  Vec3() = default;
  Vec3(double a, double b, double c)
    : x(a)
    , y(b)
    , z(c)
  {
  }
  Vec3 operator+(const Vec3& o) const { return { x + o.x, y + o.y, z + o.z }; }
  Vec3 operator-(const Vec3& o) const { return { x - o.x, y - o.y, z - o.z }; }
  Vec3 operator*(double s) const { return { x * s, y * s, z * s }; }
  double dot(const Vec3& o) const { return x * o.x + y * o.y + z * o.z; }
  Vec3 cross(const Vec3& o) const { return { y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x }; }
  double norm() const { return std::sqrt(this->dot(*this)); }
};

inline Vec3 Point(vtkPolyData* mesh, vtkIdType id)
{
  double p[3];
  mesh->GetPoint(id, p);
  return { p[0], p[1], p[2] };
}

/// A core triangle mesh as vtkPolyData (points as doubles, one triangle per face).
inline vtkSmartPointer<vtkPolyData> ToPolyData(const mdcore::TriangleMesh& mesh)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.V.rows());
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
  {
    points->SetPoint(i, mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
  }
  vtkNew<vtkCellArray> polys;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
  {
    const vtkIdType ids[3] = { mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2) };
    polys->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(polys);
  return poly;
}

/// Centroid of cell f of a triangle mesh.
inline Vec3 CellCentroid(vtkPolyData* mesh, vtkIdType f)
{
  const vtkIdType* pts;
  vtkIdType n;
  mesh->GetCellPoints(f, n, pts);
  Vec3 c;
  for (vtkIdType i = 0; i < n; ++i)
  {
    c = c + Point(mesh, pts[i]);
  }
  return c * (1.0 / static_cast<double>(n));
}

/// Adds (or replaces) a 1-component double cell array computed from each cell's centroid.
inline void AddCellScalars(vtkPolyData* mesh, const char* name, const std::function<double(const Vec3&)>& value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(mesh->GetNumberOfCells());
  for (vtkIdType f = 0; f < mesh->GetNumberOfCells(); ++f)
  {
    a->SetValue(f, value(CellCentroid(mesh, f)));
  }
  mesh->GetCellData()->AddArray(a);
}

/// Adds an integer cell array "AnchorId" from a per-cell function (< 0: free).
inline void AddAnchorIds(vtkPolyData* mesh, const std::function<int(vtkIdType)>& anchorOf)
{
  vtkNew<vtkIntArray> a;
  a->SetName("AnchorId");
  a->SetNumberOfTuples(mesh->GetNumberOfCells());
  for (vtkIdType f = 0; f < mesh->GetNumberOfCells(); ++f)
  {
    a->SetValue(f, anchorOf(f));
  }
  mesh->GetCellData()->AddArray(a);
}

/// A bar along x of the given length: "AnchorId" 0 on the near end cap (x = 0), 1 on the far
/// one (x = length), free elsewhere.
inline void AddEndCapAnchors(vtkPolyData* bar, double length)
{
  AddAnchorIds(bar,
    [&](vtkIdType f)
    {
      const double x = CellCentroid(bar, f).x;
      return x < 1e-9 ? 0 : (x > length - 1e-9 ? 1 : -1);
    });
}

/// Best-fit rotation angle (radians, in (-pi, pi]) about the unit axis `axis` that maps the
/// rest offsets (rest[i] - restCentre) to the deformed offsets (def[i] - defCentre), both
/// projected onto the plane perpendicular to the axis.
inline double RotationAbout(const Vec3& axis, const std::vector<Vec3>& rest, const std::vector<Vec3>& deformed)
{
  Vec3 c0, c1;
  for (size_t i = 0; i < rest.size(); ++i)
  {
    c0 = c0 + rest[i];
    c1 = c1 + deformed[i];
  }
  c0 = c0 * (1.0 / rest.size());
  c1 = c1 * (1.0 / rest.size());
  double sinSum = 0, cosSum = 0;
  for (size_t i = 0; i < rest.size(); ++i)
  {
    Vec3 r = rest[i] - c0, d = deformed[i] - c1;
    r = r - axis * axis.dot(r);
    d = d - axis * axis.dot(d);
    sinSum += axis.dot(r.cross(d));
    cosSum += r.dot(d);
  }
  return std::atan2(sinSum, cosSum);
}

/// Cross-sections of a bar along x: for each lattice plane x = i length / count
/// (i = 0..count), the rest points in it and the same points in the deformed mesh.
struct CrossSection
{
  std::vector<Vec3> rest, deformed;
};
inline std::vector<CrossSection> CrossSections(vtkPolyData* rest, vtkPolyData* deformed, int count, double length)
{
  std::vector<CrossSection> sections(static_cast<size_t>(count) + 1);
  for (vtkIdType p = 0; p < rest->GetNumberOfPoints(); ++p)
  {
    const long i = std::lround(Point(rest, p).x * count / length);
    if (i >= 0 && i <= count)
    {
      sections[i].rest.push_back(Point(rest, p));
      sections[i].deformed.push_back(Point(deformed, p));
    }
  }
  return sections;
}

/// Wraps an angle difference into (-pi, pi].
inline double WrapAngle(double a)
{
  while (a > M_PI)
  {
    a -= 2 * M_PI;
  }
  while (a <= -M_PI)
  {
    a += 2 * M_PI;
  }
  return a;
}

inline double Degrees(double radians)
{
  return radians * 180.0 / M_PI;
}

struct Stats
{
  double mean = 0, stddev = 0, min = 0, max = 0;
  size_t count = 0;
  double RelativeSpread() const { return this->stddev / this->mean; }
};

inline Stats ComputeStats(const std::vector<double>& v)
{
  Stats s;
  s.count = v.size();
  if (v.empty())
  {
    return s;
  }
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  for (double x : v)
  {
    s.mean += x;
  }
  s.mean /= static_cast<double>(v.size());
  for (double x : v)
  {
    s.stddev += (x - s.mean) * (x - s.mean);
  }
  s.stddev = std::sqrt(s.stddev / static_cast<double>(v.size()));
  return s;
}

/// Collects named checks, prints each with its measured value, remembers any failure.
class Checker
{
public:
  explicit Checker(std::string test)
    : Test(std::move(test))
  {
  }
  void Check(bool ok, const std::string& what, double measured)
  {
    std::printf("%s: %s %s (measured %.6g)\n", this->Test.c_str(), ok ? "PASS" : "FAIL", what.c_str(), measured);
    this->Failed = this->Failed || !ok;
  }
  void InRange(const std::string& what, double measured, double lo, double hi)
  {
    char range[128];
    std::snprintf(range, sizeof(range), " in [%g, %g]", lo, hi);
    this->Check(measured >= lo && measured <= hi, what + range, measured);
  }
  void Below(const std::string& what, double measured, double hi)
  {
    char bound[64];
    std::snprintf(bound, sizeof(bound), " < %g", hi);
    this->Check(measured < hi, what + bound, measured);
  }
  void Above(const std::string& what, double measured, double lo)
  {
    char bound[64];
    std::snprintf(bound, sizeof(bound), " > %g", lo);
    this->Check(measured > lo, what + bound, measured);
  }
  bool Ok() const { return !this->Failed; }

private:
  std::string Test;
  bool Failed = false;
};

/// A lookup table from a light blue (flexible, value lo) to a dark red (stiff, value hi),
/// logarithmic when asked.
inline vtkSmartPointer<vtkLookupTable> StiffnessLookupTable(double lo, double hi, bool logScale)
{
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetTableRange(lo, hi);
  if (logScale)
  {
    lut->SetScaleToLog10();
  }
  lut->SetHueRange(0.58, 0.0);
  lut->SetSaturationRange(0.45, 0.85);
  lut->SetValueRange(0.95, 0.75);
  lut->SetNumberOfTableValues(256);
  lut->Build();
  return lut;
}

/// An actor for a deformed mesh colored by a scalar array (cell data first, then point
/// data), with visible edges; translated by `offset` for side-by-side layouts.
inline vtkSmartPointer<vtkActor> MeshActor(vtkPolyData* mesh,
  const char* colorArray,
  vtkLookupTable* lut,
  const Vec3& offset = Vec3())
{
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(mesh);
  if (colorArray && lut)
  {
    if (mesh->GetCellData()->GetArray(colorArray))
    {
      mapper->SetScalarModeToUseCellFieldData();
    }
    else
    {
      mapper->SetScalarModeToUsePointFieldData();
    }
    mapper->SelectColorArray(colorArray);
    mapper->SetLookupTable(lut);
    mapper->UseLookupTableScalarRangeOn();
    mapper->ScalarVisibilityOn();
  }
  else
  {
    mapper->ScalarVisibilityOff();
  }
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetPosition(offset.x, offset.y, offset.z);
  if (!colorArray || !lut)
  {
    actor->GetProperty()->SetColor(0.72, 0.78, 0.88);
  }
  actor->GetProperty()->EdgeVisibilityOn();
  actor->GetProperty()->SetEdgeColor(0.15, 0.15, 0.2);
  actor->GetProperty()->SetLineWidth(1.0);
  actor->GetProperty()->SetAmbient(0.15);
  actor->GetProperty()->SetDiffuse(0.8);
  return actor;
}

/// The rest mesh as a light grey wireframe (for reference behind a deformed mesh).
inline vtkSmartPointer<vtkActor> RestActor(vtkPolyData* mesh, const Vec3& offset = Vec3())
{
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(mesh);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetPosition(offset.x, offset.y, offset.z);
  actor->GetProperty()->SetRepresentationToWireframe();
  actor->GetProperty()->SetColor(0.7, 0.7, 0.72);
  actor->GetProperty()->SetOpacity(1.0);
  actor->GetProperty()->LightingOff();
  return actor;
}

/// A renderer occupying the given viewport, with a white-ish background.
inline vtkSmartPointer<vtkRenderer> MakeRenderer(double x0, double y0, double x1, double y1)
{
  auto ren = vtkSmartPointer<vtkRenderer>::New();
  ren->SetViewport(x0, y0, x1, y1);
  ren->SetBackground(1.0, 1.0, 1.0);
  ren->SetBackground2(0.86, 0.88, 0.92);
  ren->GradientBackgroundOn();
  return ren;
}

/// Fixed camera: looks at `focal` from `focal + distance * direction`, view up `up`,
/// parallel projection of the given half-height (deterministic framing).
inline void SetCamera(vtkRenderer* ren, const Vec3& focal, const Vec3& direction, const Vec3& up, double halfHeight)
{
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetFocalPoint(focal.x, focal.y, focal.z);
  const double d = 100.0;
  const double n = direction.norm();
  cam->SetPosition(focal.x + d * direction.x / n, focal.y + d * direction.y / n, focal.z + d * direction.z / n);
  cam->SetViewUp(up.x, up.y, up.z);
  cam->ParallelProjectionOn();
  cam->SetParallelScale(halfHeight);
  cam->SetClippingRange(1.0, 2.0 * d);
}
/// Fixed top view (looking down -z, y up) fitted to the bounds of `mesh`, for a viewport
/// of the given width / height aspect.
inline void FitTopView(vtkRenderer* ren, vtkPolyData* mesh, double aspect, double margin = 1.12)
{
  double b[6];
  mesh->GetBounds(b);
  const Vec3 centre(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
  const double half = margin * std::max(0.5 * (b[3] - b[2]), 0.5 * (b[1] - b[0]) / aspect);
  SetCamera(ren, centre, Vec3(0, 0, 1), Vec3(0, 1, 0), half);
}

/// A caption in the top left corner of a renderer.
inline void AddLabel(vtkRenderer* ren, const std::string& text)
{
  vtkNew<vtkTextActor> label;
  label->SetInput(text.c_str());
  label->GetTextProperty()->SetFontSize(16);
  label->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  label->GetTextProperty()->SetFontFamilyToArial();
  label->SetPosition(8, 8);
  ren->AddActor2D(label);
}
} // namespace figtest
