// The factorization kernels for the baseline instruction set.
#define MDCORE_KERNELS_NAMESPACE generic
#define MDCORE_KERNELS_NAME "baseline"
#include "SupernodalKernels.inc"
