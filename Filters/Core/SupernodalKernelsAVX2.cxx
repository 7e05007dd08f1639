// The factorization kernels compiled for AVX2 + FMA (this file's compile options); used only
// when the processor has both (KernelDispatch.cxx). Eigen's namespace is renamed here so that
// none of its AVX2 template instances can stand in for a baseline one at link time.
#define Eigen MdcoreEigenAvx2
#define MDCORE_KERNELS_NAMESPACE avx2
#define MDCORE_KERNELS_NAME "avx2+fma"
#include "SupernodalKernels.inc"
