find_package(GTest REQUIRED)
add_executable(CoreTests
  TestAttachment.cxx
  TestBlendWeights.cxx
  TestDragSolver.cxx
  TestDualGraph.cxx
  TestErrors.cxx
  TestFuzzRegressions.cxx
  TestIdenticalPoints.cxx
  TestLearnStiffness.cxx
  TestMaterialDeformer.cxx
  TestPaintDistance.cxx
  TestPaintGirth.cxx
  TestPaintStiffness.cxx
  TestParallel.cxx
  TestReference.cxx
  TestSparseSPDSolver.cxx
  TestStiffness.cxx
  TestTransforms.cxx)
# TestFuzzRegressions replays the fuzzer's decoder (Testing/Fuzz/FuzzDeformerInput.h) and seeds.
target_include_directories(CoreTests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../Fuzz")
target_compile_definitions(CoreTests PRIVATE
  "MDFUZZ_CORPUS_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/../Fuzz/corpus\"")
target_link_libraries(CoreTests PRIVATE MaterialDeformCore GTest::gtest GTest::gtest_main)
# NO_PRETTY_VALUES: the solver tests' names end in the backend's name, not in a printed
# parameter; a GTEST_SKIP shows as skipped in ctest.
if (MATERIALDEFORM_SANITIZE STREQUAL "OFF")
  gtest_discover_tests(CoreTests TEST_PREFIX "Core." NO_PRETTY_VALUES
    PROPERTIES SKIP_REGULAR_EXPRESSION "  SKIPPED ]")
else ()
  gtest_discover_tests(CoreTests TEST_PREFIX "Core." NO_PRETTY_VALUES
    PROPERTIES SKIP_REGULAR_EXPRESSION "  SKIPPED ]" ENVIRONMENT "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif ()

# Solver tests with their own main(): a test skipped for lack of AVX2 + FMA exits with 77, which
# ctest shows as skipped. Not under valgrind: the nested-dissection case factors 150k unknowns.
add_executable(SolverTests
  TestNestedDissection.cxx
  TestSolverKernels.cxx
  TestSolverMain.cxx)
target_link_libraries(SolverTests PRIVATE MaterialDeformCore GTest::gtest)
if (MATERIALDEFORM_SANITIZE STREQUAL "OFF")
  gtest_discover_tests(SolverTests TEST_PREFIX "Core." PROPERTIES SKIP_RETURN_CODE 77)
else ()
  gtest_discover_tests(SolverTests TEST_PREFIX "Core."
    PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif ()

# CoreTests under valgrind memcheck (not in sanitized builds: ASan and valgrind do not mix), all
# but three long repetitions of paths other tests already take (about 80 % of the native time,
# so of valgrind's ~100x: the brute-force drag sweep, the drag determinism reruns and the
# refactorization loop) and the two thread-count sweeps of TestParallel (each prepares a 48k-face
# torus many times; Parallel.BatchedDeformIsDeformPerTransformSet keeps the threaded paths under
# valgrind); the ASan + UBSan suite runs them too. Label Valgrind: `ctest -L Valgrind`
# runs it alone, `ctest -LE Valgrind` skips it.
# valgrind.supp holds the only suppression needed: glibc's per-thread TLS blocks of threads that
# are still alive (CHOLMOD's OpenMP pool) or whose stacks glibc caches, reported as "possibly lost".
find_program(VALGRIND_EXECUTABLE valgrind)
if (VALGRIND_EXECUTABLE AND MATERIALDEFORM_SANITIZE STREQUAL "OFF")
  add_test(NAME Core.Valgrind
    COMMAND "${VALGRIND_EXECUTABLE}" --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect,possible
            --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=1 --track-origins=yes
            "--suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp" --gen-suppressions=all
            "$<TARGET_FILE:CoreTests>"
            "--gtest_filter=-DragSolver.Fig9SolversAgreeWithBruteForce:DragSolver.Deterministic:SparseSPDSolver/SolverTest.NumericRefactorizationReusesTheAnalysis/*:Parallel.PrepareAndUpdateAreBitwiseRepeatableAndAgreeAcrossThreadCounts:Parallel.DragIsBitwiseRepeatableAndAgreesAcrossThreadCounts")
  set_tests_properties(Core.Valgrind PROPERTIES LABELS Valgrind TIMEOUT 1800)
endif ()

# The MUMPS backend under mpiexec without ParaView (TestDistributedSolver.cxx): on 2 and 3 ranks
# (oversubscribed), against the built-in backend, a MUMPS error on the MPI path, and the
# instances' lifetime on every rank. Listed and skipped (77) in a build without MUMPS; not in
# sanitized builds (OpenMPI's own allocations are not leak-clean).
find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
foreach (ranks 2 3)
  set(test Core.DistributedSolver.np${ranks})
  if (MATERIALDEFORM_HAVE_MUMPS AND MPIEXEC_EXECUTABLE AND MATERIALDEFORM_SANITIZE STREQUAL "OFF")
    if (NOT TARGET DistributedSolverTests)
      find_package(MPI COMPONENTS C REQUIRED)
      add_executable(DistributedSolverTests TestDistributedSolver.cxx)
      target_compile_definitions(DistributedSolverTests PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
      target_link_libraries(DistributedSolverTests PRIVATE MaterialDeformCore GTest::gtest MPI::MPI_C)
    endif ()
    add_test(NAME ${test}
      COMMAND "${MPIEXEC_EXECUTABLE}" --allow-run-as-root --oversubscribe -np ${ranks}
              "$<TARGET_FILE:DistributedSolverTests>")
    # A rank left in a collective hangs: the timeout fails it.
    set_tests_properties(${test} PROPERTIES TIMEOUT 120)
  else ()
    add_test(NAME ${test}
      COMMAND sh -c "echo 'skipped: needs MUMPS (MATERIALDEFORM_MUMPS) and mpiexec, and a build without sanitizers'; exit 77")
    set_tests_properties(${test} PROPERTIES SKIP_RETURN_CODE 77)
  endif ()
endforeach ()
