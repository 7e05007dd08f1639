// Drag (positional constraint) solver, docs/method.md, Drag: the paper's Fig. 5/6 bends, the
// Fig. 7 functional comparison, the Fig. 9 solver agreement, the functionals' definitions,
// the axis rule, caching (no refactorization), determinism, validation, and each of its steps.
#include "DragSolver.h"
#include "DragSolverSteps.h"
#include "LearnStiffness.h"
#include "TestHelpers.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <limits>

using namespace mdtest;

namespace
{
constexpr double Deg = M_PI / 180.0;

// The paper's bar: 10 x 1 x 1, 40 x 4 x 4 cells (1344 faces); anchor 0 the x = 0 end cap
// (pinned at rest), anchor 1 the x = 10 end cap (the drag anchor, pinned). psiBase, psiTip:
// shear of the faces in the half x < 5 and x > 5; bending from shear (rule 3 of
// docs/method.md, Stiffness rules, applied to the shear).
struct Bar
{
  static constexpr double L = 10.0;
  TriangleMesh mesh = make_box(L, 1, 1, 40, 4, 4);
  Eigen::VectorXi anchor;
  MaterialDeformer deformer;
  explicit Bar(double psiBase = 1.0, double psiTip = 1.0)
  {
    this->anchor = anchors_where(this->mesh,
      { [](const Eigen::RowVector3d& x) { return x.x() == 0.0; },
        [](const Eigen::RowVector3d& x) { return x.x() == L; } });
    Eigen::VectorXd psi(this->mesh.F.rows());
    for (Eigen::Index f = 0; f < psi.size(); ++f)
    {
      const double x = (this->mesh.V(this->mesh.F(f, 0), 0) + this->mesh.V(this->mesh.F(f, 1), 0) +
                         this->mesh.V(this->mesh.F(f, 2), 0)) /
                       3.0;
      psi[f] = x < L / 2 ? psiBase : psiTip;
    }
    const auto duals = dual_edges(this->mesh.F, static_cast<int>(this->mesh.V.rows()));
    const Report r =
      this->deformer.prepare(make_problem(this->mesh, this->anchor, 2, { 1, 1 }, psi, bending_from_faces(duals, psi)));
    EXPECT_TRUE(r.ok) << r.error;
  }
  Eigen::Vector3d tip() const { return this->deformer.anchorCentroids()[1]; }
  /// Target of a pull that moves the tip along the arc of angle beta (degrees) about the
  /// pinned end's centroid, in the xy plane.
  Eigen::Vector3d arc(double beta) const
  {
    const Eigen::Vector3d p = this->deformer.anchorCentroids()[0];
    return p + Eigen::AngleAxisd(beta * Deg, Eigen::Vector3d::UnitZ()) * (this->tip() - p);
  }
};

DragOptions options_for(const Eigen::Vector3d& target, int term, AngleSolver solver = AngleSolver::Parabolic)
{
  DragOptions o;
  o.dragAnchor = 1;
  o.target = target;
  o.functional.setZero();
  o.functional[term] = 1.0;
  o.solver = solver;
  return o;
}

struct Drag
{
  DragResult result;
  Report report;
  double zDegrees = 0.0; ///< the drag anchor's rotation about +z, degrees
};

Drag run(MaterialDeformer& deformer, const DragOptions& o, DragSolver* solver = nullptr)
{
  Drag d;
  DragSolver local;
  d.report = (solver ? *solver : local).solve(deformer, std::vector<AnchorTransform>(2), o, d.result);
  EXPECT_TRUE(d.report.ok) << d.report.error;
  d.zDegrees = d.result.rotationVector.z() / Deg;
  return d;
}
} // namespace

// Fig. 5: pulling the free end along an arc of angle beta about the pinned end bends the bar
// the way of the pull; the end turns by about twice the chord angle (a circular arc turns by
// 2 beta over a chord at beta), less for Area, which also pays for the stretch.
TEST(DragSolver, Fig5ArcPullBendsTheWayOfThePull)
{
  Bar bar;
  for (const double beta : { 30.0, -30.0 })
  {
    for (int t = 0; t < 4; ++t)
    {
      const Drag d = run(bar.deformer, options_for(bar.arc(beta), t));
      std::printf("Fig5 beta %+.0f %-6s theta_z %8.3f deg (%.2f beta), %d evaluations, energy %.4g\n",
        beta,
        drag_term_name(t),
        d.zDegrees,
        d.zDegrees / beta,
        d.result.evaluations,
        d.result.energy);
      // The rotation is about the Auto axis, here -z or +z; the target is reached exactly.
      EXPECT_NEAR(std::abs(d.result.axis.z()), 1.0, 1e-12);
      const Eigen::Vector3d reached = centroid(d.result.positions, anchor_points(bar.mesh.F, bar.anchor, 1));
      EXPECT_LT((reached - bar.arc(beta)).norm(), 1e-9);
      EXPECT_GT(d.zDegrees / beta, 0.0) << drag_term_name(t) << ": rotation against the pull";
      if (t == DragVolume)
      {
        continue; // (V - V')^2 has two zeros here (about 41 and 127 degrees): see Fig9
      }
      EXPECT_GT(d.zDegrees / beta, t == DragArea ? 1.0 : 1.5) << drag_term_name(t);
      EXPECT_LT(d.zDegrees / beta, t == DragArea ? 1.6 : 2.2) << drag_term_name(t);
    }
  }
}

// Fig. 6: with half the bar ten times stiffer the bend moves to the soft half. A stiff base
// half stays straight, so the soft tip half must turn more to reach the target (4 beta for a
// straight half + arc, small angles); a stiff tip half is carried rigidly (4/3 beta).
TEST(DragSolver, Fig6StiffHalfMovesTheBend)
{
  Bar uniform, stiffBase(10.0, 1.0), stiffTip(1.0, 10.0);
  const double beta = 30.0;
  for (const int t : { int(DragArea), int(DragShape), int(DragAngle) })
  {
    const double u = run(uniform.deformer, options_for(uniform.arc(beta), t)).zDegrees;
    const double b = run(stiffBase.deformer, options_for(stiffBase.arc(beta), t)).zDegrees;
    const double s = run(stiffTip.deformer, options_for(stiffTip.arc(beta), t)).zDegrees;
    std::printf(
      "Fig6 %-6s theta_z uniform %.3f, stiff base half %.3f, stiff tip half %.3f deg\n", drag_term_name(t), u, b, s);
    EXPECT_GT(b, 1.2 * u) << drag_term_name(t);
    EXPECT_LT(s, 0.85 * u) << drag_term_name(t);
    EXPECT_GT(s, 0.0) << drag_term_name(t);
  }
}

// Fig. 7: one push (the end moved back by 3 and sideways by 2; the bar is 10 long), four
// functionals. Area bends the bar to keep its length; Angle lets it collapse: a shortened
// straight bar keeps every dihedral angle, so it turns the end much less; Volume turns
// further than Area (to make up the volume the push removes).
TEST(DragSolver, Fig7FunctionalsOnTheSamePush)
{
  Bar bar;
  const Eigen::Vector3d target = bar.tip() + Eigen::Vector3d(-3.0, 2.0, 0.0);
  double theta[4];
  for (int t = 0; t < 4; ++t)
  {
    const Drag d = run(bar.deformer, options_for(target, t, AngleSolver::BruteForce));
    theta[t] = d.zDegrees;
    const Eigen::Vector4d all = DragSolver().terms(bar.deformer, d.result.positions);
    std::printf("Fig7 %-6s theta_z %8.3f deg; terms there: area %.4g volume %.4g shape %.4g angle %.4g\n",
      drag_term_name(t),
      theta[t],
      all[0],
      all[1],
      all[2],
      all[3]);
  }
  for (int t = 0; t < 4; ++t)
  {
    EXPECT_GT(theta[t], 0.0) << drag_term_name(t);
  }
  EXPECT_LT(theta[DragAngle], 0.6 * theta[DragArea]);
  EXPECT_GT(theta[DragVolume], theta[DragArea] + 5.0);
}

// Fig. 9: the fast solvers against brute force with 3600 samples: BinarySearch within 1
// degree, Parabolic within 5, each functional, two pulls. On the arc pull Volume has two exact
// zeros (about 41 and 127 degrees) and no unique minimizer; there every solver must reach a
// volume-preserving angle instead.
TEST(DragSolver, Fig9SolversAgreeWithBruteForce)
{
  Bar bar;
  struct Pull
  {
    const char* name;
    Eigen::Vector3d target;
  };
  const Pull pulls[2] = { { "sideways 3, back 2", bar.tip() + Eigen::Vector3d(-2.0, 3.0, 0.0) },
    { "arc 30 deg", bar.arc(30.0) } };
  for (const Pull& pull : pulls)
  {
    for (int t = 0; t < 4; ++t)
    {
      DragOptions o = options_for(pull.target, t, AngleSolver::BruteForce);
      o.bruteForceSamples = 3600;
      const Drag brute = run(bar.deformer, o);
      o.solver = AngleSolver::BinarySearch;
      const Drag binary = run(bar.deformer, o);
      o.solver = AngleSolver::Parabolic;
      const Drag parabolic = run(bar.deformer, o);
      std::printf("Fig9 %-18s %-6s brute %8.3f deg (%d ev) | binary %8.3f (%+.3f, %d ev) | parabolic %8.3f "
                  "(%+.3f, %d ev)\n",
        pull.name,
        drag_term_name(t),
        brute.zDegrees,
        brute.result.evaluations,
        binary.zDegrees,
        binary.zDegrees - brute.zDegrees,
        binary.result.evaluations,
        parabolic.zDegrees,
        parabolic.zDegrees - brute.zDegrees,
        parabolic.result.evaluations);
      EXPECT_EQ(brute.result.evaluations, 3600);
      EXPECT_LE(binary.result.evaluations, 40);
      EXPECT_LE(parabolic.result.evaluations, 30);
      if (t == DragVolume && pull.target == pulls[1].target)
      {
        const double v = Bar::L; // rest volume of the L x 1 x 1 bar
        for (const Drag* d : { &brute, &binary, &parabolic })
        {
          EXPECT_LT(d->result.energy, 1e-6 * v * v);
        }
        continue;
      }
      EXPECT_LT(std::abs(binary.zDegrees - brute.zDegrees), 1.0) << drag_term_name(t);
      EXPECT_LT(std::abs(parabolic.zDegrees - brute.zDegrees), 5.0) << drag_term_name(t);
    }
  }
}

// The terms against their definitions: zero at rest and under a rigid motion; a uniform
// scale s about the apex (the rest points' mean) gives Σ (ψ A (1 − s²))², (V (1 − s³))²,
// Σ (ψ √3 |s − 1|)² and no angle change; a fold gives the dihedral angle's change.
TEST(DragSolver, TermsMatchTheirDefinitions)
{
  Bar bar(2.0, 0.5);
  DragSolver solver;
  const Points& V = bar.mesh.V;
  EXPECT_LT(solver.terms(bar.deformer, V).cwiseAbs().maxCoeff(), 1e-20);
  const Eigen::RowVector3d apex = V.colwise().mean();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Points rigid = ((V.rowwise() - apex) * R.transpose()).rowwise() + Eigen::RowVector3d(3, -1, 2);
  EXPECT_LT(solver.terms(bar.deformer, rigid).cwiseAbs().maxCoeff(), 1e-18);
  const double s = 1.3;
  const Points scaled = ((V.rowwise() - apex) * s).rowwise() + apex;
  const Eigen::Vector4d t = solver.terms(bar.deformer, scaled);
  double area = 0.0, shape = 0.0;
  const DeformProblem& P = bar.deformer.problem();
  for (Eigen::Index f = 0; f < P.faces.rows(); ++f)
  {
    const Eigen::Vector3d a = V.row(P.faces(f, 0)), b = V.row(P.faces(f, 1)), c = V.row(P.faces(f, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    area += std::pow(P.shear[f] * A * (1 - s * s), 2);
    shape += std::pow(P.shear[f], 2) * 3 * (s - 1) * (s - 1);
  }
  EXPECT_NEAR(t[DragArea], area, 1e-12 * area);
  EXPECT_NEAR(t[DragVolume], std::pow(Bar::L * (1 - s * s * s), 2), 1e-12 * 143.3);
  EXPECT_NEAR(t[DragShape], shape, 1e-10 * shape);
  EXPECT_LT(t[DragAngle], 1e-24);

  // Shape for a general deformation: the singular-value shortcut against the polar
  // decomposition of LearnStiffness (T = S Q, Sumner's fourth vertex).
  std::mt19937 rng(5);
  Points X = V + 0.05 * Points::Random(V.rows(), 3);
  double expect = 0.0;
  for (Eigen::Index f = 0; f < P.faces.rows(); ++f)
  {
    const auto frame = [&](const Points& Y)
    { return face_frame(Y.row(P.faces(f, 0)), Y.row(P.faces(f, 1)), Y.row(P.faces(f, 2))); };
    Eigen::Matrix3d S, Q;
    polar_decomposition(frame(X) * frame(V).inverse(), S, Q);
    expect += std::pow(P.shear[f] * (S - Eigen::Matrix3d::Identity()).norm(), 2);
  }
  EXPECT_NEAR(solver.terms(bar.deformer, X)[DragShape], expect, 1e-10 * expect);

  // Angle: a 2 x 1 grid folded along x = 1 by gamma; the one dual edge across the fold line
  // changes by gamma (the quads' diagonals stay flat); anchors away from the fold.
  TriangleMesh grid = make_grid(4, 1, 4, 1);
  const Eigen::VectorXi anchor = anchors_where(grid,
    { [](const Eigen::RowVector3d& x) { return x.x() <= 1.0; },
      [](const Eigen::RowVector3d& x) { return x.x() >= 3.0; } });
  MaterialDeformer flat;
  ASSERT_TRUE(flat.prepare(make_problem(grid, anchor, 2)).ok);
  const double gamma = 0.7;
  Points folded = grid.V;
  for (Eigen::Index p = 0; p < folded.rows(); ++p)
  {
    const double x = grid.V(p, 0);
    if (x > 2.0)
    {
      folded.row(p) = Eigen::RowVector3d(2.0 + (x - 2.0) * std::cos(gamma), grid.V(p, 1), (x - 2.0) * std::sin(gamma));
    }
  }
  EXPECT_NEAR(solver.terms(flat, folded)[DragAngle], gamma * gamma, 1e-14);
  // Folding the other way gives the same change with the opposite sign: the same term.
  for (Eigen::Index p = 0; p < folded.rows(); ++p)
  {
    folded(p, 2) = -folded(p, 2);
  }
  EXPECT_NEAR(solver.terms(flat, folded)[DragAngle], gamma * gamma, 1e-14);
}

// The Auto axis: n = (p − c) × (g − c) with p where the other pinned anchor is held (its
// translation counts); the fixed axis with a warning when collinear (not when g = c exactly: no drag yet); the
// mean of the points when no other anchor is pinned.
TEST(DragSolver, AutoAxisRule)
{
  Bar bar;
  std::vector<AnchorTransform> T(2);
  Eigen::Vector3d n;
  ASSERT_TRUE(DragSolver::auto_axis(bar.deformer, T, 1, bar.tip() + Eigen::Vector3d(0, 0, 2), n));
  EXPECT_LT((n - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12); // (-10,0,0) x (0,0,2) = (0,20,0)
  // The pinned end held elsewhere: p = c_0 + t_0.
  T[0].translation = Eigen::Vector3d(0, 10, 0); // p - c = (-10, 10, 0)
  ASSERT_TRUE(DragSolver::auto_axis(bar.deformer, T, 1, bar.tip() + Eigen::Vector3d(0, 0, 2), n));
  EXPECT_LT((n - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 1e-12);
  T[0].translation = Eigen::Vector3d(0, 4, 0); // p - c = (-10, 4, 0) = 2 (g - c)
  EXPECT_FALSE(DragSolver::auto_axis(bar.deformer, T, 1, bar.tip() + Eigen::Vector3d(-5, 2, 0), n));
  T[0].translation.setZero();
  EXPECT_FALSE(DragSolver::auto_axis(bar.deformer, T, 1, bar.tip() + Eigen::Vector3d(-3, 0, 0), n));
  EXPECT_FALSE(DragSolver::auto_axis(bar.deformer, T, 1, bar.tip(), n));

  // Collinear push: the fixed axis, with a warning that says so.
  DragOptions o = options_for(bar.tip() + Eigen::Vector3d(-3, 0, 0), DragArea);
  o.fixedAxis = Eigen::Vector3d(0, 0, 5);
  const Drag d = run(bar.deformer, o);
  ASSERT_EQ(d.report.warnings.size(), 1u);
  EXPECT_TRUE(contains(d.report.warnings[0], "collinear")) << d.report.warnings[0];
  EXPECT_EQ(d.result.axis, Eigen::Vector3d(0, 0, 1));
  std::printf("collinear push by 3: theta %.3f deg about the fixed axis z\n", d.result.angle / Deg);
  // The target exactly on the rest centroid (the GUI handle's start): the fixed axis, no warning.
  const Drag neutral = run(bar.deformer, options_for(bar.tip(), DragArea));
  EXPECT_TRUE(neutral.report.ok);
  EXPECT_TRUE(neutral.report.warnings.empty());
  EXPECT_NEAR(neutral.result.angle, 0.0, 1e-9);

  // Only the drag anchor pinned: p is the mean of the mesh's points (5, 0.5, 0.5).
  Bar single;
  ASSERT_TRUE(single.deformer.prepare(make_problem(single.mesh, single.anchor, 2, { 0, 1 })).ok);
  ASSERT_TRUE(DragSolver::auto_axis(single.deformer, T, 1, single.tip() + Eigen::Vector3d(0, 1, 0), n));
  EXPECT_LT((n - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12); // (-5,0,0) x (0,1,0) = (0,0,-5)
}

// Every evaluation is one blend + back-substitution on the existing factor.
TEST(DragSolver, NoRefactorizationAndOneSolvePerEvaluation)
{
  Bar bar;
  DragSolver solver;
  const int factorizations = bar.deformer.statistics().factorizations;
  for (const AngleSolver s : { AngleSolver::BruteForce, AngleSolver::BinarySearch, AngleSolver::Parabolic })
  {
    for (const RotationAxisMode mode : { RotationAxisMode::Auto, RotationAxisMode::Fixed, RotationAxisMode::Free })
    {
      DragOptions o = options_for(bar.tip() + Eigen::Vector3d(-2, 3, 1), DragShape, s);
      o.axisMode = mode;
      o.bruteForceSamples = 50;
      const int solves = bar.deformer.statistics().solves;
      const Drag d = run(bar.deformer, o, &solver);
      EXPECT_EQ(bar.deformer.statistics().solves - solves, d.result.evaluations);
      EXPECT_EQ(bar.deformer.statistics().factorizations, factorizations);
      EXPECT_GT(d.result.evaluations, 0);
      EXPECT_LE(d.result.searchEvaluations, d.result.evaluations);
    }
  }
}

// The same inputs give bit-identical results: twice in a row, after an unrelated drag, with a
// fresh solver (no cache) and with the free function.
TEST(DragSolver, Deterministic)
{
  Bar bar;
  for (const AngleSolver s : { AngleSolver::BruteForce, AngleSolver::BinarySearch, AngleSolver::Parabolic })
  {
    DragSolver solver;
    DragOptions o = options_for(bar.tip() + Eigen::Vector3d(-2, 3, 1), DragArea, s);
    o.functional = Eigen::Vector4d(1.0, 0.01, 0.001, 0.1);
    o.axisMode = RotationAxisMode::Free;
    const Drag first = run(bar.deformer, o, &solver);
    const Drag second = run(bar.deformer, o, &solver);
    DragOptions other = o;
    other.target = bar.tip() + Eigen::Vector3d(1, -4, 2);
    other.solver = AngleSolver::BinarySearch;
    run(bar.deformer, other, &solver);
    const Drag third = run(bar.deformer, o, &solver);
    const Drag fresh = run(bar.deformer, o);
    DragResult viaFunction;
    ASSERT_TRUE(drag(bar.deformer, std::vector<AnchorTransform>(2), o, viaFunction).ok);
    for (const DragResult* r :
      { &second.result, &third.result, &fresh.result, static_cast<const DragResult*>(&viaFunction) })
    {
      EXPECT_EQ(r->rotationVector, first.result.rotationVector);
      EXPECT_EQ(r->energy, first.result.energy);
      EXPECT_EQ(r->evaluations, first.result.evaluations);
      EXPECT_EQ(max_abs_diff(r->positions, first.result.positions), 0.0);
    }
  }
}

// Free (3-DOF rotation vector) never ends worse than Auto; the evaluation counts are reported.
TEST(DragSolver, FreeRotationIsNeverWorseThanAuto)
{
  Bar bar;
  for (const Eigen::Vector3d offset : { Eigen::Vector3d(-2, 3, 0), Eigen::Vector3d(-2, 3, 1.5) })
  {
    for (int t = 0; t < 4; ++t)
    {
      DragOptions o = options_for(bar.tip() + offset, t);
      const Drag autoAxis = run(bar.deformer, o);
      o.axisMode = RotationAxisMode::Free;
      const Drag free = run(bar.deformer, o);
      std::printf("Free offset (%g, %g, %g) %-6s energy auto %.6g -> free %.6g (%.1f%%), rotation (%.3f, %.3f, %.3f) "
                  "deg, %d + %d evaluations\n",
        offset.x(),
        offset.y(),
        offset.z(),
        drag_term_name(t),
        autoAxis.result.energy,
        free.result.energy,
        100.0 * (free.result.energy / autoAxis.result.energy - 1.0),
        free.result.rotationVector.x() / Deg,
        free.result.rotationVector.y() / Deg,
        free.result.rotationVector.z() / Deg,
        free.result.searchEvaluations,
        free.result.evaluations - free.result.searchEvaluations);
      EXPECT_LE(free.result.energy, autoAxis.result.energy) << drag_term_name(t);
      EXPECT_NEAR(free.result.angle * free.result.axis.dot(free.result.rotationVector.normalized()),
        free.result.rotationVector.norm(),
        1e-12);
      // The reported energy is the functional of the reported positions.
      const Eigen::Vector4d terms = DragSolver().terms(bar.deformer, free.result.positions);
      EXPECT_NEAR(terms[t], free.result.energy, 1e-12 * (1.0 + free.result.energy));
      // The Auto axis is close to optimal for Area, Volume and Shape on this bar (the free
      // search gains < 0.5 %); the Angle functional gains from twisting the anchor.
      if (t == DragAngle)
      {
        EXPECT_LT(free.result.energy, 0.99 * autoAxis.result.energy);
      }
    }
  }
}

// Exact ties (a flat functional): the smallest |θ|, then the smallest θ. An in-plane drag of a
// flat grid keeps every dihedral angle at exactly 0.
TEST(DragSolver, TiesGoToTheSmallestAngle)
{
  TriangleMesh grid = make_grid(6, 1, 6, 1);
  const Eigen::VectorXi anchor = anchors_where(grid,
    { [](const Eigen::RowVector3d& x) { return x.x() <= 1.0; },
      [](const Eigen::RowVector3d& x) { return x.x() >= 5.0; } });
  MaterialDeformer d;
  ASSERT_TRUE(d.prepare(make_problem(grid, anchor, 2, { 1, 1 })).ok);
  DragOptions o = options_for(d.anchorCentroids()[1] + Eigen::Vector3d(-1, 2, 0), DragAngle, AngleSolver::BruteForce);
  o.bruteForceSamples = 361;
  EXPECT_EQ(run(d, o).result.energy, 0.0);
  EXPECT_EQ(run(d, o).result.angle, 0.0);
  o.angleMin = -1.0;
  o.angleMax = 1.0;
  o.bruteForceSamples = 2;
  EXPECT_EQ(run(d, o).result.angle, -1.0);
  o.angleMin = -0.5;
  o.bruteForceSamples = 3; // -0.5, 0.25, 1
  EXPECT_EQ(run(d, o).result.angle, 0.25);
  o.angleMin = -M_PI;
  o.angleMax = M_PI;
  for (const AngleSolver s : { AngleSolver::BinarySearch, AngleSolver::Parabolic })
  {
    o.solver = s;
    EXPECT_EQ(run(d, o).result.angle, 0.0);
  }
}

TEST(DragSolver, ErrorsNameTheCulprit)
{
  Bar bar;
  const std::vector<AnchorTransform> T(2);
  const auto expect_error = [&](const DragOptions& o,
                              const std::vector<std::string>& parts,
                              const std::vector<AnchorTransform>& transforms,
                              MaterialDeformer& deformer)
  {
    DragResult r;
    r.energy = 42.0;
    const int solves = deformer.statistics().solves;
    const Report rep = DragSolver().solve(deformer, transforms, o, r);
    EXPECT_FALSE(rep.ok);
    for (const auto& part : parts)
    {
      EXPECT_TRUE(contains(rep.error, part)) << "'" << rep.error << "' does not mention '" << part << "'";
    }
    EXPECT_EQ(r.energy, 42.0); // untouched
    EXPECT_EQ(deformer.statistics().solves, solves);
    // The message is validate_drag's; for a needed fixed axis that is zero, rotation_axis's.
    const std::string why = drag_steps::validate_drag(deformer, transforms, o);
    Eigen::Vector3d axis;
    EXPECT_EQ(why.empty() ? drag_steps::rotation_axis(deformer, transforms, o, axis).error : why, rep.error);
  };
  const auto expect = [&](const DragOptions& o, const std::vector<std::string>& parts)
  { expect_error(o, parts, T, bar.deformer); };
  const DragOptions good = options_for(bar.arc(20), DragArea);
  constexpr double NaN = std::numeric_limits<double>::quiet_NaN();
  DragOptions o = good;
  o.dragAnchor = 2;
  expect(o, { "drag anchor 2", "out of range", "2 anchors" });
  o.dragAnchor = -1;
  expect(o, { "drag anchor -1", "out of range" });
  o = good;
  o.target.y() = NaN;
  expect(o, { "target", "not finite" });
  o = good;
  o.axisMode = RotationAxisMode::Fixed;
  o.fixedAxis.setZero();
  expect(o, { "fixed rotation axis", "zero" });
  o.axisMode = RotationAxisMode::Auto;
  o.target = bar.tip() + Eigen::Vector3d(-1, 0, 0); // collinear: the zero fallback is used
  expect(o, { "fixed rotation axis", "zero" });
  o = good;
  o.functional[DragShape] = -1.0;
  expect(o, { "Shape", "-1", ">= 0" });
  o.functional[DragShape] = NaN;
  expect(o, { "Shape", "nan" });
  o.functional.setZero();
  expect(o, { "all functional weights are 0" });
  o = good;
  o.angleMin = 1.0;
  o.angleMax = 1.0;
  expect(o, { "angle range", "angleMin < angleMax" });
  o.angleMin = -INFINITY;
  expect(o, { "angle range" });
  o = good;
  o.bruteForceSamples = 1;
  expect(o, { "brute-force samples 1 < 2" });
  o = good;
  o.coarseSamples = 1;
  expect(o, { "coarse samples 1 < 2" });
  o = good;
  o.tolerance = 0.0;
  expect(o, { "tolerance" });
  o = good;
  o.maxFreeEvaluations = -1;
  expect(o, { "free-rotation evaluation budget -1 < 0" });
  o = good;
  o.bruteForceSamples = 100001; // only the chosen solver's count is capped
  o.coarseSamples = 100001;
  expect(o, { "coarse samples 100001 > 100000", "use at most 100000" });
  o.solver = AngleSolver::BruteForce;
  expect(o, { "brute-force samples 100001 > 100000" });
  // Transforms: count, and the other anchors' validity (the drag anchor's rotation is ignored,
  // its scale is used).
  expect_error(good, { "1 transforms for 2 anchors" }, std::vector<AnchorTransform>(1), bar.deformer);
  std::vector<AnchorTransform> bad(2);
  bad[1].scale = -2.0;
  expect_error(good, { "anchor 1", "scale -2" }, bad, bar.deformer);
  bad[1].scale = 1.0;
  bad[0].axis.setZero();
  bad[0].angleDegrees = 10.0;
  expect_error(good, { "anchor 0", "axis is zero" }, bad, bar.deformer);
  bad[0] = AnchorTransform();
  bad[1].axis.setZero();
  bad[1].angleDegrees = 10.0;
  DragResult ignored;
  EXPECT_TRUE(DragSolver().solve(bar.deformer, bad, good, ignored).ok);
  // The drag anchor must be pinned, the deformer prepared.
  Bar unpinned;
  ASSERT_TRUE(unpinned.deformer.prepare(make_problem(unpinned.mesh, unpinned.anchor, 2, { 1, 0 })).ok);
  expect_error(good, { "drag anchor 1", "not pinned" }, T, unpinned.deformer);
  MaterialDeformer empty;
  expect_error(good, { "not prepared" }, T, empty);
}

// The drag anchor's own scale is kept: its points are the rest shape scaled by s, rotated by
// θ about the axis, with the centroid at the target.
TEST(DragSolver, DragAnchorFollowsTheTargetAtItsScale)
{
  Bar bar;
  std::vector<AnchorTransform> T(2);
  T[1].scale = 0.5;
  const DragOptions o = options_for(bar.arc(25), DragArea);
  DragResult r;
  ASSERT_TRUE(DragSolver().solve(bar.deformer, T, o, r).ok);
  EXPECT_EQ(r.transform.scale, 0.5);
  EXPECT_LT((r.transform.translation - (o.target - bar.tip())).norm(), 1e-15);
  const Eigen::Matrix3d M = 0.5 * Eigen::AngleAxisd(r.angle, r.axis).toRotationMatrix();
  double worst = 0.0;
  for (int p : anchor_points(bar.mesh.F, bar.anchor, 1))
  {
    const Eigen::Vector3d expect = o.target + M * (bar.mesh.V.row(p).transpose() - bar.tip());
    worst = std::max(worst, (r.positions.row(p).transpose() - expect).norm());
  }
  EXPECT_LT(worst, 1e-12);
}

// The functionals sum over the region of interest only and skip degenerate faces.
TEST(DragSolver, RegionOfInterestAndDegenerateFaces)
{
  Bar bar;
  DeformProblem p = bar.deformer.problem();
  p.region.assign(p.faces.rows(), 0);
  for (Eigen::Index f = 0; f < p.faces.rows(); ++f)
  {
    bool inside = true;
    for (int c = 0; c < 3; ++c)
    {
      inside = inside && p.rest(p.faces(f, c), 0) >= 4.0;
    }
    p.region[f] = inside ? 1 : 0;
  }
  MaterialDeformer roi;
  ASSERT_TRUE(roi.prepare(p).ok);
  DragSolver solver;
  // Moving only points outside the region changes no term.
  Points X = p.rest;
  for (Eigen::Index q = 0; q < X.rows(); ++q)
  {
    if (X(q, 0) < 4.0)
    {
      X.row(q) += Eigen::RowVector3d(0.3, -0.2, 0.7);
    }
  }
  EXPECT_EQ(solver.terms(roi, X), Eigen::Vector4d::Zero());
  const Drag d = run(roi, options_for(bar.tip() + Eigen::Vector3d(-1, 2, 0), DragShape));
  double outside = 0.0;
  for (Eigen::Index q = 0; q < X.rows(); ++q)
  {
    outside = std::max(outside, p.rest(q, 0) <= 4.0 ? (d.result.positions.row(q) - p.rest.row(q)).norm() : 0.0);
  }
  EXPECT_EQ(outside, 0.0);
  std::printf("region x >= 4: theta_z %.3f deg (Shape), %d evaluations\n", d.zDegrees, d.result.evaluations);
  EXPECT_GT(d.zDegrees, 0.0);

  // A zero-area face (two equal corners) is left out of every functional: finite energies and
  // positions for all four.
  DeformProblem q = bar.deformer.problem();
  const Eigen::Index m = q.faces.rows();
  q.faces.conservativeResize(m + 1, 3);
  q.faces.row(m) = Eigen::RowVector3i(q.faces(0, 0), q.faces(0, 1), q.faces(0, 1));
  q.duals = dual_edges(q.faces, static_cast<int>(q.rest.rows()));
  q.shear.conservativeResize(m + 1);
  q.shear[m] = 1.0;
  q.bending = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(q.duals.size()));
  q.anchorOfFace.conservativeResize(m + 1);
  q.anchorOfFace[m] = -1;
  MaterialDeformer withDegenerate;
  ASSERT_TRUE(withDegenerate.prepare(q).ok);
  ASSERT_EQ(withDegenerate.statistics().degenerateFaces, 1);
  for (int t = 0; t < 4; ++t)
  {
    const Drag a = run(withDegenerate, options_for(bar.arc(20), t));
    EXPECT_TRUE(std::isfinite(a.result.energy)) << drag_term_name(t);
    EXPECT_TRUE(a.result.positions.allFinite()) << drag_term_name(t);
  }
}

// ---- The steps of DragSolver::solve (DragSolverSteps.h), each against its contract.

// The axis: Auto's rule (Free's too), the fixed axis normalized, and the fixed axis for a
// collinear drag, with a warning (no drag and errors: AutoAxisRule, ErrorsNameTheCulprit).
TEST(DragSolverSteps, RotationAxisChoice)
{
  Bar bar;
  Eigen::Vector3d axis;
  const auto choose = [&](RotationAxisMode mode, const Eigen::Vector3d& offset)
  {
    DragOptions o = options_for(bar.tip() + offset, DragArea);
    o.axisMode = mode;
    o.fixedAxis = Eigen::Vector3d(3, 0, 4);
    return drag_steps::rotation_axis(bar.deformer, std::vector<AnchorTransform>(2), o, axis);
  };
  const Eigen::Vector3d up(0, 0, 2), back(-3, 0, 0), normal(0, 1, 0), fixed(0.6, 0, 0.8); // (-10,0,0) x (0,0,2)
  for (const RotationAxisMode mode : { RotationAxisMode::Auto, RotationAxisMode::Free, RotationAxisMode::Fixed })
  {
    EXPECT_TRUE(choose(mode, up).warnings.empty());
    EXPECT_LT((axis - (mode == RotationAxisMode::Fixed ? fixed : normal)).norm(), 1e-12);
  }
  const Report collinear = choose(RotationAxisMode::Auto, back);
  ASSERT_EQ(collinear.warnings.size(), 1u);
  EXPECT_TRUE(contains(collinear.warnings[0], "collinear")) << collinear.warnings[0];
  EXPECT_EQ(axis, fixed);
}

// The tie rule (lower energy, then smaller |θ|, then smaller θ), and the record that keeps the
// best sample by it and says when that changes.
TEST(DragSolverSteps, TieRuleAndAngleRecord)
{
  const auto better = [](double eA, double aA, double eB, double aB) {
    return drag_steps::better({ aA, eA }, { aB, eB });
  };
  EXPECT_TRUE(better(2.0, 1.0, 3.0, 0.0) && !better(3.0, 0.0, 2.0, 1.0));
  EXPECT_TRUE(better(2.0, 0.5, 2.0, -1.0) && !better(2.0, -1.0, 2.0, 0.5));
  EXPECT_TRUE(better(2.0, -0.5, 2.0, 0.5) && !better(2.0, 0.5, 2.0, -0.5));
  EXPECT_FALSE(better(2.0, 0.5, 2.0, 0.5));
  int kept = 0;
  drag_steps::AngleRecord record([](double x) { return std::abs(x); }, [&] { ++kept; });
  EXPECT_EQ(record.best().energy, INFINITY);
  for (const double x : { 2.0, 3.0, -1.0, 1.0, -2.0 })
  {
    record(x);
  }
  EXPECT_EQ(record.evaluations(), 5);
  EXPECT_EQ(kept, 2); // 2, then -1 (1 ties with it and is larger)
  EXPECT_EQ(record.best().angle, -1.0);
}

// The coarse grid's best sample, bracketed by its neighbours, one-sided at the range's ends.
TEST(DragSolverSteps, CoarseGridBracketsTheBestSample)
{
  // Minimum, then the grid's best, lower and upper index on -3, -2.5, ..., 3.
  for (const auto& [minimum, expected] : std::vector<std::pair<double, std::array<int, 3>>>{
         { 1.1, { 8, 7, 9 } }, { 7.0, { 12, 11, 12 } }, { -7.0, { 0, 0, 1 } } })
  {
    drag_steps::AngleRecord r([&, m = minimum](double x) { return (x - m) * (x - m); });
    const drag_steps::CoarseGrid grid = drag_steps::coarse_grid(r, -3.0, 3.0, 13);
    EXPECT_EQ((std::array<int, 3>{ grid.best, grid.lower(), grid.upper() }), expected);
    EXPECT_EQ(grid.energy[grid.best], r.best().energy);
  }
}

// Bisection and Brent locate the minimum of unimodal functions to the tolerance, also at an end
// of the range; Brent fits a parabola at once; brute force finds the nearest sample.
TEST(DragSolverSteps, LineSearchesFindKnownMinima)
{
  const std::vector<std::pair<std::function<double(double)>, double>> cases = {
    { [](double x) { return (x - 0.7) * (x - 0.7) + 1.0; }, 0.7 },
    { [](double x) { return std::cosh(x + 1.234); }, -1.234 },
    { [](double x) { return std::abs(x - 2.25); }, 2.25 }, // a kink, no parabola fits
    { [](double x) { return -x; }, M_PI },                 // at the end of the range
  };
  for (size_t c = 0; c < cases.size(); ++c)
  {
    for (const bool brent : { false, true })
    {
      drag_steps::AngleRecord record(cases[c].first);
      const drag_steps::CoarseGrid grid = drag_steps::coarse_grid(record, -M_PI, M_PI, 13);
      (brent ? drag_steps::brent_search : drag_steps::bisection_search)(record, grid, 1e-6);
      EXPECT_NEAR(record.best().angle, cases[c].second, 1e-6) << "case " << c << (brent ? " Brent" : " bisection");
    }
  }
  drag_steps::AngleRecord parabola(cases[0].first), sampled(cases[0].first);
  drag_steps::brent_search(parabola, drag_steps::coarse_grid(parabola, -M_PI, M_PI, 13), 1e-6);
  EXPECT_LE(parabola.evaluations(), 13 + 4);
  drag_steps::brute_force_search(sampled, -M_PI, M_PI, 3601); // both ends sampled: TiesGoToTheSmallestAngle
  EXPECT_NEAR(sampled.best().angle, 0.7, M_PI / 3600);
  EXPECT_EQ(sampled.evaluations(), 3601);
}

// BFGS meets the secant condition H' s = y, staying SPD, or keeps H without positive curvature;
// the damped step is Newton's undamped and tends to descent scaled by diag H as damping grows.
TEST(DragSolverSteps, BfgsUpdateAndDampedStep)
{
  Eigen::Matrix3d H;
  H << 4, 1, 0, 1, 3, 0.5, 0, 0.5, 2;
  const Eigen::Vector3d s(0.3, -0.2, 0.1), y(1.0, -0.4, 0.5), g(1.0, -2.0, 0.5);
  const Eigen::Matrix3d updated = drag_steps::bfgs_update(H, s, y);
  EXPECT_LT((updated * s - y).norm(), 1e-14);
  EXPECT_LT((updated - updated.transpose()).norm(), 1e-14);
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(updated).info(), Eigen::Success);
  EXPECT_EQ(drag_steps::bfgs_update(H, s, -y), H);
  EXPECT_LT((H * drag_steps::damped_step(H, g, 0.0) + g).norm(), 1e-13);
  const Eigen::Vector3d descent = -(g.array() / H.diagonal().array()).matrix() / 1e8;
  EXPECT_LT((drag_steps::damped_step(H, g, 1e8) - descent).norm(), 1e-7 * descent.norm());
}

// A convex quadratic (residual A (x − x*)): the Jacobian is A; descend() decreases it from the
// Gauss–Newton model, never from an uphill one; the search converges within its budget.
TEST(DragSolverSteps, QuasiNewtonSearchOnAConvexQuadratic)
{
  Eigen::Matrix<double, 5, 3> A;
  A << 2, 0, 1, 0, 1, 0, 1, 1, 3, -1, 0, 0.5, 0, 2, 1;
  const Eigen::Vector3d minimum(0.4, -0.3, 1.2), x0(2.0, 1.0, -1.0);
  const drag_steps::ResidualEnergy f = [&](const Eigen::Vector3d& x, Eigen::VectorXd& r)
  { return (r = A * (x - minimum)).squaredNorm(); };
  Eigen::VectorXd r0;
  const double e0 = f(x0, r0);
  drag_steps::RotationSearch s(x0, e0, r0);
  drag_steps::forward_jacobian(f, 1e-6, s);
  EXPECT_LT((s.jacobian - A).norm(), 1e-8);
  s.gradient = s.jacobian.transpose() * s.residual;
  s.hessian = s.jacobian.transpose() * s.jacobian;
  drag_steps::RotationSearch uphill = s;
  uphill.hessian = -s.hessian;
  int accepted = 0;
  const std::function<void()> count = [&] { ++accepted; }, nothing = [] {};
  EXPECT_TRUE(drag_steps::descend(f, count, 100, 1e-9, s));
  EXPECT_EQ(s.evaluations, 4);
  EXPECT_EQ(accepted, 1);
  EXPECT_LT(s.energy, 1e-4 * e0);
  EXPECT_FALSE(drag_steps::descend(f, count, 8, 1e-9, uphill));
  EXPECT_EQ(accepted, 1);
  EXPECT_EQ(uphill.x, x0);
  EXPECT_EQ(uphill.evaluations, 8);
  std::vector<double> energies{ e0 };
  drag_steps::RotationSearch full(x0, e0, r0), brief(x0, e0, r0), none(x0, e0, r0);
  const std::function<void()> keep = [&] { energies.push_back(full.energy); };
  drag_steps::quasi_newton_search(f, keep, 80, 1e-3, full);
  ASSERT_GE(energies.size(), 3u);
  for (size_t i = 1; i < energies.size(); ++i)
  {
    EXPECT_LT(energies[i], energies[i - 1]);
  }
  EXPECT_LT((full.x - minimum).norm(), 1e-6);
  drag_steps::quasi_newton_search(f, nothing, 4, 1e-3, brief);
  EXPECT_EQ(brief.evaluations, 4);
  EXPECT_LT(brief.energy, e0);
  drag_steps::quasi_newton_search(f, nothing, 3, 1e-3, none);
  EXPECT_EQ(none.evaluations, 0);
}
