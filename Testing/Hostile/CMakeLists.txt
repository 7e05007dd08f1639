# Hostile meshes and parameters for every filter (corpus in data/, written by make_corpus.py).
# The test runs the cases in a child pvpython and reports a crash or a hang (no result within
# HOSTILE_CASE_TIMEOUT seconds) of a case as its failure.
add_test(NAME MaterialDeform.Hostile.Inputs
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
          "${CMAKE_CURRENT_SOURCE_DIR}/TestHostileInputs.py" "$<TARGET_FILE:MaterialDeformation>")
set_tests_properties(MaterialDeform.Hostile.Inputs PROPERTIES TIMEOUT 300
  FAIL_REGULAR_EXPRESSION "Traceback"
  ENVIRONMENT "HOSTILE_PVPYTHON=${PVPYTHON_EXECUTABLE};HOSTILE_CASE_TIMEOUT=40")

# Sanitized build: pvpython, pvbatch (and mpiexec) load the instrumented plugin (ASan runtime preloaded).
materialdeform_sanitize_tests(HOST)
