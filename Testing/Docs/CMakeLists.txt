# The README's (and docs/'s) code blocks, run as written (TestReadmeExamples.py says how).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
add_test(NAME MaterialDeform.Docs.ReadmeExamples
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestReadmeExamples.py"
          --source-dir "${PROJECT_SOURCE_DIR}" --plugin "$<TARGET_FILE:MaterialDeformation>"
          --pvpython "${PVPYTHON_EXECUTABLE}")
# Open MPI refuses root and more ranks than cores unless told (the README's mpiexec block).
set_tests_properties(MaterialDeform.Docs.ReadmeExamples PROPERTIES TIMEOUT 900
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;PYTHONPATH=${CMAKE_BINARY_DIR}/${PARAVIEW_PYTHONPATH}")
# (PYTHONPATH: the README's environment line for the wrapped classes, "VTK in Python".)

# The quick start's demo, which writes the README's first picture (Data/Images/tentacle_demo.png
# is a copy of its demo.png) and checks that the material moves the curl toward the tip.
add_test(NAME MaterialDeform.Docs.Demo
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering "${PROJECT_SOURCE_DIR}/Data/demo.py"
          "$<TARGET_FILE:MaterialDeformation>" "${CMAKE_BINARY_DIR}/Testing/Temporary/demo")
set_tests_properties(MaterialDeform.Docs.Demo PROPERTIES TIMEOUT 300 FAIL_REGULAR_EXPRESSION "Traceback")

# Sanitized build: pvpython (and mpiexec) load the instrumented plugin (ASan runtime preloaded).
materialdeform_sanitize_tests(HOST)
