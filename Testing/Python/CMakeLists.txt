# pvpython tests: load the built plugin, drive the MaterialDeform proxy, assert numbers.
find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
set(python_tests
  TestMaterialDeformPython
  TestMaterialDeformCache
  TestMaterialDeformErrors
  TestMaterialDeformProgress)
foreach (name IN LISTS python_tests)
  add_test(NAME MaterialDeform.Python.${name}
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/${name}.py" "$<TARGET_FILE:MaterialDeformation>")
  set_tests_properties(MaterialDeform.Python.${name} PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "Traceback")
endforeach ()

# The same pvpython test with the plugin found through PV_PLUGIN_PATH (no explicit LoadPlugin).
add_test(NAME MaterialDeform.Python.PluginPath
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
          "${CMAKE_CURRENT_SOURCE_DIR}/TestMaterialDeformPython.py")
set_tests_properties(MaterialDeform.Python.PluginPath PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "Traceback"
  ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:MaterialDeformation>")
