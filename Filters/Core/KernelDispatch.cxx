// The run-time choice of instruction set for every kernel family: the one place that knows
// whether this build compiled the AVX2 + FMA kernels (MDCORE_HAVE_AVX2_KERNELS, set by
// Filters/Core/CMakeLists.txt).
#include "KernelDispatch.h"

#include "RhsKernels.h"
#include "SupernodalKernels.h"

#include <cstdlib>
#include <cstring>

namespace mdcore
{
namespace kernels
{
namespace
{
/// The table of set for a family; nullptr if the set is not available().
template<typename Table>
const Table* table_of(KernelSet set, const Table& baseline, const Table* avx2)
{
  if (!available(set))
  {
    return nullptr;
  }
  return set == KernelSet::Avx2 ? avx2 : &baseline;
}

#if defined(MDCORE_HAVE_AVX2_KERNELS)
const FactorTable* const Avx2FactorTable = &avx2::factor_table;
const RhsTable* const Avx2RhsTable = &avx2::rhs_table;
#else
const FactorTable* const Avx2FactorTable = nullptr;
const RhsTable* const Avx2RhsTable = nullptr;
#endif
} // namespace

bool available(KernelSet set)
{
  if (set == KernelSet::Baseline)
  {
    return true;
  }
#if defined(MDCORE_HAVE_AVX2_KERNELS) && (defined(__GNUC__) || defined(__clang__))
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

KernelSet chosen_kernel_set()
{
  static const KernelSet chosen = []()
  {
    const char* forced = std::getenv("MDCORE_KERNELS"); // "baseline" to compare
    const bool baseline = forced && std::strcmp(forced, "baseline") == 0;
    return !baseline && available(KernelSet::Avx2) ? KernelSet::Avx2 : KernelSet::Baseline;
  }();
  return chosen;
}

const FactorTable* factor_kernels(KernelSet set)
{
  return table_of(set, generic::factor_table, Avx2FactorTable);
}

const FactorTable& factor_kernels()
{
  static const FactorTable& chosen = *factor_kernels(chosen_kernel_set());
  return chosen;
}

const RhsTable* rhs_kernels(KernelSet set)
{
  return table_of(set, generic::rhs_table, Avx2RhsTable);
}

const RhsTable& rhs_kernels()
{
  static const RhsTable& chosen = *rhs_kernels(chosen_kernel_set());
  return chosen;
}
} // namespace kernels
} // namespace mdcore
