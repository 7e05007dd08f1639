// The right-hand-side kernels compiled for AVX2 + FMA (this file's compile options); used only
// when the processor has both (KernelDispatch.cxx).
#define MDCORE_KERNELS_NAMESPACE avx2
#define MDCORE_KERNELS_NAME "avx2+fma"
#include "RhsKernels.inc"
