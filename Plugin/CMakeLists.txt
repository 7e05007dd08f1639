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

# Where ParaView finds the plugins it lists by name (Tools > Manage Plugins, LoadDistributedPlugin)
# without a path or environment variable differs between the Debian releases:
#
# Debian 12 (ParaView 5.11): it reads the XML files named, one per line, in <bindir>/paraview.conf
# (vtkPVPluginTracker::LoadPluginConfigurationXMLs("paraview"), in paraview, pvpython, pvbatch
# and pvserver alike). Debian's paraview ships no paraview.conf, so we install one naming our
# MaterialDeformation.plugins.xml, by a path relative to the bin directory. Off by default
# when ParaView's prefix already has one (e.g. an upstream binary install): ours would replace it.
#
# Debian 13 (ParaView 5.13): Debian's ParaView reads only its own
# <libdir>/paraview-5.13/paraview.conf (a file of the `paraview` package, so not ours to edit),
# never <bindir>/paraview.conf. Besides its plugins XML, that file names a directory,
# /usr/share/paraview/plugins (Debian's PARAVIEW_PLUGIN_CONF_EXTRA_PATHS), in which ParaView
# lists, without loading them, the plugins it finds as <dir>/<name>/<name>.so. There we install
# a symbolic link MaterialDeformation -> our plugin directory (relative, so the link works under
# any prefix, and $ORIGIN still finds the filters library beside the plugin); no paraview.conf.
set(_md_paraview_libdir_conf
  "${ParaView_PREFIX_PATH}/${MATERIALDEFORM_INSTALL_LIBDIR}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/paraview.conf")
set(_md_listing_dir "")
if (EXISTS "${_md_paraview_libdir_conf}")
  file(STRINGS "${_md_paraview_libdir_conf}" _md_conf_lines)
  foreach (_md_line IN LISTS _md_conf_lines)
    # An absolute line not naming an XML file is a plugin directory; only one under ParaView's
    # prefix can be installed into with `cmake --install --prefix`.
    if (IS_ABSOLUTE "${_md_line}" AND NOT _md_line MATCHES "\\.xml$" AND NOT _md_listing_dir)
      file(RELATIVE_PATH _md_rel "${ParaView_PREFIX_PATH}" "${_md_line}")
      if (NOT _md_rel MATCHES "^\\.\\./")
        set(_md_listing_dir "${_md_rel}")
      endif ()
    endif ()
  endforeach ()
endif ()
if (EXISTS "${ParaView_PREFIX_PATH}/${CMAKE_INSTALL_BINDIR}/paraview.conf")
  set(_md_conf_default OFF)
else ()
  set(_md_conf_default ON)
endif ()
option(MATERIALDEFORM_INSTALL_PARAVIEW_CONF
  "Install <bindir>/paraview.conf listing the plugin for ParaView's plugin manager (not where ParaView reads its conf from its library directory: Debian 13)" ${_md_conf_default})
if (EXISTS "${_md_paraview_libdir_conf}")
  # Debian 13: <bindir>/paraview.conf would not be read.
  if (_md_listing_dir)
    message(STATUS "ParaView lists the plugins in ${ParaView_PREFIX_PATH}/${_md_listing_dir} (named in ${_md_paraview_libdir_conf}): installing a link MaterialDeformation there")
    file(RELATIVE_PATH _md_link_target "/prefix/${_md_listing_dir}"
      "/prefix/${MATERIALDEFORM_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/MaterialDeformation")
    # The link, made in the build tree at the same relative place (the build tree has ParaView's
    # layout), so it resolves there too; install(FILES) installs it as a link.
    file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/${_md_listing_dir}")
    file(CREATE_LINK "${_md_link_target}" "${CMAKE_BINARY_DIR}/${_md_listing_dir}/MaterialDeformation" SYMBOLIC)
    install(
      FILES "${CMAKE_BINARY_DIR}/${_md_listing_dir}/MaterialDeformation"
      DESTINATION "${_md_listing_dir}"
      COMPONENT paraview_plugins)
  else ()
    message(WARNING "${_md_paraview_libdir_conf} names no plugin directory under ${ParaView_PREFIX_PATH}: ParaView's plugin manager will not list MaterialDeformation (load it by path)")
  endif ()
elseif (MATERIALDEFORM_INSTALL_PARAVIEW_CONF)
  # Debian 12.
  file(RELATIVE_PATH _md_plugins_xml "/prefix/${CMAKE_INSTALL_BINDIR}"
    "/prefix/${MATERIALDEFORM_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/MaterialDeformation.plugins.xml")
  file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/paraview.conf" CONTENT "${_md_plugins_xml}\n")
  install(
    FILES "${CMAKE_CURRENT_BINARY_DIR}/paraview.conf"
    DESTINATION "${CMAKE_INSTALL_BINDIR}"
    COMPONENT paraview_plugins)
endif ()
