// The built-in backend: a fill-reducing ordering (Ordering.h), a supernodal left-looking
// Cholesky factorization with dense kernels (SupernodalKernels.h), and a fused 3-column
// back-substitution: x, y and z travel through the factor together in one pass, which is what
// makes an interactive update cheap.
#include "LargeBuffer.h"
#include "Parallel.h"
#include "SolverBackend.h"
#include "SupernodalFactor.h"
#include "SupernodalKernels.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>

namespace mdcore
{
namespace
{
using supernodal::Offset;
using supernodal::SupernodalFactor;
using supernodal::TreeSplit;

class BuiltinBackend final : public SolverBackend
{
public:
  std::string analyze(const SparseMatrix& A) override
  {
    this->factor.analyze(A);
    return {};
  }

  std::string factorize(const SparseMatrix& A) override
  {
    const std::string why = this->factor.numeric(A);
    return why.empty() ? why : "Cholesky factorization failed: " + why;
  }

  void solve3(Eigen::Ref<Points> B) const override
  {
    const Eigen::Index stride = B.outerStride();
    double* b = B.data();
    this->solve_in_pivot_order(
      [&](Eigen::Index i, double* y)
      {
        const double* src = b + stride * i;
        y[0] = src[0];
        y[1] = src[1];
        y[2] = src[2];
        y[3] = 0.0;
      },
      [&](Eigen::Index i, const double* y)
      {
        double* dst = b + stride * i;
        dst[0] = y[0];
        dst[1] = y[1];
        dst[2] = y[2];
      });
  }

  void solve(Eigen::MatrixXd& B) const override
  {
    for (Eigen::Index c = 0; c < B.cols(); c += 3)
    {
      const Eigen::Index count = std::min<Eigen::Index>(3, B.cols() - c);
      this->solve_in_pivot_order(
        [&](Eigen::Index i, double* y)
        {
          for (Eigen::Index q = 0; q < 4; ++q)
          {
            y[q] = q < count ? B(i, c + q) : 0.0;
          }
        },
        [&](Eigen::Index i, const double* y)
        {
          for (Eigen::Index q = 0; q < count; ++q)
          {
            B(i, c + q) = y[q];
          }
        });
    }
  }

  Eigen::Index factorNonZeros() const override { return this->factor.stored_entries(); }

  TreeSplitShares treeSplit() const override { return this->factor.split.shares; }

private:
  /// Solves for three columns: gather(i, y) fills the 4 doubles of original row i (three
  /// values and a zero), scatter(i, y) takes the solution's.
  template<typename Gather, typename Scatter>
  void solve_in_pivot_order(const Gather& gather, const Scatter& scatter) const
  {
    const SupernodalFactor& F = this->factor;
    const TreeSplit& T = F.split;
    const Eigen::Index n = F.size;
    const int ns = static_cast<int>(F.super.size()) - 1;
    const bool split = !T.empty() && thread_count() > 1;
    const Eigen::Index numSubtrees = split ? static_cast<Eigen::Index>(T.first.size()) : 0;
    // y (4 n), each subtree's forward updates of the top (4 numTopColumns each), then one
    // 4 maxRows scratch per subtree (the first also serves the top and the serial solve).
    const Eigen::Index topSize = 4 * static_cast<Eigen::Index>(T.numTopColumns);
    const Eigen::Index scratch = 4 * static_cast<Eigen::Index>(F.maxRows);
    const Eigen::Index size = 4 * n + numSubtrees * topSize + std::max<Eigen::Index>(1, numSubtrees) * scratch;
    // The workspace is reused between calls (no page faults on an interactive update); a
    // concurrent caller on the same solver gets its own.
    const bool own = !this->workspaceBusy.exchange(true, std::memory_order_acquire);
    LargeVector<double> mine;
    LargeVector<double>& work = own ? this->workspace : mine;
    work.resize(static_cast<size_t>(size));
    double* y = work.data();
    double* deltas = y + 4 * n;
    double* scratches = deltas + numSubtrees * topSize;
    const int* order = F.order.data();
    parallel_for(0,
      n,
      1 << 14,
      [&](Eigen::Index first, Eigen::Index last)
      {
        for (Eigen::Index k = first; k < last; ++k)
        {
          gather(order[k], y + 4 * k);
        }
      });
    kernels::FactorView view{
      ns, F.super.data(), F.rowStart.data(), F.rows.data(), F.valueStart.data(), F.value.get(), F.inverseDiagonal.data()
    };
    const kernels::FactorTable& K = kernels::factor_kernels();
    if (!split)
    {
      K.solve3(view, y, scratches);
    }
    else
    {
      // Forward: the subtrees concurrently, each adding its updates of the top into its own
      // buffer (forwardRows), the buffers added to y in subtree order; then the top level by
      // level, a concurrent level's supernodes each adding its updates of the rows below into
      // a buffer too, added in the level's order. Backward: the top first, level by level
      // from the root, a level's supernodes concurrently (each reads its ancestors' solution
      // and writes its own columns: the same arithmetic as in order), then the subtrees
      // concurrently (they only read the top).
      std::fill(deltas, deltas + numSubtrees * topSize, 0.0);
      kernels::FactorView forward = view;
      forward.rows = T.forwardRows.data();
      parallel_tasks(static_cast<int>(numSubtrees),
        [&](int t) { K.forward3(forward, T.first[t], T.last[t] + 1, y, scratches + t * scratch); });
      for (int slot = 0; slot < T.numTopColumns; ++slot)
      {
        double* target = y + 4 * static_cast<Eigen::Index>(T.topColumn[slot]);
        for (Eigen::Index t = 0; t < numSubtrees; ++t)
        {
          double* d = deltas + t * topSize + 4 * slot;
          for (int q = 0; q < 4; ++q)
          {
            target[q] += d[q];
            d[q] = 0.0; // for the top's levels
          }
        }
      }
      const int numLevels = static_cast<int>(T.levelStart.size()) - 1;
      for (int l = 0; l < numLevels; ++l)
      {
        const int begin = T.levelStart[l], count = T.level_size(l);
        if (!T.concurrent_level(l))
        {
          for (int i = 0; i < count; ++i)
          {
            K.forward3(view, T.byLevel[begin + i], T.byLevel[begin + i] + 1, y, scratches);
          }
          continue;
        }
        parallel_tasks(count,
          [&](int i)
          {
            const int J = T.byLevel[begin + i];
            K.forward3(forward, J, J + 1, y, scratches + i * scratch);
          });
        for (int i = 0; i < count; ++i)
        {
          const int J = T.byLevel[begin + i];
          for (int p = F.below_diagonal(J); p < F.rowStart[J + 1]; ++p)
          {
            double* target = y + 4 * static_cast<Eigen::Index>(F.rows[p]);
            double* d = y + 4 * static_cast<Eigen::Index>(T.forwardRows[p]);
            for (int q = 0; q < 4; ++q)
            {
              target[q] += d[q];
              d[q] = 0.0;
            }
          }
        }
      }
      for (int l = numLevels - 1; l >= 0; --l)
      {
        const int begin = T.levelStart[l], count = T.level_size(l);
        const auto backward = [&](int i, Eigen::Index slot)
        {
          const int J = T.byLevel[begin + i];
          K.backward3(view, J, J + 1, y, scratches + slot * scratch);
        };
        if (T.concurrent_level(l)) // a scratch per task
        {
          parallel_tasks(count, [&](int i) { backward(i, i); });
        }
        else
        {
          for (int i = 0; i < count; ++i)
          {
            backward(i, 0);
          }
        }
      }
      parallel_tasks(static_cast<int>(numSubtrees),
        [&](int t) { K.backward3(view, T.first[t], T.last[t] + 1, y, scratches + t * scratch); });
    }
    parallel_for(0,
      n,
      1 << 14,
      [&](Eigen::Index first, Eigen::Index last)
      {
        for (Eigen::Index k = first; k < last; ++k)
        {
          scatter(order[k], y + 4 * k);
        }
      });
    if (own)
    {
      this->workspaceBusy.store(false, std::memory_order_release);
    }
  }

  SupernodalFactor factor;
  /// The reused workspace is taken (a flag, not a mutex: a thread waiting inside a parallel
  /// solve may run another solve of this backend, which must then not wait for it).
  mutable std::atomic<bool> workspaceBusy{ false };
  mutable LargeVector<double> workspace;
};
} // namespace

std::unique_ptr<SolverBackend> make_builtin_backend()
{
  return std::make_unique<BuiltinBackend>();
}
} // namespace mdcore
