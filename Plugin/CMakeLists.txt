# The GUI part (only in a ParaView built with Qt): pqMaterialDeformBehavior, started when the
# plugin loads in `paraview`; pvpython and pvbatch load the same library and never start it.
set(_md_ui_interfaces)
set(_md_ui_sources)
if (PARAVIEW_USE_QT)
  find_package(${MATERIALDEFORM_QT} REQUIRED COMPONENTS Widgets)
  set(CMAKE_AUTOMOC ON)
  paraview_plugin_add_auto_start(
    CLASS_NAME pqMaterialDeformBehavior
    INTERFACES _md_ui_interfaces
    SOURCES _md_ui_sources)
  list(APPEND _md_ui_sources
    "${CMAKE_CURRENT_SOURCE_DIR}/pqMaterialDeformBehavior.cxx"
    "${CMAKE_CURRENT_SOURCE_DIR}/pqMaterialDeformBehavior.h")
endif ()

paraview_add_plugin(MaterialDeformation
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES MaterialDeform::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
  UI_INTERFACES ${_md_ui_interfaces}
  SOURCES ${_md_ui_sources}
  # MaterialDeform.xml first: AnisotropicDeform's proxy inherits from MaterialDeform's, and
  # the GUI aborts on a base proxy it has not seen yet.
  SERVER_MANAGER_XML
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/MaterialDeform.xml"
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/AnisotropicDeform.xml"
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/LearnStiffness.xml"
    "${CMAKE_CURRENT_SOURCE_DIR}/../xml/PaintStiffness.xml")
if (PARAVIEW_USE_QT)
  # The Euler <-> axis-angle conversions of the VTK-free core (the same code as the server's).
  target_link_libraries(MaterialDeformation PRIVATE MaterialDeformCore)
  target_include_directories(MaterialDeformation PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
endif ()

# ParaView 5.11 lists the plugins it can load by name (Tools > Manage Plugins,
# LoadDistributedPlugin) from the XML files named, one per line, in <bindir>/paraview.conf
# (vtkPVPluginTracker::LoadPluginConfigurationXMLs("paraview"), in paraview, pvpython, pvbatch
# and pvserver alike). Debian's paraview ships no paraview.conf, so we install one naming our
# MaterialDeformation.plugins.xml, by a path relative to the bin directory. Off by default
# when ParaView's prefix already has one (e.g. an upstream binary install): ours would replace it.
if (EXISTS "${ParaView_PREFIX_PATH}/${CMAKE_INSTALL_BINDIR}/paraview.conf")
  set(_md_conf_default OFF)
else ()
  set(_md_conf_default ON)
endif ()
option(MATERIALDEFORM_INSTALL_PARAVIEW_CONF
  "Install <bindir>/paraview.conf listing the plugin for ParaView's plugin manager" ${_md_conf_default})
if (MATERIALDEFORM_INSTALL_PARAVIEW_CONF)
  file(RELATIVE_PATH _md_plugins_xml "/prefix/${CMAKE_INSTALL_BINDIR}"
    "/prefix/${MATERIALDEFORM_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/MaterialDeformation.plugins.xml")
  file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/paraview.conf" CONTENT "${_md_plugins_xml}\n")
  install(
    FILES "${CMAKE_CURRENT_BINARY_DIR}/paraview.conf"
    DESTINATION "${CMAKE_INSTALL_BINDIR}"
    COMPONENT paraview_plugins)
endif ()
