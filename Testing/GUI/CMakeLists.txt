# A test-only GUI plugin for MaterialDeform.GUI.Drag: ParaView 5.11's Qt test playback compares
# only views (pqCoreTestUtility::CompareImage(QWidget*) calls qFatal for any other widget), so
# this captures the properties panel itself. Loaded only by that test; inactive unless
# MATERIALDEFORM_GUI_PANEL_BASELINE is set.
find_package(${MATERIALDEFORM_QT} REQUIRED COMPONENTS Widgets)
set(CMAKE_AUTOMOC ON)
paraview_plugin_add_auto_start(
  CLASS_NAME pqMaterialDeformGUITesting
  INTERFACES _interfaces
  SOURCES _sources)
paraview_add_plugin(MaterialDeformGUITesting
  VERSION "${PROJECT_VERSION}"
  UI_INTERFACES ${_interfaces}
  SOURCES ${_sources} pqMaterialDeformGUITesting.cxx pqMaterialDeformGUITesting.h)
target_link_libraries(MaterialDeformGUITesting PRIVATE ParaView::pqCore ParaView::pqComponents)
