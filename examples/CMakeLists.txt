# Each example reproduces one of the paper's figures and asserts its measured point, so it
# doubles as a test: MaterialDeform.Example.fig01 ... (pictures and meshes in build/examples).
find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
set(examples
  fig01_tentacle
  fig02_pipeline
  fig04_bar
  fig10_anisotropic
  fig14_head
  fig15_limb
  fig16_cloth_letters)
foreach (script IN LISTS examples)
  string(SUBSTRING "${script}" 0 5 figure)
  add_test(NAME MaterialDeform.Example.${figure}
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/${script}.py"
            --plugin "$<TARGET_FILE:MaterialDeformation>" --output "${CMAKE_BINARY_DIR}/examples")
  set_tests_properties(MaterialDeform.Example.${figure} PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "Traceback")
endforeach ()
# Not a paper figure: the README's "Real meshes" picture (split patches, floating eyes).
add_test(NAME MaterialDeform.Example.real_meshes
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/real_meshes.py"
          --plugin "$<TARGET_FILE:MaterialDeformation>" --output "${CMAKE_BINARY_DIR}/examples")
set_tests_properties(MaterialDeform.Example.real_meshes PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "Traceback")

# Sanitized build: pvpython, pvbatch (and mpiexec) load the instrumented plugin (ASan runtime preloaded).
materialdeform_sanitize_tests(HOST)
