#include "MaterialDeformer.h"
#include "Messages.h"
#include "LargeBuffer.h"
#include "Parallel.h"
#include "ProblemValidation.h"

#include "RhsKernels.h"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace mdcore
{
namespace
{
/// `report` (its warnings kept) failed as the step `failed` did, or aborted.
Report fail_step(Report report, const Report& failed, bool aborted)
{
  report.aborted = aborted || failed.aborted;
  return report.fail(report.aborted ? std::string("aborted") : failed.error);
}
} // namespace

Report MaterialDeformer::prepare(DeformProblem problem, const ProgressFunction& progress)
{
  this->IsPrepared = false;
  this->PreparationId = 0;
  this->Problem = std::move(problem);
  Report report = validate_problem(this->Problem);
  if (!report.ok)
  {
    return report;
  }
  const auto step = [&](double fraction)
  {
    if (progress && !progress(fraction))
    {
      report.aborted = true;
      report.fail("aborted");
      return false;
    }
    return true;
  };
  if (!step(0.0))
  {
    return report;
  }
  BlendSolveCounts weightCounts;
  const Report steps = this->prepare_weights_and_positions(progress, weightCounts);
  report.warnings.insert(report.warnings.end(), steps.warnings.begin(), steps.warnings.end());
  if (!steps.ok)
  {
    report.aborted = steps.aborted;
    return report.fail(steps.error);
  }
  this->gather_energy_weights();
  if (!step(1.0))
  {
    return report;
  }
  ++this->Stats.factorizations;
  this->Stats.weightAnalyses = weightCounts.analyses;
  this->Stats.weightFactorizations = weightCounts.numericFactorizations;
  static std::atomic<std::uint64_t> lastPreparation{ 0 };
  this->PreparationId = ++lastPreparation;
  this->IsPrepared = true;
  return report;
}

Report MaterialDeformer::prepare_weights_and_positions(const ProgressFunction& progress, BlendSolveCounts& weightCounts)
{
  // The fractions of the whole: both analyses, the weight solve, the position factorization.
  constexpr double analysisEnd = 0.35, weightsEnd = 0.7;
  bool aborted = false;
  const auto at = [&](double fraction)
  {
    aborted = aborted || (progress && !progress(fraction));
    return !aborted;
  };
  if (!SparseSPDSolver::concurrent_solves(SparseSPDSolver::default_backend()))
  {
    return this->prepare_weights_then_positions(at, weightCounts);
  }
  // The weights' analysis on a second thread while this one analyses the positions (the
  // progress callback is only ever called from this thread). thread_count() is 1 in the fuzz
  // build (MDCORE_SERIAL), so a run's coverage is reproducible.
  BlendWeightSystem weights;
  Report report, positions;
  run_concurrently([&]() { report = this->analyze_weights(weights, weightCounts); },
    [&]() { positions = this->analyze_positions(); },
    [&]() { at(0.5 * analysisEnd); });
  report.warnings.insert(report.warnings.end(), positions.warnings.begin(), positions.warnings.end());
  const auto fail = [&](const Report& failed) { return fail_step(report, failed, aborted); };
  if (!report.ok || !at(analysisEnd))
  {
    return fail(report);
  }
  if (!positions.ok)
  {
    return fail(positions);
  }
  // The two analyses freed their temporaries into two threads' malloc arenas, and the numeric
  // phase here cannot reuse the other thread's: at 1M faces 2 threads then peaked 10 % above 1
  // thread, 2.6 % after this, for about 10 % more preparation time (README, Threads).
  release_free_memory();
  const Report solved = this->solve_weights(
    weights, [&](double f) { return at(analysisEnd + (weightsEnd - analysisEnd) * f); }, weightCounts);
  if (!solved.ok)
  {
    return fail(solved);
  }
  const Report factored = this->factor_positions([&](double f) { return at(weightsEnd + (1.0 - weightsEnd) * f); });
  if (!factored.ok)
  {
    return fail(factored);
  }
  return report;
}

Report MaterialDeformer::prepare_weights_then_positions(const std::function<bool(double)>& at,
  BlendSolveCounts& weightCounts)
{
  // A distributed solver (Mumps): its calls go to every rank in one order, from this thread, and
  // rank 0 keeps the gathered mesh: step 1 is analysed, solved and freed before step 2's system
  // is assembled, so that every rank holds one system at a time (measured in the README,
  // Distributed solve).
  Report report;
  const auto fail = [&](const Report& failed) { return fail_step(report, failed, false); };
  const auto stop = [&]() { return fail_step(report, Report(), true); };
  {
    BlendWeightSystem weights;
    report = this->analyze_weights(weights, weightCounts);
    if (!report.ok || !at(0.2))
    {
      return report.ok ? stop() : fail(report);
    }
    const Report solved = this->solve_weights(
      weights, [&](double f) { return at(0.2 + 0.3 * f); }, weightCounts);
    if (!solved.ok)
    {
      return fail(solved);
    }
  }
  // The weights' buffers back to the system before the positions' allocate theirs.
  release_free_memory();
  const Report positions = this->analyze_positions();
  report.warnings.insert(report.warnings.end(), positions.warnings.begin(), positions.warnings.end());
  if (!positions.ok || !at(0.7))
  {
    return positions.ok ? stop() : fail(positions);
  }
  const Report factored = this->factor_positions([&](double f) { return at(0.7 + 0.3 * f); });
  return factored.ok ? report : fail(factored);
}

std::vector<Eigen::Ref<const Eigen::VectorXd>> MaterialDeformer::weight_fields() const
{
  const DeformProblem& P = this->Problem;
  if (P.axisBending.empty())
  {
    return { P.bending };
  }
  return { P.axisBending[0], P.axisBending[1], P.axisBending[2] };
}

Report MaterialDeformer::analyze_weights(BlendWeightSystem& S, BlendSolveCounts& counts) const
{
  const DeformProblem& P = this->Problem;
  return analyze_blend_weights(
    P.num_faces(), P.duals, this->weight_fields(), P.anchorOfFace, P.numAnchors, P.region, P.faceLabel, S, &counts);
}

Report MaterialDeformer::solve_weights(BlendWeightSystem& S,
  const std::function<bool(double)>& step,
  BlendSolveCounts& counts)
{
  const DeformProblem& P = this->Problem;
  this->AxisW.clear();
  const Report r =
    solve_blend_weights(P.duals, this->weight_fields(), P.anchorOfFace, P.numAnchors, P.region, S, step, &counts);
  if (!r.ok)
  {
    return r;
  }
  if (P.axisBending.empty())
  {
    this->W = std::move(S.W[0]);
    return r;
  }
  // Anisotropic: one weight solve per axis (same graph, one symbolic analysis, other
  // stiffness); the scales blend with the mean weights.
  this->W = (S.W[0] + S.W[1] + S.W[2]) / 3.0;
  this->AxisW = std::move(S.W);
  return r;
}

void MaterialDeformer::gather_energy_weights()
{
  // Anchor by anchor: deform()'s blend runs over them in order.
  const int k = this->Problem.numAnchors;
  const size_t numEnergy = this->EnergyFace.size();
  const auto planes = [&](const Weights& weights, std::vector<double>& out)
  {
    out.resize(static_cast<size_t>(k) * numEnergy);
    for (int b = 0; b < k; ++b)
    {
      for (size_t e = 0; e < numEnergy; ++e)
      {
        out[b * numEnergy + e] = weights(this->EnergyFace[e], b);
      }
    }
  };
  planes(this->W, this->EnergyWeight);
  for (size_t c = 0; c < 3; ++c)
  {
    if (this->AxisW.empty())
    {
      this->AxisEnergyWeight[c].clear();
    }
    else
    {
      planes(this->AxisW[c], this->AxisEnergyWeight[c]);
    }
  }
}

void MaterialDeformer::blend(const std::vector<LogTransform>& anchorLog,
  std::vector<LogTransform>& faceLog,
  const Eigen::Matrix3d& axes) const
{
  const DeformProblem& P = this->Problem;
  const int m = static_cast<int>(P.faces.rows());
  const int k = P.numAnchors;
  faceLog.resize(m);
  // Per face: each face is written by one chunk.
  parallel_for(0,
    m,
    4096,
    [&](Eigen::Index first, Eigen::Index last)
    {
      for (Eigen::Index f = first; f < last; ++f)
      {
        const int a = P.anchorOfFace[f];
        if (a >= 0)
        {
          faceLog[f] = anchorLog[a];
          continue;
        }
        const double* w = this->W.data() + static_cast<Eigen::Index>(f) * k;
        LogTransform l;
        for (int b = 0; b < k; ++b)
        {
          l.logScale += w[b] * anchorLog[b].logScale;
          if (this->AxisW.empty())
          {
            l.rotationVector += w[b] * anchorLog[b].rotationVector;
            continue;
          }
          for (int c = 0; c < 3; ++c)
          {
            // Component of the anchor's rotation vector along axis c, blended with that axis' weights.
            l.rotationVector +=
              this->AxisW[c](f, b) * axes.row(c).dot(anchorLog[b].rotationVector) * axes.row(c).transpose();
          }
        }
        faceLog[f] = l;
      }
    });
}

void MaterialDeformer::solve_positions(const std::vector<LogTransform>& faceLog,
  const std::vector<AnchorTransform>& transforms,
  Points& out)
{
  ++this->Stats.solves;
  this->solve_positions_with(
    [&](const int* faces, int count, double* rx, double* ry, double* rz, double* logScale)
    {
      for (int i = 0; i < count; ++i)
      {
        const LogTransform& l = faceLog[faces[i]];
        rx[i] = l.rotationVector[0];
        ry[i] = l.rotationVector[1];
        rz[i] = l.rotationVector[2];
        logScale[i] = l.logScale;
      }
    },
    transforms,
    out,
    this->Scratch);
}

template<typename LogOfFace>
void MaterialDeformer::solve_positions_with(const LogOfFace& logOf,
  const std::vector<AnchorTransform>& transforms,
  Points& out,
  SolveScratch& scratch) const
{
  const DeformProblem& P = this->Problem;
  out = P.rest;
  // Pinned targets: c_a + t_a + T_a (x - c_a), averaged over the pinned anchors owning x.
  std::vector<Eigen::Matrix3d> anchorMatrix(transforms.size());
  for (size_t a = 0; a < transforms.size(); ++a)
  {
    anchorMatrix[a] = this->PinnedPoint.empty() ? Eigen::Matrix3d::Identity() : transform_matrix(transforms[a]);
  }
  for (size_t i = 0; i < this->PinnedPoint.size(); ++i)
  {
    const int p = this->PinnedPoint[i];
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    for (int j = this->PinnedStart[i]; j < this->PinnedStart[i + 1]; ++j)
    {
      const int a = this->PinnedAnchor[j];
      const Eigen::Vector3d& c = this->AnchorCentroid[a];
      target += c + transforms[a].translation + anchorMatrix[a] * (P.rest.row(p).transpose() - c);
    }
    out.row(p) = target.transpose() / static_cast<double>(this->PinnedStart[i + 1] - this->PinnedStart[i]);
  }
  if (this->FreePoint.empty())
  {
    carry_points(P.rest, P.faces, this->Carried, out);
    return;
  }
  // Right-hand side: sum over faces of psi B_i T_i^T, rows scattered to the face's points.
  // T_i g = s_i (g + a r x g + b r x (r x g)) (Rodrigues on the two gradient rows; the same
  // as exp_transform(faceLog[f]) * g up to rounding, without forming the matrix).
  const Eigen::Index numFree = static_cast<Eigen::Index>(this->FreePoint.size());
  scratch.rhs.resize(numFree, 3);
  // A block of faces at a time: their log transforms gathered (or blended), then the kernel
  // (whose trigonometry and arithmetic vectorize) adds them to the right-hand side. The blocks
  // are cut into fixed chunks (Parallel.h); chunk 0 adds into rhs, chunk c > 0 into its own
  // partial right-hand side, summed into rhs in chunk order below (faces share points, so the
  // chunks cannot add into one array). One chunk: the serial order.
  constexpr int Chunk = kernels::FaceChunk;
  const kernels::RhsTable& K = kernels::rhs_kernels();
  const int numEnergy = static_cast<int>(this->EnergyFace.size());
  const int numBlocks = (numEnergy + Chunk - 1) / Chunk;
  const int numChunks = chunk_count(numBlocks, 32);
  // Allocated here, not in the chunks' threads: a buffer from a worker thread's malloc arena
  // is freed back to that arena, where this thread's allocations cannot reuse it.
  scratch.partial.resize(static_cast<size_t>(numChunks - 1));
  for (Points& partial : scratch.partial)
  {
    partial.resize(numFree, 3);
  }
  parallel_chunks(numBlocks,
    32,
    [&](int c, Eigen::Index firstBlock, Eigen::Index lastBlock)
    {
      Points& target = c == 0 ? scratch.rhs : scratch.partial[static_cast<size_t>(c - 1)];
      target.setZero(numFree, 3);
      double* rhs = target.data();
      alignas(32) double rx[Chunk], ry[Chunk], rz[Chunk], logScale[Chunk];
      EnergyBlock block;
      for (int e0 = static_cast<int>(firstBlock) * Chunk; e0 < std::min<Eigen::Index>(lastBlock * Chunk, numEnergy);
           e0 += Chunk)
      {
        const int count = std::min(Chunk, numEnergy - e0);
        logOf(this->EnergyFace.data() + e0, count, rx, ry, rz, logScale);
        this->energy_block(e0, count, block);
        K.face_rhs(count, rx, ry, rz, logScale, block.gradient, block.unknowns, rhs);
      }
    });
  double* rhs = scratch.rhs.data();
  if (numChunks > 1)
  {
    parallel_for(0,
      3 * numFree,
      1 << 15,
      [&](Eigen::Index first, Eigen::Index last)
      {
        for (const Points& partial : scratch.partial)
        {
          const double* add = partial.data();
          for (Eigen::Index i = first; i < last; ++i)
          {
            rhs[i] += add[i];
          }
        }
      });
  }
  const bool distributed = !this->Solver.concurrentSolves();
  if (distributed)
  {
    // A distributed solve (Mumps) takes far longer than allocating these buffers again; freed
    // before the solve and the output the filter builds next, they do not add to rank 0's peak
    // (README, Distributed solve).
    scratch.partial = std::vector<Points>();
  }
  // Minus the fixed points' columns of the normal matrix times their positions.
  for (Eigen::Index j = 0; j < this->LFixed.outerSize(); ++j)
  {
    const auto x = out.row(this->FixedPoint[j]);
    for (SparseMatrix::InnerIterator it(this->LFixed, j); it; ++it)
    {
      double* row = rhs + 3 * it.row();
      row[0] -= it.value() * x[0];
      row[1] -= it.value() * x[1];
      row[2] -= it.value() * x[2];
    }
  }
  this->Solver.solve3(scratch.rhs);
  for (size_t i = 0; i < this->FreePoint.size(); ++i)
  {
    out.row(this->FreePoint[i]) = scratch.rhs.row(i);
  }
  if (distributed)
  {
    scratch.rhs = Points();
  }
  // Gauge: the component's lowest-numbered anchor keeps its rest centroid.
  for (const Gauge& g : this->Gauges)
  {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int p : g.anchorPoints)
    {
      centroid += out.row(p).transpose();
    }
    const Eigen::RowVector3d shift =
      (g.restCentroid - centroid / static_cast<double>(g.anchorPoints.size())).transpose();
    for (int p : g.points)
    {
      out.row(p) += shift;
    }
  }
  carry_points(P.rest, P.faces, this->Carried, out);
}

Report MaterialDeformer::anchor_logs(const std::vector<AnchorTransform>& transforms,
  std::vector<LogTransform>& anchorLog) const
{
  Report report;
  if (!this->IsPrepared)
  {
    return report.fail("internal error: deform() before a successful prepare()");
  }
  const int k = this->Problem.numAnchors;
  if (static_cast<int>(transforms.size()) != k)
  {
    return report.fail(cat("internal error: ", transforms.size(), " transforms for ", k, " anchors"));
  }
  anchorLog.resize(k);
  for (int a = 0; a < k; ++a)
  {
    const std::string why = validate_transform(transforms[a]);
    if (!why.empty())
    {
      return report.fail(cat("anchor ", a, ": ", why));
    }
    anchorLog[a] = log_transform(transforms[a]);
  }
  return report;
}

Report MaterialDeformer::deform(const std::vector<AnchorTransform>& transforms,
  Points& out,
  const Eigen::Matrix3d& axes)
{
  std::vector<LogTransform> anchorLog;
  const Report report = this->anchor_logs(transforms, anchorLog);
  if (!report.ok)
  {
    return report;
  }
  this->deform_with(anchorLog, transforms, out, axes, this->Scratch);
  ++this->Stats.solves;
  return this->check_finite(out);
}

Report MaterialDeformer::deform_batch(const std::vector<std::vector<AnchorTransform>>& transforms,
  std::vector<Points>& out,
  const Eigen::Matrix3d& axes,
  const std::function<void(int)>& then)
{
  const int count = static_cast<int>(transforms.size());
  std::vector<std::vector<LogTransform>> anchorLog(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i)
  {
    const Report report = this->anchor_logs(transforms[i], anchorLog[i]);
    if (!report.ok)
    {
      return report;
    }
  }
  out.resize(static_cast<size_t>(count));
  if (this->BatchScratch.size() < static_cast<size_t>(count))
  {
    this->BatchScratch.resize(static_cast<size_t>(count));
  }
  // Each solve reads the shared factorization and writes only out[i] and its own scratch; a
  // solver whose solves are collective over MPI ranks (Mumps) takes them one after the other.
  const auto one = [&](int i)
  {
    this->deform_with(anchorLog[i], transforms[i], out[i], axes, this->BatchScratch[i]);
    if (then)
    {
      then(i);
    }
  };
  if (this->Solver.concurrentSolves())
  {
    parallel_tasks(count, one);
  }
  else
  {
    for (int i = 0; i < count; ++i)
    {
      one(i);
    }
  }
  this->Stats.solves += count;
  for (int i = 0; i < count; ++i)
  {
    const Report report = this->check_finite(out[i]);
    if (!report.ok)
    {
      return report;
    }
  }
  return Report();
}

void MaterialDeformer::deform_with(const std::vector<LogTransform>& anchorLog,
  const std::vector<AnchorTransform>& transforms,
  Points& out,
  const Eigen::Matrix3d& axes,
  SolveScratch& scratch) const
{
  const int k = this->Problem.numAnchors;
  // blend() fused into the right-hand side's loop (no per-face array), from the energy faces'
  // weights. An anchor face's weights are exactly one-hot, so the weighted sum gives exactly
  // its anchor's transform.
  const int numEnergy = static_cast<int>(this->EnergyFace.size());
  const double* weights = this->EnergyWeight.data();
  const bool anisotropic = !this->AxisW.empty();
  this->solve_positions_with(
    [&](const int* faces, int count, double* rx, double* ry, double* rz, double* logScale)
    {
      const Eigen::Index e0 = faces - this->EnergyFace.data();
      for (int i = 0; i < count; ++i)
      {
        rx[i] = ry[i] = rz[i] = logScale[i] = 0.0;
      }
      for (int b = 0; b < k; ++b)
      {
        const double* w = weights + b * static_cast<Eigen::Index>(numEnergy) + e0;
        const LogTransform& l = anchorLog[b];
        if (anisotropic)
        {
          for (int i = 0; i < count; ++i)
          {
            logScale[i] += w[i] * l.logScale;
          }
          for (int c = 0; c < 3; ++c)
          {
            const double* wc = this->AxisEnergyWeight[c].data() + b * static_cast<Eigen::Index>(numEnergy) + e0;
            const Eigen::Vector3d v = axes.row(c).dot(l.rotationVector) * axes.row(c).transpose();
            for (int i = 0; i < count; ++i)
            {
              rx[i] += wc[i] * v[0];
              ry[i] += wc[i] * v[1];
              rz[i] += wc[i] * v[2];
            }
          }
          continue;
        }
        for (int i = 0; i < count; ++i)
        {
          rx[i] += w[i] * l.rotationVector[0];
          ry[i] += w[i] * l.rotationVector[1];
          rz[i] += w[i] * l.rotationVector[2];
          logScale[i] += w[i] * l.logScale;
        }
      }
    },
    transforms,
    out,
    scratch);
}

Report MaterialDeformer::check_finite(const Points& out) const
{
  Report report;
  // Valid (finite) transforms can still overflow: a huge translation or scale of a pinned anchor
  // makes the right-hand side inf and the solve NaN, and a carried point's face similarity
  // multiplies deformed edges. Every point deform() wrote must be finite.
  const auto overflowed = [&](int p)
  {
    return report.fail(cat("the deformed position of point ",
      this->Problem.point_label(p),
      " is not finite: the transforms overflow double precision (scale or translation too large)"));
  };
  for (const std::vector<int>* written : { &this->PinnedPoint, &this->FreePoint })
  {
    for (const int p : *written)
    {
      if (!out.row(p).allFinite())
      {
        return overflowed(p);
      }
    }
  }
  for (const Attachment& a : this->Carried)
  {
    for (const int p : a.points)
    {
      if (!out.row(p).allFinite())
      {
        return overflowed(p);
      }
    }
  }
  return report;
}
} // namespace mdcore
