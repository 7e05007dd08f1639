# libFuzzer target on the core (configured only with MATERIALDEFORM_FUZZ=ON, clang). The core and
# this target carry fuzzer coverage, ASan and UBSan (top-level CMakeLists).
set(MATERIALDEFORM_FUZZ_RUNS 50000 CACHE STRING "Fuzz.Deformer: how many inputs the fuzzer runs (about 60 s here)")
set(MATERIALDEFORM_FUZZ_SEED 1 CACHE STRING "Fuzz.Deformer: libFuzzer seed")
add_executable(FuzzDeformer FuzzDeformer.cxx)
target_include_directories(FuzzDeformer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(FuzzDeformer PRIVATE MaterialDeformCore)
target_compile_options(FuzzDeformer PRIVATE -fsanitize=fuzzer)
target_link_options(FuzzDeformer PRIVATE -fsanitize=fuzzer)

# The seeds (Testing/Fuzz/corpus, from make_corpus.py) are read only; what the fuzzer adds goes
# to the build tree, and crash/timeout reproducers to fuzz-artifacts/ (replay one with
# `FuzzDeformer <file>`, then add its bytes to Testing/Core/TestFuzzRegressions.cxx).
set(seeds "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
set(work "${CMAKE_CURRENT_BINARY_DIR}/corpus")
set(artifacts "${CMAKE_CURRENT_BINARY_DIR}/fuzz-artifacts")
file(MAKE_DIRECTORY "${work}" "${artifacts}")
# clang's ASan runtime symbolizes its reports with llvm-symbolizer (package llvm-14).
set(fuzz_env "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
find_program(LLVM_SYMBOLIZER_EXECUTABLE NAMES llvm-symbolizer-14 llvm-symbolizer)
if (LLVM_SYMBOLIZER_EXECUTABLE)
  list(APPEND fuzz_env "ASAN_SYMBOLIZER_PATH=${LLVM_SYMBOLIZER_EXECUTABLE}")
endif ()
# The CI run is reproducible: a fixed seed, a fixed number of runs, an empty work corpus, the core
# on one thread (MDCORE_SERIAL), no address space randomization (Eigen's alignment branches give
# coverage that depends on heap addresses) and no comparison tracing (its dictionary holds
# pointer values). So a clean build of the same sources with the same compiler runs the same
# inputs every time (two clean clones at different paths gave identical runs): a run that passed
# in a clean clone passes in CI, a CI failure fails again in one, and its artifact replays
# anywhere. Explore longer and fully randomized by hand (README). -timeout: one input may take at most 10 s
# (a hang is a finding too).
find_program(SETARCH_EXECUTABLE setarch REQUIRED)
add_test(NAME Fuzz.Deformer
  COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && shift && exec \"$@\"" fuzz "${work}"
          "${SETARCH_EXECUTABLE}" "${CMAKE_SYSTEM_PROCESSOR}" -R "$<TARGET_FILE:FuzzDeformer>"
          -seed=${MATERIALDEFORM_FUZZ_SEED} -runs=${MATERIALDEFORM_FUZZ_RUNS} -use_cmp=0 -use_memmem=0
          -max_total_time=600 -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1
          "-artifact_prefix=${artifacts}/" "${work}" "${seeds}")
set(fuzz_timeout 720)
set_tests_properties(Fuzz.Deformer PROPERTIES LABELS Fuzz TIMEOUT ${fuzz_timeout} ENVIRONMENT "${fuzz_env}")
# Every seed once (quick; fails if a seed violates the contract).
add_test(NAME Fuzz.Seeds COMMAND FuzzDeformer -runs=0 "${seeds}")
set_tests_properties(Fuzz.Seeds PROPERTIES LABELS Fuzz ENVIRONMENT "${fuzz_env}")
