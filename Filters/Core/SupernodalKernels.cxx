// Baseline-instruction-set kernels, and the run-time choice between them and the AVX2 ones.
#define MDCORE_KERNELS_NAMESPACE generic
#define MDCORE_KERNELS_NAME "baseline"
#include "SupernodalKernels.inc"

#include <cstdlib>
#include <cstring>

namespace mdcore
{
namespace kernels
{
const Table& kernels()
{
  static const Table* chosen = []()
  {
#if defined(MDCORE_HAVE_AVX2_KERNELS) && (defined(__GNUC__) || defined(__clang__))
    const char* forced = std::getenv("MDCORE_KERNELS"); // "baseline" to compare
    if (!(forced && std::strcmp(forced, "baseline") == 0) && __builtin_cpu_supports("avx2") &&
        __builtin_cpu_supports("fma"))
    {
      return &avx2::table;
    }
#endif
    return &generic::table;
  }();
  return *chosen;
}
} // namespace kernels
} // namespace mdcore
