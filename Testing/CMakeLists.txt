add_subdirectory(Core)
add_subdirectory(Cxx)
add_subdirectory(Bench)
if (PARAVIEW_USE_QT)
  # The test-only GUI plugin that captures the properties panel (Testing/GUI).
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/GUI/paraview.plugin"
    PROVIDES_PLUGINS gui_testing_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    PLUGINS ${gui_testing_plugins}
    TARGET MaterialDeformGUITesting_plugins
    PLUGINS_COMPONENT testing
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}")
endif ()
add_subdirectory(Python)
add_subdirectory(Parallel)
add_subdirectory(Hostile)
add_subdirectory(Docs)
