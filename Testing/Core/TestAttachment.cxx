// Points carried by a face: closest points, the similarity of a face's deformation, and the
// rule x' = q' + s R (x - q).
#include "Attachment.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <random>

using namespace mdtest;

namespace
{
Eigen::Matrix3d random_rotation(std::mt19937& rng)
{
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

Eigen::Matrix3d triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  Eigen::Matrix3d t;
  t << a, b, c;
  return t;
}
} // namespace

TEST(Attachment, ClosestPointOfEachRegion)
{
  const Eigen::Vector3d a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  const auto at = [&](double x, double y, double z)
  { return closest_point_barycentric(Eigen::Vector3d(x, y, z), a, b, c); };
  EXPECT_TRUE(at(-1, -1, 3).isApprox(Eigen::Vector3d(1, 0, 0))); // vertex a
  EXPECT_TRUE(at(5, -1, 0).isApprox(Eigen::Vector3d(0, 1, 0)));  // vertex b
  EXPECT_TRUE(at(-1, 5, 0).isApprox(Eigen::Vector3d(0, 0, 1)));  // vertex c
  EXPECT_TRUE(at(1, -3, 1).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  EXPECT_TRUE(at(2, 2, -1).isApprox(Eigen::Vector3d(0, 0.5, 0.5)));
  EXPECT_TRUE(at(0.5, 0.5, 7).isApprox(Eigen::Vector3d(0.5, 0.25, 0.25)));
  // Zero area: the closest point of the longest edge.
  const Eigen::Vector3d w =
    closest_point_barycentric(Eigen::Vector3d(1.5, 1, 0), a, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(3, 0, 0));
  EXPECT_TRUE(w.isApprox(Eigen::Vector3d(0.5, 0, 0.5))) << w.transpose();
}

TEST(Attachment, SimilarityOfASimilarityIsItself)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial)
  {
    const Eigen::Matrix3d rest = triangle(Eigen::Vector3d(u(rng), u(rng), u(rng)),
      Eigen::Vector3d(u(rng), u(rng), u(rng)),
      Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Eigen::Matrix3d R = random_rotation(rng);
    const double s = std::exp(u(rng));
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d deformed = (s * R * rest).colwise() + t;
    EXPECT_LT((face_similarity(rest, deformed) - s * R).norm(), 1e-12 * s) << "trial " << trial;
  }
}

TEST(Attachment, SimilarityOfAShearIsARotationAndTheAreaScale)
{
  // An in-plane stretch by 4 along x: no rotation, the scale is the square root of the area ratio.
  const Eigen::Matrix3d rest = triangle({ 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 });
  const Eigen::Matrix3d deformed = triangle({ 0, 0, 0 }, { 4, 0, 0 }, { 0, 1, 0 });
  EXPECT_LT((face_similarity(rest, deformed) - 2.0 * Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Attachment, CarriedPointsMoveRigidlyWithTheFaceAndStayAttached)
{
  // Face (0, 1, 2) and a cluster of points 3.. near it; deform the face by a similarity.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  Points rest(8, 3);
  rest.row(0) << 0, 0, 0;
  rest.row(1) << 1, 0, 0;
  rest.row(2) << 0, 1, 0;
  for (int p = 3; p < 8; ++p)
  {
    rest.row(p) << 0.3 + 0.1 * u(rng), 0.3 + 0.1 * u(rng), 0.5 + 0.1 * u(rng);
  }
  Faces faces(1, 3);
  faces << 0, 1, 2;
  Attachment a;
  a.face = 0;
  a.barycentric = closest_point_barycentric(
    rest.row(3).transpose(), rest.row(0).transpose(), rest.row(1).transpose(), rest.row(2).transpose());
  a.points = { 3, 4, 5, 6, 7 };
  const Eigen::Matrix3d R = random_rotation(rng);
  const double s = 1.7;
  const Eigen::Vector3d t(0.2, -3, 1);
  Points X = rest;
  for (int p = 0; p < 3; ++p)
  {
    X.row(p) = (s * R * rest.row(p).transpose() + t).transpose();
  }
  carry_points(rest, faces, { a }, X);
  for (int p = 3; p < 8; ++p)
  {
    // The whole configuration moved by the face's similarity.
    EXPECT_LT((X.row(p).transpose() - (s * R * rest.row(p).transpose() + t)).norm(), 1e-12);
    for (int q = 3; q < 8; ++q)
    {
      EXPECT_NEAR((X.row(p) - X.row(q)).norm(), s * (rest.row(p) - rest.row(q)).norm(), 1e-12);
    }
  }
}

TEST(Attachment, NearestFaceIsFoundAcrossDegenerateRings)
{
  // Two grid faces and a fan of zero-area faces on the x axis beyond them: 4 - 5 - 6 - 7 on
  // the line y = 0, only on degenerate faces; each must take a face of positive area.
  Points rest(8, 3);
  rest << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 3, 0, 0, 4, 0, 0, 5, 0, 0;
  Faces faces(5, 3);
  faces << 0, 1, 2, 0, 2, 3, 1, 4, 5, 4, 5, 6, 5, 6, 7;
  const std::vector<char> usable = positive_area_faces(rest, faces);
  EXPECT_EQ(usable, (std::vector<char>{ 1, 1, 0, 0, 0 }));
  std::vector<int> unplaced;
  const std::vector<Attachment> a =
    attach_to_nearest_faces(rest, faces, usable, std::vector<char>(5, 1), { 4, 5, 6, 7 }, unplaced);
  EXPECT_TRUE(unplaced.empty());
  ASSERT_EQ(a.size(), 4u);
  for (const Attachment& x : a)
  {
    EXPECT_EQ(x.face, 0); // face 0 holds point 1, the closest point of both faces to the fan
    EXPECT_TRUE(x.barycentric.isApprox(Eigen::Vector3d(0, 1, 0))) << x.barycentric.transpose();
  }
  // Without a walkable path, nothing is placed.
  const std::vector<Attachment> none =
    attach_to_nearest_faces(rest, faces, usable, { 1, 1, 0, 1, 1 }, { 4, 5, 6, 7 }, unplaced);
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(unplaced, (std::vector<int>{ 4, 5, 6, 7 }));
}
