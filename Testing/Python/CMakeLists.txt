# pvpython tests: load the built plugin, drive the MaterialDeform proxy, assert numbers.
find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
set(python_tests
  TestMaterialDeformPython
  TestMaterialDeformCache
  TestMaterialDeformErrors
  TestMaterialDeformProgress
  TestAnisotropicDeform
  TestRegionOfInterest
  TestTraceAndState
  TestActiveAnchor
  TestDrag
  TestLearnStiffnessPython
  TestLearnStiffnessErrors
  TestLearnStiffnessProgress
  TestLearnStiffnessCat
  TestPaintStiffness
  TestRealMeshes
  TestRealMeshesLearnPaint)
foreach (name IN LISTS python_tests)
  add_test(NAME MaterialDeform.Python.${name}
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/${name}.py" "$<TARGET_FILE:MaterialDeformation>")
  set_tests_properties(MaterialDeform.Python.${name} PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "Traceback")
endforeach ()

# LearnStiffness tests write their scratch meshes under the build tree; the cat test exits with
# 125 (ctest: skipped) when ../shared/data/sumner/cat-poses is absent.
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/Temporary")
foreach (name IN ITEMS TestLearnStiffnessPython TestLearnStiffnessErrors TestLearnStiffnessProgress TestLearnStiffnessCat
                       TestRealMeshesLearnPaint)
  set_property(TEST MaterialDeform.Python.${name} APPEND PROPERTY
    ENVIRONMENT "LEARN_TEST_DIR=${CMAKE_BINARY_DIR}/Testing/Temporary")
endforeach ()
set_tests_properties(MaterialDeform.Python.TestLearnStiffnessCat MaterialDeform.Python.TestRealMeshes
  PROPERTIES SKIP_RETURN_CODE 125)

# The same pvpython test with the plugin found through PV_PLUGIN_PATH (no explicit LoadPlugin).
add_test(NAME MaterialDeform.Python.PluginPath
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
          "${CMAKE_CURRENT_SOURCE_DIR}/TestMaterialDeformPython.py")
set_tests_properties(MaterialDeform.Python.PluginPath PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "Traceback"
  ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:MaterialDeformation>")

# The Python-wrapped classes (package `materialdeformation`, Plugin/Python), found as the README
# says: the build tree's Python directory on PYTHONPATH and nothing else.
if (TARGET vtkMaterialDeformFiltersPython)
  set(_md_pythonpath "PYTHONPATH=${CMAKE_BINARY_DIR}/${PARAVIEW_PYTHONPATH}")
  # A plain VTK pipeline against the proxies' output (1e-12 relative), in pvbatch.
  find_program(PVBATCH_EXECUTABLE pvbatch)
  if (PVBATCH_EXECUTABLE)
    set(_md_wrapped_runner "${PVBATCH_EXECUTABLE}")
  else ()
    set(_md_wrapped_runner "${PVPYTHON_EXECUTABLE}")
  endif ()
  add_test(NAME MaterialDeform.Python.TestWrappedPipeline
    COMMAND "${_md_wrapped_runner}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/TestWrappedPipeline.py" "$<TARGET_FILE:MaterialDeformation>")
  set_tests_properties(MaterialDeform.Python.TestWrappedPipeline PROPERTIES TIMEOUT 300 ENVIRONMENT "${_md_pythonpath}"
    PASS_REGULAR_EXPRESSION "WRAPPED-PIPELINE-OK" FAIL_REGULAR_EXPRESSION "WRAPPED-PIPELINE-FAILED;Traceback")
  # A VTK regression image test of the wrapped classes, in pvpython.
  add_test(NAME MaterialDeform.Python.TestWrappedRender
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/TestWrappedRender.py"
            "${CMAKE_CURRENT_SOURCE_DIR}/../Data/Baseline/TestWrappedRender.png" "${CMAKE_BINARY_DIR}/Testing/Temporary")
  set_tests_properties(MaterialDeform.Python.TestWrappedRender PROPERTIES TIMEOUT 300 ENVIRONMENT "${_md_pythonpath}"
    PASS_REGULAR_EXPRESSION "WRAPPED-RENDER-OK" FAIL_REGULAR_EXPRESSION "WRAPPED-RENDER-FAILED;Traceback")
endif ()

# The GUI: `paraview` loads the plugin at start-up and applies the filters (under Xvfb). --dr
# (no user settings): a plugin auto-loaded from the user's settings (e.g. another build's) would
# be used instead of this build's.
find_program(PARAVIEW_EXECUTABLE paraview)
if (PARAVIEW_EXECUTABLE)
  add_test(NAME MaterialDeform.GUI.LoadPlugin
    COMMAND "${PARAVIEW_EXECUTABLE}" --dr "--plugin-search-paths=$<TARGET_FILE_DIR:MaterialDeformation>"
            --plugins=MaterialDeformation "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUILoadPlugin.py" --exit)
  set_tests_properties(MaterialDeform.GUI.LoadPlugin PROPERTIES TIMEOUT 300
    PASS_REGULAR_EXPRESSION "GUI-PLUGIN-OK" FAIL_REGULAR_EXPRESSION "GUI-PLUGIN-FAILED;Aborting;Traceback")
  # Drag with the handle widget; the render view with the widget against a baseline image.
  add_test(NAME MaterialDeform.GUI.Drag
    COMMAND "${PARAVIEW_EXECUTABLE}" --dr "--plugin-search-paths=$<TARGET_FILE_DIR:MaterialDeformation>"
            --plugins=MaterialDeformation "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUIDrag.py" --exit)
  set_tests_properties(MaterialDeform.GUI.Drag PROPERTIES TIMEOUT 300
    ENVIRONMENT "GUI_DRAG_BASELINE=${CMAKE_CURRENT_SOURCE_DIR}/../Data/Baseline/TestGUIDrag.png;GUI_DRAG_OUTPUT=${CMAKE_BINARY_DIR}/Testing/Temporary"
    PASS_REGULAR_EXPRESSION "GUI-DRAG-OK" FAIL_REGULAR_EXPRESSION "GUI-DRAG-FAILED;Aborting;Traceback")
  # The same GUI session connected to a separate pvserver (client/server: AnchorCentroids is
  # pulled from the server, the corrected TargetPosition pushed to it).
  find_program(PVSERVER_EXECUTABLE pvserver)
  if (PVSERVER_EXECUTABLE)
    add_test(NAME MaterialDeform.GUI.DragClientServer
      COMMAND "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/RunGUIClientServer.py" "${PVSERVER_EXECUTABLE}"
              "${PARAVIEW_EXECUTABLE}" "$<TARGET_FILE_DIR:MaterialDeformation>" "${CMAKE_CURRENT_SOURCE_DIR}/TestGUIDrag.py")
    set_tests_properties(MaterialDeform.GUI.DragClientServer PROPERTIES TIMEOUT 300
      ENVIRONMENT "GUI_DRAG_BASELINE=${CMAKE_CURRENT_SOURCE_DIR}/../Data/Baseline/TestGUIDrag.png;GUI_DRAG_OUTPUT=${CMAKE_BINARY_DIR}/Testing/Temporary/ClientServer;GUI_DRAG_EXPECT_REMOTE=1"
      PASS_REGULAR_EXPRESSION "GUI-DRAG-OK" FAIL_REGULAR_EXPRESSION "GUI-DRAG-FAILED;Aborting;Traceback")
    file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/Temporary/ClientServer")
  endif ()
  # The same session, then the properties panel (with the handle widget's group) against a
  # baseline image: captured by the test-only plugin MaterialDeformGUITesting (Testing/GUI),
  # which quits the application (no --exit).
  if (TARGET MaterialDeformGUITesting)
    # The whole main window differs between ParaView 5.11 (Qt 5, Debian 12) and 5.13 (Qt 6,
    # Debian 13: other toolbars, fonts and widget sizes), so 5.13 has its own baseline.
    if (ParaView_VERSION VERSION_GREATER_EQUAL "5.13")
      set(gui_panel_baseline "TestGUIPanel-5.13.png")
    else ()
      set(gui_panel_baseline "TestGUIPanel.png")
    endif ()
    add_test(NAME MaterialDeform.GUI.Panel
      COMMAND "${PARAVIEW_EXECUTABLE}" --dr
              "--plugin-search-paths=$<TARGET_FILE_DIR:MaterialDeformation>,$<TARGET_FILE_DIR:MaterialDeformGUITesting>"
              --plugins=MaterialDeformation,MaterialDeformGUITesting
              "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUIDrag.py")
    set_tests_properties(MaterialDeform.GUI.Panel PROPERTIES TIMEOUT 180
      ENVIRONMENT "GUI_DRAG_BASELINE=${CMAKE_CURRENT_SOURCE_DIR}/../Data/Baseline/TestGUIDrag.png;GUI_DRAG_OUTPUT=${CMAKE_BINARY_DIR}/Testing/Temporary;MATERIALDEFORM_GUI_PANEL_BASELINE=${CMAKE_CURRENT_SOURCE_DIR}/../Data/Baseline/${gui_panel_baseline};MATERIALDEFORM_GUI_PANEL_OUTPUT=${CMAKE_BINARY_DIR}/Testing/Temporary"
      PASS_REGULAR_EXPRESSION "GUI-PANEL-OK"
      FAIL_REGULAR_EXPRESSION "GUI-PANEL-FAILED;GUI-DRAG-FAILED;Aborting;Traceback")
  endif ()
endif ()

# Sanitized build: pvpython and paraview load the instrumented plugin (ASan runtime preloaded).
materialdeform_sanitize_tests(HOST)
