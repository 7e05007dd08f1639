// MaterialDeformer against an independent dense implementation written straight from
// docs/method.md (Notation, Step 1, Log-domain blending, Step 2): brute-force dual graph,
// dense Laplacian for step 1, and step 2 as a dense least-squares problem built from its
// residuals sqrt(psi_i) (E~_i E_i^+ - T_i E_i E_i^+), pinned points eliminated, and the free
// translation fixed by a Lagrange multiplier on the lowest-numbered anchor's centroid.
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <map>

using namespace mdtest;

namespace
{
using FacePair = std::pair<int, int>;

struct Reference
{
  Eigen::MatrixXd W; // #F by k
  Points X;          // #V by 3
};

// Every pair of faces sharing two points: the dual edges, found without the core.
std::vector<FacePair> brute_force_face_pairs(const Faces& F)
{
  std::vector<FacePair> pairs;
  for (int i = 0; i < F.rows(); ++i)
  {
    for (int j = i + 1; j < F.rows(); ++j)
    {
      int shared = 0;
      for (int a = 0; a < 3; ++a)
      {
        for (int b = 0; b < 3; ++b)
        {
          shared += F(i, a) == F(j, b) ? 1 : 0;
        }
      }
      if (shared == 2)
      {
        pairs.emplace_back(i, j);
      }
    }
  }
  return pairs;
}

// s R(axis, angle) from a log scale and a rotation vector, with Eigen's AngleAxis (not the
// core's Rodrigues).
Eigen::Matrix3d matrix_from_log(double logScale, const Eigen::Vector3d& rotation)
{
  const double angle = rotation.norm();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (angle > 0.0)
  {
    R = Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix();
  }
  return std::exp(logScale) * R;
}

Eigen::Vector3d rotation_vector(const AnchorTransform& t)
{
  if (t.axis.norm() == 0.0)
  {
    return Eigen::Vector3d::Zero();
  }
  return t.axis.normalized() * (t.angleDegrees * M_PI / 180.0);
}

Reference reference_deform(const Points& rest,
  const Faces& F,
  const Eigen::VectorXd& psi,
  const std::map<FacePair, double>& phi,
  const Eigen::VectorXi& anchor,
  int k,
  const std::vector<char>& pinned,
  const std::vector<AnchorTransform>& transforms,
  const std::vector<char>& fixedAtRest = {})
{
  const int n = static_cast<int>(rest.rows());
  const int m = static_cast<int>(F.rows());
  Reference ref;

  // ---- step 1: min sum phi_ij ||w_i - w_j||^2 with w = e_a on anchor faces.
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, m);
  for (const auto& [pair, w] : phi)
  {
    const int i = pair.first, j = pair.second;
    if (anchor[i] >= 0 && anchor[j] >= 0)
    {
      continue;
    }
    L(i, i) += w;
    L(j, j) += w;
    L(i, j) -= w;
    L(j, i) -= w;
  }
  std::vector<int> freeFaces, anchorFaces;
  for (int f = 0; f < m; ++f)
  {
    (anchor[f] >= 0 ? anchorFaces : freeFaces).push_back(f);
  }
  const int nf = static_cast<int>(freeFaces.size()), na = static_cast<int>(anchorFaces.size());
  Eigen::MatrixXd Lff(nf, nf), Lfa(nf, na), Wa = Eigen::MatrixXd::Zero(na, k);
  for (int r = 0; r < nf; ++r)
  {
    for (int c = 0; c < nf; ++c)
    {
      Lff(r, c) = L(freeFaces[r], freeFaces[c]);
    }
    for (int c = 0; c < na; ++c)
    {
      Lfa(r, c) = L(freeFaces[r], anchorFaces[c]);
    }
  }
  for (int c = 0; c < na; ++c)
  {
    Wa(c, anchor[anchorFaces[c]]) = 1.0;
  }
  const Eigen::MatrixXd Wf = Lff.ldlt().solve(-Lfa * Wa);
  ref.W = Eigen::MatrixXd::Zero(m, k);
  for (int r = 0; r < nf; ++r)
  {
    ref.W.row(freeFaces[r]) = Wf.row(r);
  }
  for (int c = 0; c < na; ++c)
  {
    ref.W.row(anchorFaces[c]) = Wa.row(c);
  }

  // ---- face transforms: T_i = exp(sum_a w_a log T_a)
  std::vector<Eigen::Matrix3d> T(m);
  for (int f = 0; f < m; ++f)
  {
    double logScale = 0.0;
    Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
    for (int a = 0; a < k; ++a)
    {
      logScale += ref.W(f, a) * std::log(transforms[a].scale);
      rotation += ref.W(f, a) * rotation_vector(transforms[a]);
    }
    T[f] = matrix_from_log(logScale, rotation);
  }

  // ---- step 2: residuals, affine in the 3n unknowns z[3 p + r].
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(9 * m, 3 * n);
  Eigen::VectorXd b(9 * m);
  for (int f = 0; f < m; ++f)
  {
    Eigen::Matrix<double, 3, 2> E;
    E.col(0) = (rest.row(F(f, 1)) - rest.row(F(f, 0))).transpose();
    E.col(1) = (rest.row(F(f, 2)) - rest.row(F(f, 0))).transpose();
    const Eigen::Matrix<double, 2, 3> Eplus = (E.transpose() * E).inverse() * E.transpose();
    const double w = std::sqrt(psi[f]);
    const Eigen::Matrix3d target = T[f] * E * Eplus;
    b.segment<9>(9 * f) = w * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(target.data());
    // Linear part: E~ E^+ for a unit coordinate of one of the face's points.
    for (int l = 0; l < 3; ++l)
    {
      for (int r = 0; r < 3; ++r)
      {
        Eigen::Matrix3d x = Eigen::Matrix3d::Zero(); // columns: the face's three points
        x(r, l) = 1.0;
        Eigen::Matrix<double, 3, 2> Et;
        Et.col(0) = x.col(1) - x.col(0);
        Et.col(1) = x.col(2) - x.col(0);
        const Eigen::Matrix3d M = Et * Eplus;
        A.block<9, 1>(9 * f, 3 * F(f, l) + r) += w * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(M.data());
      }
    }
  }

  // Pinned targets: c_a + t_a + T_a (x - c_a), averaged over the pinned anchors of a point.
  std::vector<Eigen::Vector3d> targetSum(n, Eigen::Vector3d::Zero());
  std::vector<int> targetCount(n, 0);
  bool anyPinned = false;
  for (int a = 0; a < k; ++a)
  {
    if (!pinned[a])
    {
      continue;
    }
    anyPinned = true;
    const std::vector<int> pts = anchor_points(F, anchor, a);
    const Eigen::Vector3d c = centroid(rest, pts);
    const Eigen::Matrix3d Ta = matrix_from_log(std::log(transforms[a].scale), rotation_vector(transforms[a]));
    for (int p : pts)
    {
      targetSum[p] += c + transforms[a].translation + Ta * (rest.row(p).transpose() - c);
      ++targetCount[p];
    }
  }
  // Points fixed at their rest positions (region boundary, points of no face): over any target.
  for (int p = 0; p < static_cast<int>(fixedAtRest.size()); ++p)
  {
    if (fixedAtRest[p])
    {
      targetSum[p] = rest.row(p).transpose();
      targetCount[p] = 1;
      anyPinned = true;
    }
  }
  std::vector<int> column(3 * n, -1);
  std::vector<int> freeColumns;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(3 * n);
  for (int p = 0; p < n; ++p)
  {
    for (int r = 0; r < 3; ++r)
    {
      if (targetCount[p] > 0)
      {
        z[3 * p + r] = targetSum[p][r] / targetCount[p];
      }
      else
      {
        column[3 * p + r] = static_cast<int>(freeColumns.size());
        freeColumns.push_back(3 * p + r);
      }
    }
  }
  const int nu = static_cast<int>(freeColumns.size());
  Eigen::MatrixXd Af(9 * m, nu);
  for (int c = 0; c < nu; ++c)
  {
    Af.col(c) = A.col(freeColumns[c]);
  }
  const Eigen::VectorXd bf = b - A * z; // z holds only the pinned values here
  Eigen::VectorXd zf;
  if (anyPinned)
  {
    zf = Af.colPivHouseholderQr().solve(bf);
  }
  else
  {
    // Gauge: the centroid of anchor 0's points stays at its rest centroid.
    const std::vector<int> pts = anchor_points(F, anchor, 0);
    const Eigen::Vector3d c0 = centroid(rest, pts);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3, nu);
    for (int p : pts)
    {
      for (int r = 0; r < 3; ++r)
      {
        C(r, column[3 * p + r]) += 1.0 / static_cast<double>(pts.size());
      }
    }
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nu + 3, nu + 3);
    K.topLeftCorner(nu, nu) = Af.transpose() * Af;
    K.topRightCorner(nu, 3) = C.transpose();
    K.bottomLeftCorner(3, nu) = C;
    Eigen::VectorXd rhs(nu + 3);
    rhs << Af.transpose() * bf, c0;
    zf = K.fullPivLu().solve(rhs).head(nu);
  }
  for (int c = 0; c < nu; ++c)
  {
    z[freeColumns[c]] = zf[c];
  }
  ref.X.resize(n, 3);
  for (int p = 0; p < n; ++p)
  {
    ref.X.row(p) = z.segment<3>(3 * p).transpose();
  }
  return ref;
}

/// The region of interest by its definition (docs/method.md, Region of interest): the reference on the
/// sub-mesh of the region's faces (its dual pairs, its anchor faces), with the region's
/// boundary points (also on faces outside it) and the points of no region face fixed at rest.
Reference reference_deform_region(const Points& rest,
  const Faces& F,
  const Eigen::VectorXd& psi,
  const std::map<FacePair, double>& phi,
  const Eigen::VectorXi& anchor,
  int k,
  const std::vector<char>& pinned,
  const std::vector<AnchorTransform>& transforms,
  const std::vector<char>& region)
{
  const int n = static_cast<int>(rest.rows()), m = static_cast<int>(F.rows());
  std::vector<int> sub(m, -1), faceOf;
  std::vector<char> inRegion(n, 0), outside(n, 0);
  for (int f = 0; f < m; ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      (region[f] ? inRegion : outside)[F(f, c)] = 1;
    }
    if (region[f])
    {
      sub[f] = static_cast<int>(faceOf.size());
      faceOf.push_back(f);
    }
  }
  const int ms = static_cast<int>(faceOf.size());
  Faces Fs(ms, 3);
  Eigen::VectorXd psis(ms);
  Eigen::VectorXi anchors(ms);
  for (int i = 0; i < ms; ++i)
  {
    Fs.row(i) = F.row(faceOf[i]);
    psis[i] = psi[faceOf[i]];
    anchors[i] = anchor[faceOf[i]];
  }
  std::map<FacePair, double> phis;
  for (const auto& [pair, w] : phi)
  {
    if (sub[pair.first] >= 0 && sub[pair.second] >= 0)
    {
      phis[{ sub[pair.first], sub[pair.second] }] = w;
    }
  }
  std::vector<char> fixed(n, 0);
  for (int p = 0; p < n; ++p)
  {
    fixed[p] = !inRegion[p] || outside[p];
  }
  const Reference r = reference_deform(rest, Fs, psis, phis, anchors, k, pinned, transforms, fixed);
  Reference out;
  out.X = r.X;
  out.W = Eigen::MatrixXd::Zero(m, k);
  for (int i = 0; i < ms; ++i)
  {
    out.W.row(faceOf[i]) = r.W.row(i);
  }
  return out;
}

struct Case
{
  std::string name;
  TriangleMesh mesh;
  Eigen::VectorXi anchor;
  int k = 3;
};

std::vector<Case> cases()
{
  std::vector<Case> all;
  std::mt19937 rng(1234);
  {
    Case c{ "box 3x2x2", make_box(3, 2, 2, 3, 2, 2), {}, 3 };
    c.anchor = anchors_where(c.mesh,
      { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
        [](const Eigen::RowVector3d& x) { return x.x() == 3.0; },
        [](const Eigen::RowVector3d& x) { return x.z() == 2.0 && x.x() >= 1.0 && x.x() <= 2.0 && x.y() <= 1.0; } });
    all.push_back(c);
  }
  {
    // A random-ish capped tube: random ring radii and jittered points.
    const int nAround = 7, nAlong = 5;
    Case c{
      "jittered capped tube", make_tube(4.0, random_vector(rng, nAlong + 1, 0.7, 1.3), nAround, nAlong, true), {}, 3
    };
    std::uniform_real_distribution<double> jitter(-0.08, 0.08);
    for (Eigen::Index p = 0; p < c.mesh.V.rows(); ++p)
    {
      for (int r = 0; r < 3; ++r)
      {
        c.mesh.V(p, r) += jitter(rng);
      }
    }
    const int side = 2 * nAround * nAlong;
    c.anchor = Eigen::VectorXi::Constant(c.mesh.F.rows(), -1);
    for (int j = 0; j < nAround; ++j)
    {
      c.anchor[side + 2 * j] = 0;     // cap at x = 0
      c.anchor[side + 2 * j + 1] = 1; // cap at x = length
    }
    for (int f = 2 * nAround * 2; f < 2 * nAround * 2 + 4; ++f)
    {
      c.anchor[f] = 2; // two quads on the side, mid-way
    }
    all.push_back(c);
  }
  {
    // Open tube (boundary edges in the dual graph and free boundary points), anchors = end rings.
    const int nAround = 6, nAlong = 6;
    Case c{ "open tube", make_tube(5.0, random_vector(rng, nAlong + 1, 0.8, 1.2), nAround, nAlong, false), {}, 2 };
    c.anchor = Eigen::VectorXi::Constant(c.mesh.F.rows(), -1);
    for (int f = 0; f < 2 * nAround; ++f)
    {
      c.anchor[f] = 0;
      c.anchor[2 * nAround * (nAlong - 1) + f] = 1;
    }
    all.push_back(c);
  }
  {
    // Box with a fin of two triangles on a top edge: a non-manifold edge with 3 faces.
    Case c{ "box with a non-manifold fin", make_box(3, 2, 2, 3, 2, 2), {}, 2 };
    int a = -1, bb = -1;
    for (Eigen::Index p = 0; p < c.mesh.V.rows(); ++p)
    {
      const Eigen::RowVector3d x = c.mesh.V.row(p);
      if (x == Eigen::RowVector3d(1, 1, 2))
      {
        a = static_cast<int>(p);
      }
      if (x == Eigen::RowVector3d(2, 1, 2))
      {
        bb = static_cast<int>(p);
      }
    }
    EXPECT_GE(a, 0);
    EXPECT_GE(bb, 0);
    const int n = static_cast<int>(c.mesh.V.rows());
    c.mesh.V.conservativeResize(n + 2, 3);
    c.mesh.V.row(n) = Eigen::RowVector3d(1.1, 1.2, 2.9);
    c.mesh.V.row(n + 1) = Eigen::RowVector3d(2.0, 0.9, 3.1);
    const int m = static_cast<int>(c.mesh.F.rows());
    c.mesh.F.conservativeResize(m + 2, 3);
    c.mesh.F.row(m) = Eigen::RowVector3i(a, bb, n);
    c.mesh.F.row(m + 1) = Eigen::RowVector3i(bb, n + 1, n);
    c.anchor = anchors_where(c.mesh,
      { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
        [](const Eigen::RowVector3d& x) { return x.x() == 3.0; } });
    all.push_back(c);
  }
  return all;
}
} // namespace

TEST(Reference, MaterialDeformerMatchesDenseImplementation)
{
  std::mt19937 rng(99);
  int compared = 0;
  for (const Case& c : cases())
  {
    SCOPED_TRACE(c.name);
    const int m = static_cast<int>(c.mesh.F.rows());
    for (int a = 0; a < c.k; ++a)
    {
      ASSERT_GT((c.anchor.array() == a).count(), 0) << "anchor " << a;
    }
    // The dual graph, found twice.
    const std::vector<FacePair> pairs = brute_force_face_pairs(c.mesh.F);
    const auto duals = dual_edges(c.mesh.F, static_cast<int>(c.mesh.V.rows()));
    ASSERT_EQ(pairs.size(), duals.size());
    std::vector<std::vector<char>> pinPatterns = {
      { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 1, 0 }, { 0, 0, 1 }, { 1, 1, 1 }
    };
    for (int trial = 0; trial < 2; ++trial)
    {
      const Eigen::VectorXd psi = random_vector(rng, m, 0.1, 10.0);
      std::map<FacePair, double> phi;
      for (const FacePair& p : pairs)
      {
        phi[p] = std::uniform_real_distribution<double>(0.1, 10.0)(rng);
      }
      Eigen::VectorXd bending(static_cast<Eigen::Index>(duals.size()));
      for (size_t e = 0; e < duals.size(); ++e)
      {
        auto it = phi.find({ duals[e].face[0], duals[e].face[1] });
        ASSERT_NE(it, phi.end()) << "dual edge " << e << " is not a face pair sharing an edge";
        bending[static_cast<Eigen::Index>(e)] = it->second;
      }
      for (const auto& pattern : pinPatterns)
      {
        std::vector<char> pinned(pattern.begin(), pattern.begin() + c.k);
        SCOPED_TRACE(::testing::Message() << "trial " << trial << " pinned " << int(pinned[0]) << int(pinned[1])
                                          << (c.k > 2 ? int(pinned[2]) : -1));
        MaterialDeformer deformer;
        const Report prep = deformer.prepare(make_problem(c.mesh, c.anchor, c.k, pinned, psi, bending));
        ASSERT_TRUE(prep.ok) << prep.error;
        EXPECT_TRUE(prep.warnings.empty()) << joined(prep.warnings);
        for (int draw = 0; draw < 3; ++draw)
        {
          std::vector<AnchorTransform> T(c.k);
          for (auto& t : T)
          {
            t = random_transform(rng);
          }
          Points X;
          const Report r = deformer.deform(T, X);
          ASSERT_TRUE(r.ok) << r.error;
          const Reference ref = reference_deform(c.mesh.V, c.mesh.F, psi, phi, c.anchor, c.k, pinned, T);
          EXPECT_LT((deformer.weights() - ref.W).cwiseAbs().maxCoeff(), 1e-10);
          const double scale = diagonal(c.mesh.V);
          EXPECT_LT(max_abs_diff(X, ref.X) / scale, 1e-9);
          // The comparison is not vacuous: the deformation moves the mesh.
          EXPECT_GT(max_abs_diff(ref.X, c.mesh.V) / scale, 1e-2);
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * 3 * (6 + 6 + 6 + 6));
}

// The region of interest against its definition (reference on the region's sub-mesh with the
// boundary fixed). Regions: a slab that leaves out the far end (so the anchor there is
// ignored) and a half that cuts through the anchors.
TEST(Reference, RegionOfInterestMatchesDenseImplementation)
{
  std::mt19937 rng(101);
  int compared = 0;
  for (const Case& c : cases())
  {
    SCOPED_TRACE(c.name);
    const int m = static_cast<int>(c.mesh.F.rows());
    const std::vector<FacePair> pairs = brute_force_face_pairs(c.mesh.F);
    const auto duals = dual_edges(c.mesh.F, static_cast<int>(c.mesh.V.rows()));
    const Eigen::Vector3d lo = c.mesh.V.colwise().minCoeff(), hi = c.mesh.V.colwise().maxCoeff();
    for (int regionKind = 0; regionKind < 2; ++regionKind)
    {
      std::vector<char> region(m, 0);
      for (int f = 0; f < m; ++f)
      {
        const Eigen::RowVector3d x =
          (c.mesh.V.row(c.mesh.F(f, 0)) + c.mesh.V.row(c.mesh.F(f, 1)) + c.mesh.V.row(c.mesh.F(f, 2))) / 3.0;
        region[f] = regionKind == 0 ? x.x() < lo.x() + 0.7 * (hi.x() - lo.x()) : x.y() < 0.5 * (lo.y() + hi.y());
      }
      const Eigen::VectorXd psi = random_vector(rng, m, 0.1, 10.0);
      std::map<FacePair, double> phi;
      for (const FacePair& p : pairs)
      {
        phi[p] = std::uniform_real_distribution<double>(0.1, 10.0)(rng);
      }
      Eigen::VectorXd bending(static_cast<Eigen::Index>(duals.size()));
      for (size_t e = 0; e < duals.size(); ++e)
      {
        bending[static_cast<Eigen::Index>(e)] = phi.at({ duals[e].face[0], duals[e].face[1] });
      }
      for (const std::vector<char>& pattern : { std::vector<char>{ 0, 0, 0 }, std::vector<char>{ 1, 0, 1 } })
      {
        std::vector<char> pinned(pattern.begin(), pattern.begin() + c.k);
        SCOPED_TRACE(::testing::Message() << "region " << regionKind << " pinned " << int(pinned[0]));
        DeformProblem problem = make_problem(c.mesh, c.anchor, c.k, pinned, psi, bending);
        problem.region = region;
        MaterialDeformer deformer;
        const Report prep = deformer.prepare(problem);
        ASSERT_TRUE(prep.ok) << prep.error;
        std::vector<AnchorTransform> T(c.k);
        for (auto& t : T)
        {
          t = random_transform(rng);
        }
        Points X;
        ASSERT_TRUE(deformer.deform(T, X).ok);
        const Reference ref = reference_deform_region(c.mesh.V, c.mesh.F, psi, phi, c.anchor, c.k, pinned, T, region);
        EXPECT_LT((deformer.weights() - ref.W).cwiseAbs().maxCoeff(), 1e-10);
        const double scale = diagonal(c.mesh.V);
        EXPECT_LT(max_abs_diff(X, ref.X) / scale, 1e-9);
        EXPECT_GT(max_abs_diff(ref.X, c.mesh.V) / scale, 1e-2);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 4 * 2 * 2);
}
