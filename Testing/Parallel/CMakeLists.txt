# MPI tests: each script runs under `mpiexec -np 2 pvbatch` and compares with the serial result
# of the same script (run by a child pvpython, see ParallelTesting.py).
find_program(PVBATCH_EXECUTABLE pvbatch)
find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
if (NOT PVBATCH_EXECUTABLE OR NOT MPIEXEC_EXECUTABLE)
  message(STATUS "MaterialDeform.MPI tests disabled (pvbatch or mpiexec not found)")
  return ()
endif ()
set(MATERIALDEFORM_MPI_RANKS 2)
set(mpi_tests
  TestParallelMaterialDeform
  TestParallelAnisotropicDeform
  TestParallelLearnStiffness
  TestParallelErrors)
foreach (name IN LISTS mpi_tests)
  string(REPLACE "TestParallel" "" short "${name}")
  add_test(NAME MaterialDeform.MPI.${short}
    COMMAND "${MPIEXEC_EXECUTABLE}" --allow-run-as-root --oversubscribe -np ${MATERIALDEFORM_MPI_RANKS}
            "${PVBATCH_EXECUTABLE}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/${name}.py" "$<TARGET_FILE:MaterialDeformation>")
  # A hang (a rank stuck in a collective) fails by the timeout.
  set_tests_properties(MaterialDeform.MPI.${short} PROPERTIES TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "Traceback;FAIL "
    ENVIRONMENT "LEARN_TEST_DIR=${CMAKE_BINARY_DIR}/Testing/Temporary")
endforeach ()

# ParallelSolver Distributed (MUMPS): the deform tests again on 2 and 3 ranks (oversubscribed on
# this 2-core machine). Without MUMPS in the build they are listed and skipped (return code 77).
set(distributed_tests TestParallelMaterialDeform TestParallelAnisotropicDeform TestParallelErrors)
foreach (ranks 2 3)
  foreach (name IN LISTS distributed_tests)
    string(REPLACE "TestParallel" "" short "${name}")
    set(test MaterialDeform.MPI.Distributed.${short}.np${ranks})
    if (MATERIALDEFORM_HAVE_MUMPS)
      add_test(NAME ${test}
        COMMAND "${MPIEXEC_EXECUTABLE}" --allow-run-as-root --oversubscribe -np ${ranks}
                "${PVBATCH_EXECUTABLE}" --force-offscreen-rendering
                "${CMAKE_CURRENT_SOURCE_DIR}/${name}.py" "$<TARGET_FILE:MaterialDeformation>")
      # On 2 ranks with 2 threads per rank (STDThread): the core's concurrent paths (two systems
      # at once, a drag's samples at once) must then run one after the other (MUMPS).
      set(threads "")
      if (ranks EQUAL 2)
        set(threads ";VTK_SMP_BACKEND_IN_USE=STDThread;VTK_SMP_MAX_THREADS=2")
      endif ()
      set_tests_properties(${test} PROPERTIES TIMEOUT 300
        FAIL_REGULAR_EXPRESSION "Traceback;FAIL "
        ENVIRONMENT "LEARN_TEST_DIR=${CMAKE_BINARY_DIR}/Testing/Temporary;MD_PARALLEL_SOLVER=Distributed;MD_MPI_RANKS=${ranks}${threads}")
    else ()
      add_test(NAME ${test} COMMAND sh -c "echo 'skipped: this build has no MUMPS (MATERIALDEFORM_MUMPS)'; exit 77")
      set_tests_properties(${test} PROPERTIES SKIP_RETURN_CODE 77)
    endif ()
  endforeach ()
endforeach ()

# Client/server: pvpython starts `mpiexec -np 2 pvserver`, connects, compares with builtin.
find_program(PVPYTHON_EXECUTABLE pvpython)
find_program(PVSERVER_EXECUTABLE pvserver)
if (PVPYTHON_EXECUTABLE AND PVSERVER_EXECUTABLE)
  add_test(NAME MaterialDeform.MPI.Server
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/TestParallelServer.py" "$<TARGET_FILE:MaterialDeformation>")
  set_tests_properties(MaterialDeform.MPI.Server PROPERTIES TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "Traceback;FAIL "
    ENVIRONMENT "MD_MPIEXEC=${MPIEXEC_EXECUTABLE};MD_PVSERVER=${PVSERVER_EXECUTABLE}")
  if (MATERIALDEFORM_HAVE_MUMPS)
    add_test(NAME MaterialDeform.MPI.Distributed.Server
      COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
              "${CMAKE_CURRENT_SOURCE_DIR}/TestParallelServer.py" "$<TARGET_FILE:MaterialDeformation>")
    set_tests_properties(MaterialDeform.MPI.Distributed.Server PROPERTIES TIMEOUT 300
      FAIL_REGULAR_EXPRESSION "Traceback;FAIL "
      ENVIRONMENT "MD_MPIEXEC=${MPIEXEC_EXECUTABLE};MD_PVSERVER=${PVSERVER_EXECUTABLE};MD_PARALLEL_SOLVER=Distributed")
  else ()
    add_test(NAME MaterialDeform.MPI.Distributed.Server
      COMMAND sh -c "echo 'skipped: this build has no MUMPS (MATERIALDEFORM_MUMPS)'; exit 77")
    set_tests_properties(MaterialDeform.MPI.Distributed.Server PROPERTIES SKIP_RETURN_CODE 77)
  endif ()
endif ()

# Sanitized build: pvpython, pvbatch (and mpiexec) load the instrumented plugin (ASan runtime preloaded).
materialdeform_sanitize_tests(HOST)
