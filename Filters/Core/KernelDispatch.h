// The instruction sets the numerical kernels are compiled for, and the run-time choice between
// them. Each kernel family (SupernodalKernels.h: the factorization and back-substitution;
// RhsKernels.h: the position system's right-hand side) is one source (.inc) compiled for the
// baseline instruction set and, on x86-64 compilers that can, once more with AVX2 + FMA.
#pragma once

namespace mdcore
{
namespace kernels
{
enum class KernelSet
{
  Baseline,
  Avx2 ///< AVX2 + FMA
};

/// True if this build has the set and this processor can run it.
bool available(KernelSet set);

/// The set the kernels run with: AVX2 + FMA when available, unless the environment variable
/// MDCORE_KERNELS is "baseline" (to compare); decided once per process.
KernelSet chosen_kernel_set();
} // namespace kernels
} // namespace mdcore
