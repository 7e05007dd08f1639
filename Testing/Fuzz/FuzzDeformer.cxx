// libFuzzer target on the VTK-free core: random meshes, anchors, pins, stiffness, regions,
// transforms and poses through MaterialDeformer::prepare/deform and learn_stiffness. The decoder
// and the contract it checks are in FuzzDeformerInput.h (shared with the regression gtest
// Testing/Core/TestFuzzRegressions.cxx). Build: MATERIALDEFORM_FUZZ=ON with clang; run: .ci/fuzz.
#include "FuzzDeformerInput.h"

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string why = mdfuzz::run_case(data, size);
  if (!why.empty())
  {
    std::fprintf(stderr, "FuzzDeformer: contract violated: %s\n", why.c_str());
    std::abort();
  }
  return 0;
}
