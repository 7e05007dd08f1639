// Regression tests from the libFuzzer target Testing/Fuzz/FuzzDeformer: each input it found
// that crashed, hung, hit undefined behaviour or broke the contract is replayed here through the
// same decoder (FuzzDeformerInput.h), byte for byte, so it runs in every build, sanitized or not.
// Also every seed of Testing/Fuzz/corpus, and a check that the seeds still reach a successful
// deform (the decoder and make_corpus.py must stay in step).
#include "FuzzDeformerInput.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace
{
std::vector<uint8_t> bytes_of(const std::string& hex)
{
  std::vector<uint8_t> bytes;
  for (size_t i = 0; i + 1 < hex.size(); i += 2)
  {
    bytes.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

std::vector<std::filesystem::path> seed_files()
{
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(MDFUZZ_CORPUS_DIR))
  {
    if (entry.is_regular_file())
    {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<uint8_t> read_file(const std::filesystem::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return { std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>() };
}
} // namespace

TEST(FuzzRegressions, SeedCorpusKeepsTheContract)
{
  const auto files = seed_files();
  ASSERT_GE(files.size(), 5u) << MDFUZZ_CORPUS_DIR;
  for (const auto& file : files)
  {
    EXPECT_EQ(mdfuzz::run_case(read_file(file)), "") << file;
  }
}

TEST(FuzzRegressions, SeedsReachDeform)
{
  // The seeds named ok-* decode to a problem that prepares and deforms (so the fuzzer starts from
  // inputs that get past validation); the others are meant to be rejected somewhere.
  int ok = 0;
  for (const auto& file : seed_files())
  {
    if (file.filename().string().rfind("ok-", 0) != 0)
    {
      continue;
    }
    const std::vector<uint8_t> bytes = read_file(file);
    mdfuzz::ByteReader in(bytes.data(), bytes.size());
    const mdcore::TriangleMesh mesh = mdfuzz::decode_mesh(in);
    const mdcore::DeformProblem problem = mdfuzz::decode_problem(in, mesh);
    mdcore::MaterialDeformer deformer;
    const mdcore::Report prepared = deformer.prepare(problem);
    ASSERT_TRUE(prepared.ok) << file << ": " << prepared.error;
    in.below(2); // run_case's number of deform() calls
    const std::vector<mdcore::AnchorTransform> transforms = mdfuzz::decode_transforms(in, problem.numAnchors);
    const Eigen::Matrix3d axes = mdfuzz::decode_axes(in); // after the transforms, as in run_case
    mdcore::Points out;
    const mdcore::Report deformed = deformer.deform(transforms, out, axes);
    EXPECT_TRUE(deformed.ok) << file << ": " << deformed.error;
    ++ok;
  }
  EXPECT_GE(ok, 4);
}

// Finding 1 (FuzzDeformer, first minutes): a capped tube, three anchors, anchor 0 pinned with
// translation (0, -DBL_MAX, 0). The transform is valid (finite), but the pinned targets feed
// -DBL_MAX into the right-hand side and the solve returned NaN positions with an ok report.
// Fix: MaterialDeformer::deform() checks the points the solve writes and fails, naming the point.
TEST(FuzzRegressions, HugePinnedTranslationFailsInsteadOfReturningNaN)
{
  const std::vector<uint8_t> bytes =
    bytes_of("0202020102020406080003020100020e011d0302010000020002000101000202180200020288000200000288880010"
             "000202008c880000000002008092000000000f920301");
  EXPECT_EQ(mdfuzz::run_case(bytes), "");
  mdfuzz::ByteReader in(bytes.data(), bytes.size());
  const mdcore::TriangleMesh mesh = mdfuzz::decode_mesh(in);
  const mdcore::DeformProblem problem = mdfuzz::decode_problem(in, mesh);
  mdcore::MaterialDeformer deformer;
  ASSERT_TRUE(deformer.prepare(problem).ok);
  in.below(2);
  const std::vector<mdcore::AnchorTransform> transforms = mdfuzz::decode_transforms(in, problem.numAnchors);
  ASSERT_EQ(transforms[0].translation.y(), -std::numeric_limits<double>::max());
  mdcore::Points out;
  const mdcore::Report r = deformer.deform(transforms, out, mdfuzz::decode_axes(in));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("is not finite"), std::string::npos) << r.error;
}

// Finding 2 (ASan heap-buffer-overflow, MaterialDeformer.cxx, prepare's label()): a point soup of
// 4 faces with 3 face labels and a negative shear stiffness. prepare() checked the sizes of
// shear, anchors, bending, region and pinned, but not of faceLabel, and the shear message read
// faceLabel[3] past the end (so did the out-of-range-index message, which came before the size
// check). Fix: faceLabel's size is checked too, and the size check comes before any message.
TEST(FuzzRegressions, ShortFaceLabelsAreRejectedNotReadPastTheEnd)
{
  const std::vector<uint8_t> bytes = bytes_of(
    "714e31305f5f6378786162696269763132ffffffffffffffffffffffffffffffffffffffffffffffffffffffff3073695f636c6173"
    "735f7879700101004d");
  EXPECT_EQ(mdfuzz::run_case(bytes), "");
  mdfuzz::ByteReader in(bytes.data(), bytes.size());
  const mdcore::TriangleMesh mesh = mdfuzz::decode_mesh(in);
  const mdcore::DeformProblem problem = mdfuzz::decode_problem(in, mesh);
  ASSERT_EQ(problem.faceLabel.size() + 1, static_cast<size_t>(problem.faces.rows()));
  mdcore::MaterialDeformer deformer;
  const mdcore::Report r = deformer.prepare(problem);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("inconsistent sizes"), std::string::npos) << r.error;
  // The same bug, found again by a fuzzer process started before the fix: a mutated torus with
  // 72 labels for 73 faces.
  const std::vector<uint8_t> again =
    bytes_of("ffffffffffffffffbbbbbbbbbbbabbbbbbbbbbbbbbbbbbbbbbbb3bbbbbbbbbbbbbbbbbbbfafafafafa7afafa03fcf1f7"
             "ff1d1dd91ce2e2e203ff8e8e8e498e8e8e8e8e8effffffbbbbbbbbbbbb03020101020002020100005503020101020002"
             "0000020001010101019501000101010101010001bbbbbbbb01010101010001016e01010100");
  EXPECT_EQ(mdfuzz::run_case(again), "");
  // And by the 60 s CI run of the commit before the fix, within a second: a point soup with an
  // index past the points and one label too few; the out-of-range-index message read past the end.
  const std::vector<uint8_t> ci =
    bytes_of("0406000000000000000200020200020200050002060102030204030102010204050601ffffffff030504060002020202"
             "0300010203550000400100ff020304050200010102000200000288111111111111111111111111111111111111111111"
             "1111111111111111111111118800000000000288880000000001");
  EXPECT_EQ(mdfuzz::run_case(ci), "");
}

// Finding 3 (the 60 s CI fuzz run, a contract violation): two triangles, one anchor, bending
// stiffness DBL_MAX on their shared edge. Valid (finite, > 0), but the Laplacian's diagonal sum
// overflowed to inf and prepare() returned a weight of -inf with an ok report. Fix: the weight
// and position systems divide each stiffness field by its largest value (the solutions do not
// change when a field is scaled).
TEST(FuzzRegressions, HugeStiffnessGivesFiniteWeights)
{
  const std::vector<uint8_t> bytes =
    bytes_of("00e400fe7800550f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0f0000e3e3e3e3e3e3"
             "e11c1c1c3d1c1c1c1c02");
  EXPECT_EQ(mdfuzz::run_case(bytes), "");
  mdfuzz::ByteReader in(bytes.data(), bytes.size());
  const mdcore::TriangleMesh mesh = mdfuzz::decode_mesh(in);
  const mdcore::DeformProblem problem = mdfuzz::decode_problem(in, mesh);
  ASSERT_EQ(problem.bending.size(), 1);
  ASSERT_EQ(problem.bending[0], std::numeric_limits<double>::max());
  mdcore::MaterialDeformer deformer;
  ASSERT_TRUE(deformer.prepare(problem).ok);
  // One anchor: its weight is 1 on every face.
  EXPECT_TRUE(deformer.weights().isApproxToConstant(1.0, 1e-12)) << deformer.weights();
}

// Scaling every stiffness field by the same factor changes neither weights nor positions, up to
// the largest doubles (the normalization of finding 3 must not change ordinary results).
TEST(FuzzRegressions, StiffnessScaleInvariance)
{
  const mdcore::TriangleMesh tube = mdcore::make_tube(4.0, Eigen::VectorXd::Constant(11, 1.0), 12, 10, false);
  mdcore::DeformProblem base;
  base.rest = tube.V;
  base.faces = tube.F;
  base.duals = mdcore::dual_edges(tube.F, static_cast<int>(tube.V.rows()));
  const Eigen::Index m = tube.F.rows();
  base.shear = Eigen::VectorXd::LinSpaced(m, 0.2, 3.0);
  base.bending = Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(base.duals.size()), 0.1, 2.0);
  base.anchorOfFace = Eigen::VectorXi::Constant(m, -1);
  base.anchorOfFace.head(24).setConstant(0);
  base.anchorOfFace.tail(24).setConstant(1);
  base.numAnchors = 2;
  base.pinned = { 1, 0 };
  std::vector<mdcore::AnchorTransform> transforms(2);
  transforms[1].axis = Eigen::Vector3d(1, 0, 0);
  transforms[1].angleDegrees = 60.0;
  transforms[1].scale = 1.3;
  mdcore::Points reference;
  mdcore::Weights referenceW;
  for (const double factor : { 1.0, 1e-150, 1e150, 1e300, std::numeric_limits<double>::max() / 4.0 })
  {
    mdcore::DeformProblem P = base;
    P.shear *= factor;
    P.bending *= factor;
    mdcore::MaterialDeformer deformer;
    ASSERT_TRUE(deformer.prepare(P).ok) << factor;
    mdcore::Points out;
    ASSERT_TRUE(deformer.deform(transforms, out).ok) << factor;
    if (factor == 1.0)
    {
      reference = out;
      referenceW = deformer.weights();
      continue;
    }
    EXPECT_LT((deformer.weights() - referenceW).cwiseAbs().maxCoeff(), 1e-12) << factor;
    EXPECT_LT((out - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff(), 1e-12) << factor;
  }
}

// Finding 4 (the 60 s CI fuzz run, a contract violation): a strip of 7 faces, the last one
// (3, 4, 4) of zero area, so point 4 is carried by its nearest face of positive area. The second
// deform() translates the pinned anchor 0 by 9.4e185: the solved points stay finite, but the carried point's
// face similarity squares the deformed edges (normal of length sqrt(2 area)) and overflowed to
// NaN with an ok report. Fix: deform() checks the carried points as well as the solved ones.
TEST(FuzzRegressions, HugeTranslationOfACarriedPointFailsInsteadOfReturningNaN)
{
  const std::vector<uint8_t> bytes =
    bytes_of("7ea3c8254a6f94b9163b6085aacf2c51769bc01d42678cb10e32587da2c724496e93b815496e93b8153a5f84a9ce2b50"
             "759abf1c668bb00d32a6f132587da2c724496e93b815496e93b8153a5f84a9ce2b50759abf1c668bb00d32577ca1c623"
             "0101020102000001");
  EXPECT_EQ(mdfuzz::run_case(bytes), "");
  mdfuzz::ByteReader in(bytes.data(), bytes.size());
  const mdcore::TriangleMesh mesh = mdfuzz::decode_mesh(in);
  const mdcore::DeformProblem problem = mdfuzz::decode_problem(in, mesh);
  mdcore::MaterialDeformer deformer;
  ASSERT_TRUE(deformer.prepare(problem).ok);
  ASSERT_EQ(in.below(2), 1); // two deform() calls
  mdcore::Points out;
  const std::vector<mdcore::AnchorTransform> first = mdfuzz::decode_transforms(in, problem.numAnchors);
  ASSERT_TRUE(deformer.deform(first, out, mdfuzz::decode_axes(in)).ok);
  EXPECT_TRUE(out.allFinite());
  const std::vector<mdcore::AnchorTransform> second = mdfuzz::decode_transforms(in, problem.numAnchors);
  ASSERT_GT(std::abs(second[0].translation.z()), 1e185);
  const mdcore::Report r = deformer.deform(second, out, mdfuzz::decode_axes(in));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("point 4 is not finite"), std::string::npos) << r.error;
}
