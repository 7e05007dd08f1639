# Builds the test-only GUI plugin (Testing/GUI). Added with EXCLUDE_FROM_ALL from Testing/ so
# that its install rules (paraview_plugin_build always makes some) stay out of `cmake --install`
# and the package; Testing/CMakeLists.txt builds it with `all` all the same.
paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../paraview.plugin"
  PROVIDES_PLUGINS gui_testing_plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS ${gui_testing_plugins}
  TARGET MaterialDeformGUITesting_plugins
  PLUGINS_COMPONENT testing
  INSTALL_HEADERS OFF
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${MATERIALDEFORM_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}")
