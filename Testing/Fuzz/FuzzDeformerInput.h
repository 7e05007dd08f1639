// Decoder and contract of the MaterialDeformer fuzz target, shared by the libFuzzer target
// (FuzzDeformer.cxx) and the regression gtest (Testing/Core/TestFuzzRegressions.cxx), so that a
// crash the fuzzer found replays byte for byte in the normal build.
//
// run_case(bytes) decodes any byte string (every input is valid; missing bytes read as 0) into
//   - a small mesh: a grid, box, tube, torus, point soup or single triangle, then up to 7
//     mutations (non-finite/huge/duplicate points, out-of-range/negative/repeated indices,
//     duplicate and dropped faces, a global scale from 1e-300 to 1e300),
//   - a DeformProblem: anchors (also ids beyond k, below -1), pinned flags, shear and bending
//     stiffness (also 0, negative, NaN, inf, denormal, huge), region flags, face labels,
//     optional per-axis bending, each array sometimes one entry too long or too short,
//   - one or two deform() calls with k (or k +- 1) transforms (huge angles, zero axes, scales
//     from 0 to 1e300, NaN), an axes frame, then blend() + solve_positions(),
//   - optionally learn_stiffness() with one or two poses (rotated, jittered, wrong size, NaN),
// runs them and checks the core's contract:
//   prepare/deform/learn either fail with a non-empty error, or succeed with finite results
//   (deform: every point of a face finite, every other point exactly at rest; learn: fields in
//   [epsilon, 1]); deform() after a failed prepare() fails.
// Returns "" or a description of the violated clause. Sanitizers catch the rest (memory errors,
// undefined behaviour, leaks).
//
// Byte layout (the seed generator make_corpus.py writes it): see decode_mesh, decode_problem,
// decode_transforms and decode_learning below; each reads its fields in the order written.
#pragma once

#include "LearnStiffness.h"
#include "MaterialDeformer.h"
#include "Shapes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace mdfuzz
{
using namespace mdcore;

/// Reads the input front to back; past the end every byte is 0.
class ByteReader
{
public:
  ByteReader(const uint8_t* data, size_t size)
    : Data(data)
    , Size(size)
  {
  }
  uint8_t byte() { return this->Pos < this->Size ? this->Data[this->Pos++] : 0; }
  /// In [0, n) for 1 <= n <= 256; 0 for n <= 1.
  int below(int n) { return n <= 1 ? 0 : this->byte() % n; }
  bool bit() { return (this->byte() & 1) != 0; }
  /// Any double: 24 special values, raw IEEE bits, or a moderate value in [-14, 14).
  double real()
  {
    static const double special[] = { 0.0,
      -0.0,
      1.0,
      -1.0,
      0.5,
      2.0,
      1e-300,
      1e300,
      -1e300,
      1e-12,
      1e12,
      std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::max(),
      std::numeric_limits<double>::lowest(),
      1e-8,
      1e8,
      1e154,
      1e-154,
      3.0,
      10.0,
      100.0 };
    const uint8_t b = this->byte();
    if (b < 24)
    {
      return special[b];
    }
    if (b < 32)
    {
      uint64_t bits = 0;
      for (int i = 0; i < 8; ++i)
      {
        bits = (bits << 8) | this->byte();
      }
      double v;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    }
    return (static_cast<int>(b) - 144) / 8.0;
  }
  /// A stiffness value: mostly in [0.05, 7.8], 1 in 32 from the hazards (0, < 0, NaN, inf, ...).
  double stiffness()
  {
    static const double hazard[] = { 0.0,
      -1.0,
      std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::infinity(),
      1e-300,
      1e300,
      std::numeric_limits<double>::denorm_min(),
      -0.0 };
    const uint8_t b = this->byte();
    return b < 8 ? hazard[b] : 0.05 + (b - 8) / 32.0;
  }
  size_t consumed() const { return this->Pos; }

private:
  const uint8_t* Data;
  size_t Size;
  size_t Pos = 0;
};

/// base, one more (b % 16 == 0) or one less (b % 16 == 1, not below 0): array-size faults.
inline int faulty_size(ByteReader& in, int base)
{
  const int b = in.byte() % 16;
  return b == 0 ? base + 1 : b == 1 ? std::max(base - 1, 0) : base;
}

inline TriangleMesh decode_mesh(ByteReader& in)
{
  TriangleMesh mesh;
  switch (in.below(6))
  {
    case 0: // grid: nx, ny, lx, ly
    {
      const int nx = 1 + in.below(4), ny = 1 + in.below(4);
      const double lx = 1 + in.below(4), ly = 1 + in.below(4);
      mesh = make_grid(lx, ly, nx, ny);
      break;
    }
    case 1: // box: nx, ny, nz, lx, ly, lz
    {
      const int nx = 1 + in.below(3), ny = 1 + in.below(3), nz = 1 + in.below(3);
      const double lx = 1 + in.below(3), ly = 1 + in.below(3), lz = 1 + in.below(3);
      mesh = make_box(lx, ly, lz, nx, ny, nz);
      break;
    }
    case 2: // tube: nAround, nAlong, capped, length, radius per ring
    {
      const int nAround = 3 + in.below(4), nAlong = 1 + in.below(4);
      const bool capped = in.bit();
      const double length = 1 + in.below(4);
      Eigen::VectorXd radius(nAlong + 1);
      for (int i = 0; i <= nAlong; ++i)
      {
        radius[i] = 0.25 + in.below(16) / 8.0;
      }
      mesh = make_tube(length, radius, nAround, nAlong, capped);
      break;
    }
    case 3: // torus: nu, nv, R, r
    {
      const int nu = 3 + in.below(4), nv = 3 + in.below(4);
      const double R = 1 + in.below(4), r = 0.25 + in.below(4) / 4.0;
      mesh = make_torus(R, r, nu, nv);
      break;
    }
    case 4: // soup: n, n points (3 reals), m, m faces (3 index bytes: -1 .. n)
    {
      const int n = in.below(17);
      mesh.V.resize(n, 3);
      for (int p = 0; p < n; ++p)
      {
        for (int c = 0; c < 3; ++c)
        {
          mesh.V(p, c) = in.real();
        }
      }
      const int m = in.below(25);
      mesh.F.resize(m, 3);
      for (int f = 0; f < m; ++f)
      {
        for (int c = 0; c < 3; ++c)
        {
          mesh.F(f, c) = in.below(n + 2) - 1;
        }
      }
      break;
    }
    default: // one triangle
      mesh.V.resize(3, 3);
      mesh.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
      mesh.F.resize(1, 3);
      mesh.F << 0, 1, 2;
      break;
  }
  // Mutations: count, then per mutation its kind and arguments.
  const int mutations = in.below(8);
  for (int i = 0; i < mutations; ++i)
  {
    const Eigen::Index n = mesh.V.rows(), m = mesh.F.rows();
    switch (in.below(8))
    {
      case 0: // point p's coordinate c := real
        if (n > 0)
        {
          const int p = in.below(static_cast<int>(std::min<Eigen::Index>(n, 256)));
          const int c = in.below(3);
          mesh.V(p, c) = in.real();
        }
        break;
      case 1: // point q := point p (duplicate points, zero-area faces)
        if (n > 0)
        {
          const int p = in.below(static_cast<int>(std::min<Eigen::Index>(n, 256)));
          const int q = in.below(static_cast<int>(std::min<Eigen::Index>(n, 256)));
          mesh.V.row(q) = mesh.V.row(p);
        }
        break;
      case 2: // face f's corner c := an index near or beyond the range
        if (m > 0)
        {
          static const int far[] = { -1, -2, std::numeric_limits<int>::min(), std::numeric_limits<int>::max() };
          const int f = in.below(static_cast<int>(std::min<Eigen::Index>(m, 256)));
          const int c = in.below(3);
          const int v = in.byte();
          mesh.F(f, c) = v < 4   ? far[v]
                         : v < 8 ? static_cast<int>(n) + (v - 4)
                                 : v % std::max<int>(1, static_cast<int>(n));
        }
        break;
      case 3: // face f repeats a corner (a, a, b)
        if (m > 0)
        {
          const int f = in.below(static_cast<int>(std::min<Eigen::Index>(m, 256)));
          const int c = in.below(3);
          mesh.F(f, (c + 1) % 3) = mesh.F(f, c);
        }
        break;
      case 4: // duplicate face f, same or reversed orientation
        if (m > 0)
        {
          const int f = in.below(static_cast<int>(std::min<Eigen::Index>(m, 256)));
          const bool reversed = in.bit();
          mesh.F.conservativeResize(m + 1, 3);
          mesh.F.row(m) = mesh.F.row(f);
          if (reversed)
          {
            std::swap(mesh.F(m, 1), mesh.F(m, 2));
          }
        }
        break;
      case 5: // every point times real (tiny, huge, zero, negative, NaN)
        mesh.V *= in.real();
        break;
      case 6: // drop the last face
        if (m > 0)
        {
          mesh.F.conservativeResize(m - 1, 3);
        }
        break;
      default: // a new point (3 reals), and with the bit a face from it to two existing points
      {
        Eigen::RowVector3d x;
        x << in.real(), in.real(), in.real();
        const bool connect = in.bit();
        mesh.V.conservativeResize(n + 1, 3);
        mesh.V.row(n) = x;
        if (connect && n >= 2)
        {
          mesh.F.conservativeResize(m + 1, 3);
          mesh.F.row(m) << static_cast<int>(n), in.below(static_cast<int>(std::min<Eigen::Index>(n, 256))),
            in.below(static_cast<int>(std::min<Eigen::Index>(n, 256)));
        }
        break;
      }
    }
  }
  return mesh;
}

/// A stiffness field of `size` values: mode (all 1, each from stiffness(), all one value, all 1
/// but one entry any real).
inline Eigen::VectorXd decode_field(ByteReader& in, int size)
{
  Eigen::VectorXd v = Eigen::VectorXd::Ones(size);
  switch (in.below(4))
  {
    case 1:
      for (int i = 0; i < size; ++i)
      {
        v[i] = in.stiffness();
      }
      break;
    case 2:
      v.setConstant(in.stiffness());
      break;
    case 3:
      if (size > 0)
      {
        const int i = in.below(std::min(size, 256));
        v[i] = in.real();
      }
      break;
    default:
      break;
  }
  return v;
}

inline bool indices_in_range(const Faces& F, Eigen::Index n)
{
  return F.size() == 0 || (F.minCoeff() >= 0 && F.maxCoeff() < n);
}

inline DeformProblem decode_problem(ByteReader& in, const TriangleMesh& mesh)
{
  DeformProblem P;
  P.rest = mesh.V;
  P.faces = mesh.F;
  const int n = static_cast<int>(mesh.V.rows()), m = static_cast<int>(mesh.F.rows());
  // dual_edges requires indices in [0, n): with bad indices the duals stay empty (prepare must
  // reject the faces before it looks at them).
  if (indices_in_range(mesh.F, n))
  {
    P.duals = dual_edges(mesh.F, n);
  }
  const int numDuals = static_cast<int>(P.duals.size());
  const int k = in.below(6);
  P.numAnchors = k;
  // Anchors: mode, then its bytes.
  P.anchorOfFace = Eigen::VectorXi::Constant(faulty_size(in, m), -1);
  const int am = static_cast<int>(P.anchorOfFace.size());
  switch (in.below(4))
  {
    case 0: // per face: b < 128 free, else anchor b % k
      for (int f = 0; f < am; ++f)
      {
        const int b = in.byte();
        P.anchorOfFace[f] = (b < 128 || k == 0) ? -1 : b % k;
      }
      break;
    case 1: // per anchor a run of faces: first, length 1..4
      for (int a = 0; a < k && am > 0; ++a)
      {
        const int first = in.below(std::min(am, 256)), length = 1 + in.below(4);
        for (int f = first; f < std::min(am, first + length); ++f)
        {
          P.anchorOfFace[f] = a;
        }
      }
      break;
    case 2: // per face any id in [-2, k] (k and -2 are out of range)
      for (int f = 0; f < am; ++f)
      {
        P.anchorOfFace[f] = in.below(k + 3) - 2;
      }
      break;
    default: // one face of anchor 0
      if (am > 0)
      {
        P.anchorOfFace[in.below(std::min(am, 256))] = 0;
      }
      break;
  }
  P.pinned.assign(faulty_size(in, k), 0);
  for (char& p : P.pinned)
  {
    p = in.bit() ? 1 : 0;
  }
  P.shear = decode_field(in, faulty_size(in, m));
  P.bending = decode_field(in, faulty_size(in, numDuals));
  if (in.below(4) == 0)
  {
    P.region.assign(faulty_size(in, m), 1);
    for (char& r : P.region)
    {
      r = in.bit() ? 1 : 0;
    }
  }
  if (in.below(4) == 0)
  {
    P.faceLabel.resize(faulty_size(in, m));
    for (size_t f = 0; f < P.faceLabel.size(); ++f)
    {
      P.faceLabel[f] = 1000 + 7 * static_cast<long long>(f);
    }
  }
  const int axes = in.below(8);
  if (axes <= 1) // 0: three axis fields, 1: two (invalid)
  {
    for (int c = 0; c < 3 - axes; ++c)
    {
      P.axisBending.push_back(decode_field(in, faulty_size(in, numDuals)));
    }
  }
  return P;
}

/// count (k or k +- 1), then per transform: axis (3 reals), angle, scale, translation (3 reals).
inline std::vector<AnchorTransform> decode_transforms(ByteReader& in, int k)
{
  std::vector<AnchorTransform> transforms(static_cast<size_t>(faulty_size(in, std::max(k, 0))));
  for (AnchorTransform& t : transforms)
  {
    t.axis << in.real(), in.real(), in.real();
    const uint8_t a = in.byte(); // angle: a < 16 any real times 1000, else 15-degree steps
    t.angleDegrees = a < 16 ? 1000.0 * in.real() : 15.0 * (static_cast<int>(a) - 136);
    const uint8_t s = in.byte(); // scale: s < 16 any real, else exp((s - 136) / 24) in [e^-5, e^5]
    t.scale = s < 16 ? in.real() : std::exp((static_cast<int>(s) - 136) / 24.0);
    t.translation << in.real(), in.real(), in.real();
  }
  return transforms;
}

/// mode: identity, a rotation from 3 reals, or 9 reals (not orthonormal, maybe non-finite).
inline Eigen::Matrix3d decode_axes(ByteReader& in)
{
  switch (in.below(4))
  {
    case 1:
    {
      Eigen::Vector3d r;
      r << in.real(), in.real(), in.real();
      return rotation_from_vector(r);
    }
    case 2:
    {
      Eigen::Matrix3d A;
      for (int i = 0; i < 9; ++i)
      {
        A(i / 3, i % 3) = in.real();
      }
      return A;
    }
    default:
      return Eigen::Matrix3d::Identity();
  }
}

template<typename... Parts>
std::string text(const Parts&... parts)
{
  std::ostringstream s;
  s.precision(17);
  (s << ... << parts);
  return s.str();
}

/// deform()'s output contract: every point of a face finite; every other point at rest
/// (bitwise, NaN included: it is passed through untouched).
inline std::string check_positions(const DeformProblem& P, const Points& out)
{
  if (out.rows() != P.rest.rows())
  {
    return text("deform returned ", out.rows(), " points for ", P.rest.rows());
  }
  std::vector<char> used(static_cast<size_t>(P.rest.rows()), 0);
  for (Eigen::Index f = 0; f < P.faces.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      used[static_cast<size_t>(P.faces(f, c))] = 1;
    }
  }
  for (Eigen::Index p = 0; p < out.rows(); ++p)
  {
    if (used[static_cast<size_t>(p)] && !out.row(p).allFinite())
    {
      return text("deform succeeded with a non-finite position at point ", p);
    }
    if (!used[static_cast<size_t>(p)] && std::memcmp(out.row(p).data(), P.rest.row(p).data(), 3 * sizeof(double)))
    {
      return text("deform moved point ", p, ", which is in no face");
    }
  }
  return {};
}

inline std::string check_learned(const LearnedStiffness& L, const LearnOptions& options, Eigen::Index m)
{
  const auto inRange = [&](const Eigen::VectorXd& v)
  { return v.allFinite() && (v.size() == 0 || (v.minCoeff() >= options.epsilon && v.maxCoeff() <= 1.0)); };
  if (L.shear.size() != m || L.bending.size() != static_cast<Eigen::Index>(L.duals.size()))
  {
    return "learn_stiffness: fields of the wrong size";
  }
  if (!inRange(L.shear) || !inRange(L.bending) || !inRange(L.pointBending))
  {
    return text("learn_stiffness succeeded with stiffness outside [", options.epsilon, ", 1] or non-finite");
  }
  for (int a = 0; a < 3 && options.anisotropic; ++a)
  {
    if (!inRange(L.bendingAxis[a]))
    {
      return text("learn_stiffness succeeded with axis ", a, " stiffness outside [epsilon, 1]");
    }
  }
  return {};
}

/// Flag byte (learn if % 4 == 0), percentile (real; 1 if the bit), epsilon (real; 0.01 if the
/// bit), anisotropic bit, pose count 1..2, per pose: kind and its bytes.
inline std::string run_learning(ByteReader& in, const TriangleMesh& mesh)
{
  if (in.below(4) != 0)
  {
    return {};
  }
  LearnOptions options;
  {
    const double p = in.real();
    options.percentile = in.bit() ? 1.0 : p;
    const double e = in.real();
    options.epsilon = in.bit() ? 0.01 : e;
  }
  options.anisotropic = in.bit();
  const int numPoses = 1 + in.below(2);
  std::vector<Points> poses;
  for (int s = 0; s < numPoses; ++s)
  {
    Points pose = mesh.V;
    switch (in.below(4))
    {
      case 0: // rigid rotation by a rotation vector (3 reals)
      {
        Eigen::Vector3d r;
        r << in.real(), in.real(), in.real();
        const Eigen::Matrix3d R = rotation_from_vector(r);
        pose = (mesh.V * R.transpose()).eval();
        break;
      }
      case 1: // every point moved by up to ~1 per coordinate (one byte each)
        for (Eigen::Index p = 0; p < pose.rows(); ++p)
        {
          for (int c = 0; c < 3; ++c)
          {
            pose(p, c) += (static_cast<int>(in.byte()) - 128) / 128.0;
          }
        }
        break;
      case 2: // one point too many
        pose.conservativeResize(pose.rows() + 1, 3);
        pose.row(pose.rows() - 1).setZero();
        break;
      default: // one coordinate := any real
        if (pose.rows() > 0)
        {
          const int p = in.below(static_cast<int>(std::min<Eigen::Index>(pose.rows(), 256)));
          const int c = in.below(3);
          pose(p, c) = in.real();
        }
        break;
    }
    poses.push_back(std::move(pose));
  }
  LearnedStiffness learned;
  const Report r = learn_stiffness(mesh.V, mesh.F, poses, options, learned);
  if (!r.ok)
  {
    return r.error.empty() ? "learn_stiffness failed without an error message" : std::string();
  }
  return check_learned(learned, options, mesh.F.rows());
}

/// Decodes the bytes, runs the core, returns "" or the violated clause of the contract.
inline std::string run_case(const uint8_t* data, size_t size)
{
  ByteReader in(data, size);
  const TriangleMesh mesh = decode_mesh(in);
  const DeformProblem P = decode_problem(in, mesh);
  MaterialDeformer deformer;
  const Report prepared = deformer.prepare(P);
  if (prepared.ok != deformer.prepared())
  {
    return "prepare's report and prepared() disagree";
  }
  if (!prepared.ok && prepared.error.empty())
  {
    return "prepare failed without an error message";
  }
  if (prepared.ok)
  {
    const Weights& W = deformer.weights();
    if (W.rows() != P.faces.rows() || W.cols() != P.numAnchors || !W.allFinite())
    {
      return "prepare succeeded with weights of the wrong size or non-finite weights";
    }
  }
  const int calls = 1 + in.below(2);
  for (int call = 0; call < calls; ++call)
  {
    const std::vector<AnchorTransform> transforms = decode_transforms(in, P.numAnchors);
    const Eigen::Matrix3d axes = decode_axes(in);
    Points out;
    const Report r = deformer.deform(transforms, out, axes);
    if (!prepared.ok && r.ok)
    {
      return "deform succeeded after a failed prepare";
    }
    if (!r.ok)
    {
      if (r.error.empty())
      {
        return "deform failed without an error message";
      }
      continue;
    }
    if (std::string why = check_positions(P, out); !why.empty())
    {
      return why;
    }
    // The same through the public two-step path (must not crash; its output is not validated).
    std::vector<LogTransform> anchorLog, faceLog;
    for (const AnchorTransform& t : transforms)
    {
      anchorLog.push_back(log_transform(t));
    }
    deformer.blend(anchorLog, faceLog, axes);
    Points again;
    deformer.solve_positions(faceLog, transforms, again);
  }
  return run_learning(in, mesh);
}

inline std::string run_case(const std::vector<uint8_t>& bytes)
{
  return run_case(bytes.data(), bytes.size());
}
} // namespace mdfuzz
