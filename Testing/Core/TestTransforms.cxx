// The box widget's Euler angles (vtkTransform RotateZ, RotateX, RotateY) against the tables'
// axis-angle: round trips, identity, 180-degree turns, gimbal lock near rx = +-90.
#include "Transforms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
Eigen::Matrix3d axis_angle_matrix(const Eigen::Vector3d& axis, double angleDegrees)
{
  return Eigen::AngleAxisd(angleDegrees * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

// R = Rz Rx Ry written out with elementary matrices (independent of the code under test).
Eigen::Matrix3d zxy_matrix(const Eigen::Vector3d& e)
{
  const double a = e.x() * M_PI / 180.0, b = e.y() * M_PI / 180.0, c = e.z() * M_PI / 180.0;
  Eigen::Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  Ry << std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b);
  Rz << std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c), 0, 0, 0, 1;
  return Rz * Rx * Ry;
}
} // namespace

TEST(Transforms, EulerMatrixIsRzRxRy)
{
  for (const Eigen::Vector3d e : { Eigen::Vector3d(30, 0, 0),
         Eigen::Vector3d(10, -40, 25),
         Eigen::Vector3d(0, 0, 170),
         Eigen::Vector3d(-75, 120, -160) })
  {
    EXPECT_LT((mdcore::rotation_from_euler_zxy_degrees(e) - zxy_matrix(e)).norm(), 1e-14) << e.transpose();
  }
}

TEST(Transforms, EulerToAxisAngleIsTheSameRotation)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-180.0, 180.0);
  for (int i = 0; i < 200; ++i)
  {
    const Eigen::Vector3d e(u(rng) / 2, u(rng), u(rng));
    const mdcore::AxisAngleDegrees r = mdcore::axis_angle_from_euler_zxy_degrees(e);
    EXPECT_NEAR(r.axis.norm(), 1.0, 1e-14);
    EXPECT_GE(r.angleDegrees, 0.0);
    EXPECT_LE(r.angleDegrees, 180.0);
    EXPECT_LT((axis_angle_matrix(r.axis, r.angleDegrees) - zxy_matrix(e)).norm(), 1e-12) << e.transpose();
  }
}

TEST(Transforms, AxisAngleEulerRoundTrip)
{
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> angle(-400.0, 400.0);
  for (int i = 0; i < 200; ++i)
  {
    const Eigen::Vector3d axis(n(rng), n(rng), n(rng));
    const double deg = angle(rng);
    const Eigen::Vector3d e = mdcore::euler_zxy_degrees_from_axis_angle(axis, deg);
    EXPECT_LE(std::abs(e.x()), 90.0);
    EXPECT_LE(std::abs(e.y()), 180.0);
    EXPECT_LE(std::abs(e.z()), 180.0);
    EXPECT_LT((zxy_matrix(e) - axis_angle_matrix(axis, deg)).norm(), 1e-12) << axis.transpose() << " " << deg;
    // and back: the same rotation (the axis-angle itself is canonical: angle in [0, 180])
    const mdcore::AxisAngleDegrees back = mdcore::axis_angle_from_euler_zxy_degrees(e);
    EXPECT_LT((axis_angle_matrix(back.axis, back.angleDegrees) - axis_angle_matrix(axis, deg)).norm(), 1e-12);
  }
  // Euler -> axis-angle -> Euler gives the same angles away from gimbal lock.
  for (const Eigen::Vector3d e : { Eigen::Vector3d(10, -40, 25),
         Eigen::Vector3d(-89, 170, -5),
         Eigen::Vector3d(45, 179, 179),
         Eigen::Vector3d(0, 0, 170) })
  {
    const mdcore::AxisAngleDegrees r = mdcore::axis_angle_from_euler_zxy_degrees(e);
    EXPECT_LT((mdcore::euler_zxy_degrees_from_axis_angle(r.axis, r.angleDegrees) - e).norm(), 1e-9) << e.transpose();
  }
}

TEST(Transforms, Identity)
{
  const mdcore::AxisAngleDegrees r = mdcore::axis_angle_from_euler_zxy_degrees(Eigen::Vector3d::Zero());
  EXPECT_EQ(r.axis, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(r.angleDegrees, 0.0);
  EXPECT_EQ(mdcore::euler_zxy_degrees_from_axis_angle(Eigen::Vector3d::UnitZ(), 0.0), Eigen::Vector3d::Zero());
  // a zero axis (valid only with a zero angle in the tables) is the identity
  EXPECT_EQ(mdcore::euler_zxy_degrees_from_axis_angle(Eigen::Vector3d::Zero(), 0.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(mdcore::euler_zxy_degrees_from_axis_angle(Eigen::Vector3d(1, 2, 3), 360.0).norm() < 1e-12, true);
}

TEST(Transforms, HalfTurns)
{
  for (const Eigen::Vector3d axis : { Eigen::Vector3d(1, 0, 0),
         Eigen::Vector3d(0, 1, 0),
         Eigen::Vector3d(0, 0, 1),
         Eigen::Vector3d(1, 1, 0),
         Eigen::Vector3d(1, -2, 3) })
  {
    const Eigen::Vector3d e = mdcore::euler_zxy_degrees_from_axis_angle(axis, 180.0);
    EXPECT_LT((zxy_matrix(e) - axis_angle_matrix(axis, 180.0)).norm(), 1e-12) << axis.transpose();
    const mdcore::AxisAngleDegrees r = mdcore::axis_angle_from_euler_zxy_degrees(e);
    EXPECT_NEAR(r.angleDegrees, 180.0, 1e-9) << axis.transpose();
    EXPECT_NEAR(std::abs(r.axis.dot(axis.normalized())), 1.0, 1e-12) << axis.transpose();
  }
  // Euler half turns about each box axis
  for (const Eigen::Vector3d e :
    { Eigen::Vector3d(0, 180, 0), Eigen::Vector3d(0, 0, 180), Eigen::Vector3d(0, 0, -180) })
  {
    const mdcore::AxisAngleDegrees r = mdcore::axis_angle_from_euler_zxy_degrees(e);
    EXPECT_NEAR(r.angleDegrees, 180.0, 1e-9);
    EXPECT_LT((axis_angle_matrix(r.axis, r.angleDegrees) - zxy_matrix(e)).norm(), 1e-12);
  }
}

TEST(Transforms, GimbalLock)
{
  // rx = +-90 exactly and within 1e-7 degrees of it: the decomposition still reproduces R.
  for (const double rx : { 90.0, -90.0, 90.0 - 1e-7, -90.0 + 1e-7, 89.999 })
  {
    for (const Eigen::Vector3d e : { Eigen::Vector3d(rx, 0, 0),
           Eigen::Vector3d(rx, 30, 0),
           Eigen::Vector3d(rx, 0, -60),
           Eigen::Vector3d(rx, 45, 100) })
    {
      const mdcore::AxisAngleDegrees r = mdcore::axis_angle_from_euler_zxy_degrees(e);
      const Eigen::Vector3d back = mdcore::euler_zxy_degrees_from_axis_angle(r.axis, r.angleDegrees);
      EXPECT_LE(std::abs(back.x()), 90.0);
      EXPECT_NEAR(std::abs(back.x()), std::abs(rx), 1e-6) << e.transpose();
      EXPECT_LT((zxy_matrix(back) - zxy_matrix(e)).norm(), 1e-9) << e.transpose() << " -> " << back.transpose();
    }
  }
  // exactly locked: ry is 0 and rz carries rz + ry (rx = 90) or rz - ry (rx = -90)
  Eigen::Vector3d back =
    mdcore::euler_zxy_degrees_from_axis_angle(mdcore::axis_angle_from_euler_zxy_degrees({ 90, 30, 10 }).axis,
      mdcore::axis_angle_from_euler_zxy_degrees({ 90, 30, 10 }).angleDegrees);
  EXPECT_NEAR(back.x(), 90.0, 1e-6);
  EXPECT_NEAR(back.y(), 0.0, 1e-6);
  EXPECT_NEAR(back.z(), 40.0, 1e-6);
}

TEST(Transforms, NonFinite)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(mdcore::euler_zxy_degrees_from_axis_angle(Eigen::Vector3d(nan, 0, 1), 10).allFinite());
  EXPECT_FALSE(mdcore::euler_zxy_degrees_from_axis_angle(Eigen::Vector3d(0, 0, 1), INFINITY).allFinite());
  const mdcore::AxisAngleDegrees r = mdcore::axis_angle_from_euler_zxy_degrees({ 0, nan, 0 });
  EXPECT_FALSE(std::isfinite(r.angleDegrees));
}
