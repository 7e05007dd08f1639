// Learning stiffness from poses (docs/method.md, Learning stiffness from poses): the building
// blocks (frame, polar decomposition, numpy percentile, scaling), then the expected results on a
// synthetic articulated finger: joints learn low bending, rigid segments stay at 1, stretched
// faces learn low shear, rigid/scaled poses learn nothing, and deforming with the learned
// fields concentrates the rotation at the joints.
#include "LearnStiffness.h"
#include "Parallel.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>

using namespace mdtest;

namespace
{
constexpr double Pi = 3.14159265358979323846;

Eigen::Matrix3d random_rotation(std::mt19937& rng, double maxAngle = Pi)
{
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-maxAngle, maxAngle);
  const Eigen::Vector3d axis = mdtest::draw_zyx([&] { return g(rng); });
  return Eigen::AngleAxisd(u(rng), axis.normalized()).toRotationMatrix();
}

/// The test finger: a capped tube along +x, length 3, radius 0.1, 16 points per ring,
/// 30 segments (rings at x = 0.1 k). Joints at x = 1 and x = 2, each a short knuckle of half
/// width 0.15 (rings 9-11, 19-21 inside) that bends as a circular arc; the three segments
/// between the knuckles are rigid.
struct Finger
{
  TriangleMesh mesh;
  std::vector<double> joints{ 1.0, 2.0 };
  double halfWidth = 0.15;
  double radius = 0.1;
  double length = 3.0;
  int nAlong = 30;
  int nAround = 16;

  /// Where a rest x is along joint k's knuckle, 0 before it, 1 after it.
  double ramp(int k, double x) const
  {
    return std::min(1.0, std::max(0.0, (x - (this->joints[k] - this->halfWidth)) / (2.0 * this->halfWidth)));
  }
};

Finger make_finger()
{
  Finger f;
  f.mesh = make_tube(f.length, Eigen::VectorXd::Constant(f.nAlong + 1, f.radius), f.nAround, f.nAlong, true);
  return f;
}

/// A piecewise-rigid pose. Joint k turns by rotation[k] over its knuckle: the knuckle's centre
/// line follows the curve whose tangent turns at a constant rate about the joint's axis (a
/// circular arc, or a helix when the axis has a twist component), cross-sections turn with it,
/// and everything beyond the knuckle moves rigidly with its end. Applied from the tip joint down
/// (the limb's kinematic chain), then the whole finger gets a rigid motion (global, shift).
Points articulate(const Finger& f,
  const std::vector<Eigen::AngleAxisd>& rotation,
  const Eigen::Matrix3d& global,
  const Eigen::Vector3d& shift)
{
  const double width = 2.0 * f.halfWidth;
  // Centre line at arc length s in [0, width] from the knuckle start: the integral of
  // exp(kappa sigma K) e_x, K = [axis]x.
  const auto centre = [&](int k, double s, Eigen::Matrix3d& R)
  {
    const double theta = rotation[k].angle(), kappa = theta / width, phi = kappa * s;
    Eigen::Matrix3d K;
    const Eigen::Vector3d a = rotation[k].axis();
    K << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
    R = Eigen::AngleAxisd(phi, a).toRotationMatrix();
    const Eigen::Matrix3d integral =
      std::abs(kappa) < 1e-12 ? Eigen::Matrix3d(s * Eigen::Matrix3d::Identity())
                              : Eigen::Matrix3d(s * Eigen::Matrix3d::Identity() + (1.0 - std::cos(phi)) / kappa * K +
                                                (s - std::sin(phi) / kappa) * K * K);
    return Eigen::Vector3d(Eigen::Vector3d(f.joints[k] - f.halfWidth, 0, 0) + integral * Eigen::Vector3d::UnitX());
  };
  Points out(f.mesh.V.rows(), 3);
  for (Eigen::Index p = 0; p < f.mesh.V.rows(); ++p)
  {
    Eigen::Vector3d x = f.mesh.V.row(p).transpose();
    const double rest = x[0];
    for (int k = static_cast<int>(f.joints.size()) - 1; k >= 0; --k)
    {
      const double t = f.ramp(k, rest);
      if (t <= 0.0)
      {
        continue;
      }
      Eigen::Matrix3d R;
      if (t < 1.0) // inside the knuckle: x is still the rest position here
      {
        const Eigen::Vector3d c = centre(k, t * width, R);
        x = c + R * Eigen::Vector3d(0, x[1], x[2]);
      }
      else
      {
        const Eigen::Vector3d c = centre(k, width, R);
        x = c + R * (x - Eigen::Vector3d(f.joints[k] + f.halfWidth, 0, 0));
      }
    }
    out.row(p) = (global * x + shift).transpose();
  }
  return out;
}

/// Joint band faces: those with a point strictly inside a joint zone (not rigidly moved).
std::vector<char> band_faces(const Finger& f)
{
  std::vector<char> band(static_cast<size_t>(f.mesh.F.rows()), 0);
  for (Eigen::Index i = 0; i < f.mesh.F.rows(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      for (int k = 0; k < static_cast<int>(f.joints.size()); ++k)
      {
        const double t = f.ramp(k, f.mesh.V(f.mesh.F(i, c), 0));
        band[i] = band[i] || (t > 0.0 && t < 1.0);
      }
    }
  }
  return band;
}

/// Random poses: per joint an angle with |angle| in [0.2, 1] rad (11 to 57 degrees; the zone
/// would fold over beyond ~70) about a random axis (or z), then a random rigid motion.
/// jointAxes: empty for a random axis per joint and pose plus a random rigid motion; else joint
/// k always turns about jointAxes[k] and there is no rigid motion.
std::vector<Points> finger_poses(const Finger& f,
  int count,
  unsigned seed,
  const std::vector<Eigen::Vector3d>& jointAxes = {})
{
  const bool fixedAxes = !jointAxes.empty();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-0.8, 0.8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Points> poses;
  for (int s = 0; s < count; ++s)
  {
    std::vector<Eigen::AngleAxisd> R;
    for (size_t k = 0; k < f.joints.size(); ++k)
    {
      double a = angle(rng);
      a += a >= 0 ? 0.2 : -0.2;
      Eigen::Vector3d axis = fixedAxes ? jointAxes[k] : mdtest::draw_zyx([&] { return u(rng); });
      if (!fixedAxes)
      {
        axis.x() *= 0.3;
        axis.normalize();
      }
      R.emplace_back(a, axis);
    }
    const Eigen::Matrix3d global = fixedAxes ? Eigen::Matrix3d::Identity() : random_rotation(rng);
    const Eigen::Vector3d shift = fixedAxes ? Eigen::Vector3d::Zero() : mdtest::draw_zyx([&] { return u(rng); });
    poses.push_back(articulate(f, R, global, shift));
  }
  return poses;
}

/// Rotation angle about z of the deformation gradient of face i (rest -> deformed).
double face_angle_z(const Points& rest, const Points& deformed, const Faces& F, Eigen::Index i)
{
  const Eigen::Matrix3d V =
    face_frame(rest.row(F(i, 0)).transpose(), rest.row(F(i, 1)).transpose(), rest.row(F(i, 2)).transpose());
  const Eigen::Matrix3d W =
    face_frame(deformed.row(F(i, 0)).transpose(), deformed.row(F(i, 1)).transpose(), deformed.row(F(i, 2)).transpose());
  Eigen::Matrix3d S, Q;
  polar_decomposition(W * V.inverse(), S, Q);
  return std::atan2(Q(1, 0), Q(0, 0));
}
} // namespace

TEST(LearnStiffness, FaceFrameIsSumnerPopovic)
{
  const Eigen::Vector3d a(1, 2, 3), b(3, 2, 3), c(1, 2, 7); // n = (2,0,0) x (0,0,4) = (0,-8,0)
  const Eigen::Matrix3d V = face_frame(a, b, c);
  EXPECT_EQ(V.col(0), Eigen::Vector3d(2, 0, 0));
  EXPECT_EQ(V.col(1), Eigen::Vector3d(0, 0, 4));
  EXPECT_NEAR((V.col(2) - Eigen::Vector3d(0, -8.0 / std::sqrt(8.0), 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(V.determinant(), std::pow(8.0, 1.5), 1e-12); // |n|^(3/2)
  EXPECT_EQ(face_frame(a, a, b).col(2), Eigen::Vector3d::Zero());
}

TEST(LearnStiffness, PolarDecompositionFastPathMatchesSVD)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  double worstFactor = 0, worstOrtho = 0, worstSym = 0, worstVsSvd = 0;
  for (int trial = 0; trial < 2000; ++trial)
  {
    Eigen::Matrix3d T;
    for (int k = 0; k < 9; ++k)
    {
      T(k / 3, k % 3) = u(rng);
    }
    if (trial % 4 == 0)
    {
      T = random_rotation(rng) * (Eigen::Matrix3d::Identity() + 0.1 * T); // near-rotation
    }
    if (trial % 7 == 0)
    {
      T *= 1e4; // scale invariance
    }
    Eigen::Matrix3d S, Q, S2, Q2;
    polar_decomposition(T, S, Q);
    polar_decomposition_svd(T, S2, Q2);
    const double scale = T.norm();
    worstFactor = std::max(worstFactor, (S * Q - T).norm() / scale);
    worstOrtho = std::max(worstOrtho, (Q.transpose() * Q - Eigen::Matrix3d::Identity()).norm());
    worstSym = std::max(worstSym, (S - S.transpose()).norm() / scale);
    EXPECT_NEAR(Q.determinant(), 1.0, 1e-12) << "trial " << trial;
    if (T.determinant() > 1e-3 * scale * scale * scale)
    {
      worstVsSvd = std::max(worstVsSvd, (Q - Q2).norm());
    }
  }
  std::printf("polar: |SQ-T|/|T| %.2e, |QtQ-I| %.2e, |S-St|/|T| %.2e, |Q-Q_svd| %.2e\n",
    worstFactor,
    worstOrtho,
    worstSym,
    worstVsSvd);
  EXPECT_LT(worstFactor, 1e-13);
  EXPECT_LT(worstOrtho, 1e-13);
  EXPECT_LT(worstSym, 1e-15);
  EXPECT_LT(worstVsSvd, 1e-11);
}

TEST(LearnStiffness, PolarDecompositionOfRotationReflectionAndSingular)
{
  std::mt19937 rng(11);
  const Eigen::Matrix3d R = random_rotation(rng);
  Eigen::Matrix3d S, Q;
  polar_decomposition(R, S, Q);
  EXPECT_LT((Q - R).norm(), 1e-15);
  EXPECT_LT((S - Eigen::Matrix3d::Identity()).squaredNorm(), 1e-28);

  polar_decomposition(2.5 * R, S, Q); // uniform scale: S = 2.5 I
  EXPECT_LT((Q - R).norm(), 1e-14);
  EXPECT_LT((S - 2.5 * Eigen::Matrix3d::Identity()).norm(), 1e-14);

  const Eigen::Matrix3d mirror = R * Eigen::Vector3d(1, 1, -1).asDiagonal(); // det -1: Q stays proper
  polar_decomposition(mirror, S, Q);
  EXPECT_NEAR(Q.determinant(), 1.0, 1e-14);
  EXPECT_LT((S * Q - mirror).norm(), 1e-14);
  EXPECT_LT((S - S.transpose()).norm(), 1e-15);

  Eigen::Matrix3d flat = R;
  flat.col(2).setZero(); // singular
  polar_decomposition(flat, S, Q);
  EXPECT_NEAR(Q.determinant(), 1.0, 1e-14);
  EXPECT_LT((S * Q - flat).norm(), 1e-14);
}

TEST(LearnStiffness, PercentileIsNumpyLinearBitForBit)
{
  Eigen::VectorXd a(5);
  a << 0.5, 3.0, 1.0, 7.0, 2.5;
  // Values printed by numpy 1.24 (np.percentile, default method).
  EXPECT_EQ(percentile(a, 99), 6.84);
  EXPECT_EQ(percentile(a, 1), 0.52);
  EXPECT_EQ(percentile(a, 50), 2.5);
  EXPECT_EQ(percentile(a, 37.3), 1.738);
  EXPECT_EQ(percentile(a, 100), 7.0);
  EXPECT_EQ(percentile(a, 0), 0.5);
  EXPECT_EQ(percentile(a, 75), 3.0);
  Eigen::VectorXd b(1000), c(1001);
  for (int i = 0; i < 1001; ++i)
  {
    const double v = std::fmod(i * 0.6180339887, 1.0);
    if (i < 1000)
    {
      b[i] = v;
    }
    c[i] = v * v * v;
  }
  EXPECT_EQ(percentile(b, 99), 0.9895087209010148);
  EXPECT_EQ(percentile(b, 97.5), 0.9744515319025254);
  EXPECT_EQ(percentile(b, 12.34), 0.12375365604366585);
  EXPECT_EQ(percentile(b, 50), 0.49977342345000864);
  EXPECT_EQ(percentile(c, 99), 0.9688203641923266);
  EXPECT_EQ(percentile(c, 99.9), 0.9964454396697996);
  EXPECT_EQ(percentile(c, 0.5), 1.2688395883988864e-07);
}

TEST(LearnStiffness, ScalingRule)
{
  Eigen::VectorXd raw(6);
  raw << 0.0, 1e-13, 1e-12, 2.0, 4.0, 100.0;
  // p = 0: no clamp; max 100.
  Eigen::VectorXd phi = stiffness_from_raw(raw, 0.0, 0.01);
  EXPECT_EQ(phi[0], 1.0);
  EXPECT_EQ(phi[1], 1.0); // <= 1e-12 counts as 0
  EXPECT_EQ(phi[2], 1.0);
  EXPECT_DOUBLE_EQ(phi[3], 1.0 - 0.99 * 0.02);
  EXPECT_EQ(phi[5], 0.01); // the max maps to exactly eps
  // p = 20: cap at the 80th percentile (index 4 of 5 = 4.0, numpy: 4.0); 100 clamps to it.
  phi = stiffness_from_raw(raw, 20.0, 0.01);
  EXPECT_DOUBLE_EQ(phi[3], 1.0 - 0.99 * 0.5);
  EXPECT_EQ(phi[4], 0.01);
  EXPECT_EQ(phi[5], 0.01);
  EXPECT_EQ(stiffness_from_raw(Eigen::VectorXd::Constant(4, 1e-20), 1.0, 0.01), Eigen::VectorXd::Ones(4));
  EXPECT_GE(stiffness_from_raw(raw, 1.0, 0.3).minCoeff(), 0.3);
  EXPECT_LE(stiffness_from_raw(raw, 1.0, 0.3).maxCoeff(), 1.0);
}

TEST(LearnStiffness, PointBendingIsMeanOfIncidentEdges)
{
  const TriangleMesh q = make_grid(1.0, 1.0, 1, 1); // one dual edge across (0, 3)
  const auto duals = dual_edges(q.F, 4);
  const Eigen::VectorXd p = point_bending(duals, Eigen::VectorXd::Constant(1, 0.25), 4);
  EXPECT_EQ(p[0], 0.25);
  EXPECT_EQ(p[3], 0.25);
  EXPECT_EQ(p[1], 1.0);
  EXPECT_EQ(p[2], 1.0);
}

TEST(LearnStiffness, FingerJointsLearnLowBendingSegmentsStayRigid)
{
  const Finger f = make_finger();
  const std::vector<Points> poses = finger_poses(f, 6, 2024);
  LearnedStiffness L;
  const Report r = learn_stiffness(f.mesh.V, f.mesh.F, poses, {}, L);
  ASSERT_TRUE(r.ok) << r.error;
  const std::vector<char> band = band_faces(f);
  double jointMax = 0, jointMean = 0, segmentMin = 2, ringMean = 0;
  int jointCount = 0, segmentCount = 0, ringCount = 0;
  for (size_t e = 0; e < L.duals.size(); ++e)
  {
    const bool joint = band[L.duals[e].face[0]] || band[L.duals[e].face[1]];
    const double phi = L.bending[static_cast<Eigen::Index>(e)];
    if (joint)
    {
      jointMax = std::max(jointMax, phi);
      jointMean += phi;
      ++jointCount;
      // The edges the rotation turns across: the rings inside a knuckle.
      const double xa = f.mesh.V(L.duals[e].point[0], 0), xb = f.mesh.V(L.duals[e].point[1], 0);
      if (xa == xb && (std::abs(xa - 1.0) < 0.11 || std::abs(xa - 2.0) < 0.11))
      {
        ringMean += phi;
        ++ringCount;
      }
    }
    else
    {
      segmentMin = std::min(segmentMin, phi);
      ++segmentCount;
    }
  }
  jointMean /= jointCount;
  ringMean /= ringCount;
  std::printf("finger: %d joint edges (max %.4f, mean %.4f; the %d knuckle ring edges: mean %.4f), %d segment "
              "edges (min %.17g), %zu dual edges\n",
    jointCount,
    jointMax,
    jointMean,
    ringCount,
    ringMean,
    segmentCount,
    segmentMin,
    L.duals.size());
  EXPECT_EQ(segmentMin, 1.0); // rigid segments: exactly 1 by the round-off rule
  EXPECT_LT(jointMax, 1.0);   // every joint edge below every segment edge (AUC = 1)
  EXPECT_EQ(ringCount, 6 * f.nAround);
  EXPECT_LT(ringMean, 0.5);
  EXPECT_GE(L.bending.minCoeff(), 0.01);
  // Faces that straddle a joint stretch: low shear there, exactly 1 on the rigid segments.
  double bandShearMax = 0, restShearMin = 2;
  for (Eigen::Index i = 0; i < f.mesh.F.rows(); ++i)
  {
    (band[i] ? bandShearMax : restShearMin) =
      band[i] ? std::max(bandShearMax, L.shear[i]) : std::min(restShearMin, L.shear[i]);
  }
  std::printf("finger shear: joint band max %.4f, segments min %.17g\n", bandShearMax, restShearMin);
  EXPECT_EQ(restShearMin, 1.0);
  EXPECT_LT(bandShearMax, 1.0);
  // The per-face-edge layout reads back exactly (rule 1 of docs/method.md, Stiffness rules;
  // manifold mesh).
  const Eigen::VectorXd back = bending_from_face_edges(L.duals, L.bendingFaceEdges);
  EXPECT_EQ(back, L.bending);
  // Points: mean of incident dual edges; the joints' rings are low, a segment's middle ring 1.
  EXPECT_EQ(L.pointBending, point_bending(L.duals, L.bending, static_cast<int>(f.mesh.V.rows())));
}

TEST(LearnStiffness, StretchedAndShearedFacesLearnLowShear)
{
  // 3 x 1 strip; the poses stretch (x) and shear (y along x) the middle third only.
  const TriangleMesh g = make_grid(3.0, 1.0, 30, 10);
  const auto clampMid = [](double x) { return std::min(std::max(x - 1.0, 0.0), 1.0); };
  Points stretch = g.V, shearPose = g.V;
  for (Eigen::Index p = 0; p < g.V.rows(); ++p)
  {
    const double x = g.V(p, 0);
    stretch(p, 0) = x + 0.4 * clampMid(x);
    shearPose(p, 1) = g.V(p, 1) + 0.5 * clampMid(x);
  }
  LearnedStiffness L;
  const Report r = learn_stiffness(g.V, g.F, { stretch, shearPose }, {}, L);
  ASSERT_TRUE(r.ok) << r.error;
  double midMax = 0, outsideMin = 2;
  for (Eigen::Index i = 0; i < g.F.rows(); ++i)
  {
    const double cx = (g.V(g.F(i, 0), 0) + g.V(g.F(i, 1), 0) + g.V(g.F(i, 2), 0)) / 3.0;
    if (cx > 1.0 && cx < 2.0)
    {
      midMax = std::max(midMax, L.shear[i]);
    }
    else
    {
      outsideMin = std::min(outsideMin, L.shear[i]);
    }
  }
  std::printf("strip shear: middle third max %.4f, elsewhere min %.17g\n", midMax, outsideMin);
  EXPECT_EQ(outsideMin, 1.0);
  EXPECT_LT(midMax, 0.05); // every middle face is stretched and sheared alike
}

TEST(LearnStiffness, RigidAndUniformlyScaledPosesLearnNoBending)
{
  const Finger f = make_finger();
  std::mt19937 rng(5);
  std::vector<Points> poses;
  for (int s = 0; s < 5; ++s)
  {
    const Eigen::Matrix3d R = random_rotation(rng);
    const double scale = s % 2 ? 1.0 : 0.5 + s; // rigid, or rigid and uniformly scaled
    const Eigen::RowVector3d t(0.3 * s, -2.0 * s, 7.5);
    poses.push_back(((f.mesh.V * R.transpose()) * scale).rowwise() + t);
  }
  LearnedStiffness L;
  const Report r = learn_stiffness(f.mesh.V, f.mesh.F, poses, { 1.0, 0.01, true }, L);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("rigid/scaled: max raw bending %.3e\n", L.rawBending.maxCoeff());
  EXPECT_LE(L.rawBending.maxCoeff(), LearnRawZero);
  EXPECT_EQ(L.bending, Eigen::VectorXd::Ones(L.bending.size()));
  EXPECT_EQ(L.bendingFaceEdges, Eigen::MatrixX3d::Ones(f.mesh.F.rows(), 3));
  EXPECT_EQ(L.pointBending, Eigen::VectorXd::Ones(f.mesh.V.rows()));
  for (int axis = 0; axis < 3; ++axis)
  {
    EXPECT_EQ(L.bendingAxis[axis], Eigen::VectorXd::Ones(L.bending.size()));
  }
  // Only rigid poses: shear is 1 too. (Scaled poses shear uniformly, so every face gets ε.)
  LearnedStiffness rigid;
  ASSERT_TRUE(learn_stiffness(f.mesh.V, f.mesh.F, { poses[1], poses[3] }, {}, rigid).ok);
  EXPECT_EQ(rigid.shear, Eigen::VectorXd::Ones(f.mesh.F.rows()));
  EXPECT_EQ(rigid.bending, Eigen::VectorXd::Ones(rigid.bending.size()));
}

TEST(LearnStiffness, AnisotropicSplitsTheRotationAxis)
{
  // Joint 0 bends about z only, joint 1 about y only: each axis field learns its own joint and
  // stays stiff at the other, where it sees only the small tilt of the stretched faces' polar
  // rotations (Sumner's fourth vertex follows the normal, not the ambient deformation).
  const Finger f = make_finger();
  const std::vector<Points> poses = finger_poses(f, 5, 77, { Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY() });
  LearnedStiffness L;
  const Report r = learn_stiffness(f.mesh.V, f.mesh.F, poses, { 1.0, 0.01, true }, L);
  ASSERT_TRUE(r.ok) << r.error;
  // Per joint band: the min and max of each axis field over the edges touching it.
  double lo[2][3], hi[2][3];
  for (int k = 0; k < 2; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      lo[k][a] = 2.0;
      hi[k][a] = 0.0;
    }
  }
  const auto jointOf = [&](int face)
  {
    for (int k = 0; k < 2; ++k)
    {
      for (int c = 0; c < 3; ++c)
      {
        const double t = f.ramp(k, f.mesh.V(f.mesh.F(face, c), 0));
        if (t > 0.0 && t < 1.0)
        {
          return k;
        }
      }
    }
    return -1;
  };
  for (size_t e = 0; e < L.duals.size(); ++e)
  {
    const int k = std::max(jointOf(L.duals[e].face[0]), jointOf(L.duals[e].face[1]));
    if (k < 0)
    {
      continue;
    }
    for (int a = 0; a < 3; ++a)
    {
      const double phi = L.bendingAxis[a][static_cast<Eigen::Index>(e)];
      lo[k][a] = std::min(lo[k][a], phi);
      hi[k][a] = std::max(hi[k][a], phi);
    }
  }
  std::printf("anisotropic, joint 0 about z: phi_z in [%.4f, %.4f], phi_y >= %.4f; joint 1 about y: phi_y in "
              "[%.4f, %.4f], phi_z >= %.4f\n",
    lo[0][2],
    hi[0][2],
    lo[0][1],
    lo[1][1],
    hi[1][1],
    lo[1][2]);
  // Each axis' own rule: its max is exactly eps, at its own joint.
  EXPECT_EQ(L.bendingAxis[2].minCoeff(), 0.01);
  EXPECT_EQ(L.bendingAxis[1].minCoeff(), 0.01);
  EXPECT_LT(lo[0][2], 0.05);
  EXPECT_LT(lo[1][1], 0.05);
  EXPECT_GT(lo[0][1], 0.8); // joint 0 stays stiff about y (measured 0.855)
  EXPECT_GT(lo[1][2], 0.8); // joint 1 stays stiff about z (measured 0.930)
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_GE(L.bendingAxis[a].minCoeff(), 0.01);
    EXPECT_LE(L.bendingAxis[a].maxCoeff(), 1.0);
    EXPECT_EQ(L.bendingAxis[a], stiffness_from_raw(L.rawBendingAxis[a], 1.0, 0.01));
    EXPECT_EQ(bending_from_face_edges(L.duals, L.bendingAxisFaceEdges[a]), L.bendingAxis[a]);
  }
  // Rigid segments: exactly 1 on every axis.
  const std::vector<char> band = band_faces(f);
  for (size_t e = 0; e < L.duals.size(); ++e)
  {
    if (!band[L.duals[e].face[0]] && !band[L.duals[e].face[1]])
    {
      for (int a = 0; a < 3; ++a)
      {
        ASSERT_EQ(L.bendingAxis[a][static_cast<Eigen::Index>(e)], 1.0);
      }
    }
  }
  // Off by default: no axis fields, same isotropic field.
  LearnedStiffness iso;
  ASSERT_TRUE(learn_stiffness(f.mesh.V, f.mesh.F, poses, {}, iso).ok);
  EXPECT_EQ(iso.bendingAxis[0].size(), 0);
  EXPECT_EQ(iso.bending, L.bending);
}

TEST(LearnStiffness, MixedAxesSumToIsotropicRaw)
{
  const Finger f = make_finger();
  const std::vector<Points> poses = finger_poses(f, 1, 3); // one pose: max over s is that pose
  LearnedStiffness L;
  ASSERT_TRUE(learn_stiffness(f.mesh.V, f.mesh.F, poses, { 1.0, 0.01, true }, L).ok);
  const Eigen::VectorXd sum = L.rawBendingAxis[0] + L.rawBendingAxis[1] + L.rawBendingAxis[2];
  EXPECT_LT((sum - L.rawBending).lpNorm<Eigen::Infinity>(), 1e-14);
}

TEST(LearnStiffness, LearnedJointsConcentrateTheRotationWhenDeforming)
{
  const Finger f = make_finger();
  LearnedStiffness L;
  ASSERT_TRUE(learn_stiffness(f.mesh.V, f.mesh.F, finger_poses(f, 6, 2024), {}, L).ok);
  // Base (x <= 0.3) pinned, tip (x >= 2.7) turned 90 degrees about z.
  const Eigen::VectorXi anchors = anchors_where(f.mesh,
    { [](const Eigen::RowVector3d& p) { return p[0] <= 0.3 + 1e-9; },
      [](const Eigen::RowVector3d& p) { return p[0] >= 2.7 - 1e-9; } });
  std::vector<AnchorTransform> transforms(2);
  transforms[1].axis = Eigen::Vector3d::UnitZ();
  transforms[1].angleDegrees = 90.0;
  // Per ring segment k (faces between rings k and k+1), the mean rotation angle about z; the
  // share of the total change that happens in the steps touching a joint band.
  const auto concentration = [&](const Eigen::VectorXd& bending, double& share, double& perStep)
  {
    MaterialDeformer deformer;
    const Report r = deformer.prepare(make_problem(f.mesh, anchors, 2, { 1, 0 }, {}, bending));
    ASSERT_TRUE(r.ok) << r.error;
    Points out;
    ASSERT_TRUE(deformer.deform(transforms, out).ok);
    std::vector<double> sum(f.nAlong, 0.0), count(f.nAlong, 0.0);
    for (Eigen::Index i = 0; i < f.mesh.F.rows(); ++i)
    {
      double lo = 1e9;
      bool capFace = false;
      for (int c = 0; c < 3; ++c)
      {
        lo = std::min(lo, f.mesh.V(f.mesh.F(i, c), 0));
        capFace = capFace || f.mesh.V.row(f.mesh.F(i, c)).tail<2>().norm() < 1e-9;
      }
      if (capFace)
      {
        continue;
      }
      const int k = std::min(f.nAlong - 1, static_cast<int>(std::floor(lo * 10.0 + 1e-6)));
      sum[k] += face_angle_z(f.mesh.V, out, f.mesh.F, i);
      count[k] += 1.0;
    }
    double total = 0, atJoints = 0, elsewhere = 0;
    int jointSteps = 0;
    for (int k = 0; k + 1 < f.nAlong; ++k)
    {
      const double step = std::abs(sum[k + 1] / count[k + 1] - sum[k] / count[k]);
      total += step;
      // Segments 8-11 (and 18-21) hold the knuckles; steps 7->8 ... 11->12 enter, cross and
      // leave them.
      if ((k >= 7 && k <= 11) || (k >= 17 && k <= 21))
      {
        atJoints += step;
        ++jointSteps;
      }
      else
      {
        elsewhere += step;
      }
    }
    share = atJoints / total;
    perStep = (atJoints / jointSteps) / (elsewhere / (f.nAlong - 1 - jointSteps));
  };
  double uniformShare = 0, learnedShare = 0, uniformRatio = 0, learnedRatio = 0;
  concentration(Eigen::VectorXd::Ones(static_cast<Eigen::Index>(L.duals.size())), uniformShare, uniformRatio);
  concentration(bending_from_face_edges(L.duals, L.bendingFaceEdges), learnedShare, learnedRatio);
  std::printf("deform with learned bending: %.3f of the rotation change at the joints (uniform %.3f); "
              "rotation per step at a joint / elsewhere %.2f (uniform %.2f)\n",
    learnedShare,
    uniformShare,
    learnedRatio,
    uniformRatio);
  // 10 of the 29 steps (34 %) touch a knuckle.
  EXPECT_GT(learnedShare, 0.65);
  EXPECT_LT(uniformShare, 0.45);
  EXPECT_GT(learnedRatio, 3.0);
  EXPECT_LT(uniformRatio, 1.6);
}

TEST(LearnStiffness, OrderOfPosesAndThreadsDoNotMatter)
{
  // A finer finger: 8k faces, enough for the loops' 2048-face chunks to split.
  Finger f;
  f.nAlong = 128;
  f.nAround = 32;
  f.mesh = make_tube(f.length, Eigen::VectorXd::Constant(f.nAlong + 1, f.radius), f.nAround, f.nAlong, true);
  std::vector<Points> poses = finger_poses(f, 4, 99);
  LearnOptions options;
  options.anisotropic = true;
  LearnedStiffness one;
  unsetenv("MDCORE_NUM_THREADS"); // it would override the counts below
  mdcore::set_thread_count(1);
  ASSERT_TRUE(learn_stiffness(f.mesh.V, f.mesh.F, poses, options, one).ok);
  std::reverse(poses.begin(), poses.end());
  for (int threads : { 2, 4 })
  {
    mdcore::set_thread_count(threads);
    EXPECT_EQ(mdcore::chunk_count(f.mesh.F.rows(), 2048), mdcore::threading_available() ? threads : 1);
    LearnedStiffness many;
    ASSERT_TRUE(learn_stiffness(f.mesh.V, f.mesh.F, poses, options, many).ok);
    EXPECT_EQ(one.bending, many.bending) << threads << " threads";
    EXPECT_EQ(one.shear, many.shear) << threads << " threads";
    EXPECT_EQ(one.bendingAxis[1], many.bendingAxis[1]) << threads << " threads";
  }
  mdcore::set_thread_count(0);
}

TEST(LearnStiffness, ErrorsNameThePoseAndTheCulprit)
{
  const Finger f = make_finger();
  StiffnessLearner learner;
  LearnedStiffness out;
  // No reference, no poses.
  EXPECT_FALSE(learner.add_pose(f.mesh.V, "pose 0").ok);
  ASSERT_TRUE(learner.begin(f.mesh.V, f.mesh.F).ok);
  Report r = learner.finish(out);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no poses"), std::string::npos) << r.error;
  // Another point count.
  r = learner.add_pose(f.mesh.V.topRows(10), "pose 2");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("pose 2 has 10 points; the reference has"), std::string::npos) << r.error;
  // A NaN point: named, and the learner keeps no partial state.
  Points bad = f.mesh.V;
  bad(37, 1) = std::numeric_limits<double>::quiet_NaN();
  r = learner.add_pose(bad, "time 0.5");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("time 0.5: point 37 is not finite"), std::string::npos) << r.error;
  EXPECT_EQ(learner.numPoses(), 0);
  // Abort from the progress callback.
  r = learner.add_pose(f.mesh.V, "pose 0", [](double) { return false; });
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.aborted);
  EXPECT_EQ(learner.numPoses(), 0);
  ASSERT_TRUE(learner.add_pose(f.mesh.V, "pose 0").ok);
  EXPECT_TRUE(learner.finish(out).ok);
  // Degenerate reference face: named by its label.
  TriangleMesh g = make_grid(1, 1, 2, 2);
  g.V.row(g.F(3, 2)) = 0.5 * (g.V.row(g.F(3, 0)) + g.V.row(g.F(3, 1))); // face 3 becomes a segment
  long long firstFlat = -1;
  for (Eigen::Index i = 0; i < g.F.rows() && firstFlat < 0; ++i)
  {
    const Eigen::Vector3d a = g.V.row(g.F(i, 0)), b = g.V.row(g.F(i, 1)), c = g.V.row(g.F(i, 2));
    firstFlat = (b - a).cross(c - a).norm() < 1e-12 ? i : -1;
  }
  ASSERT_EQ(firstFlat, 3);
  StiffnessLearner other;
  std::vector<long long> labels(static_cast<size_t>(g.F.rows()));
  for (size_t i = 0; i < labels.size(); ++i)
  {
    labels[i] = static_cast<long long>(i) + 100;
  }
  r = other.begin(g.V, g.F, {}, labels);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("reference cell 103 is degenerate"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("degenerate"), std::string::npos) << r.error;
  // Options out of range.
  EXPECT_FALSE(other.begin(f.mesh.V, f.mesh.F, { 101.0, 0.01, false }).ok);
  EXPECT_FALSE(other.begin(f.mesh.V, f.mesh.F, { 1.0, 0.0, false }).ok);
  EXPECT_FALSE(other.begin(Points(0, 3), Faces(0, 3)).ok);
}
