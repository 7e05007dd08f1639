# CPack: a Debian package of the plugin for the release it is built on (cpack -G DEB in the
# build tree; .ci/package builds it and checks it in a fresh Debian root).
#
# Contents: the install components `paraview_plugins` (plugin, filters library, plugins XML,
# and what makes ParaView's plugin manager list it, see Plugin/CMakeLists.txt: on Debian 12
# bin/paraview.conf, on Debian 13 the link share/paraview/plugins/MaterialDeformation) and
# `python` (the `materialdeformation` package). Everything else (the test-only GUI plugin is
# not installed at all) stays out.
# Depends: the ParaView it was built against, to the minor version (plugins are not
# ABI-compatible across ParaView releases), from the version find_package(ParaView) found
# (Debian 12: >= 5.11, << 5.12; Debian 13: >= 5.13, << 5.14), plus what dpkg-shlibdeps finds
# (CHOLMOD, libstdc++...).
set(CPACK_PACKAGE_NAME "paraview-materialdeformation")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_VENDOR "MaterialDeformation developers")
set(CPACK_PACKAGE_CONTACT "MaterialDeformation maintainers <maintainers@users.noreply.materialdeformation.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Material-aware mesh deformation plugin for ParaView ${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}")
set(CPACK_PACKAGE_DESCRIPTION
  "ParaView plugin MaterialDeformation (Material Deform, Anisotropic Deform, Learn Stiffness, Paint Stiffness)\nand the Python package materialdeformation with its VTK filters.")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_INSTALL_CMAKE_PROJECTS
  "${CMAKE_BINARY_DIR};${PROJECT_NAME};paraview_plugins;/"
  "${CMAKE_BINARY_DIR};${PROJECT_NAME};python;/")
set(CPACK_STRIP_FILES ON)

math(EXPR _md_paraview_next_minor "${ParaView_VERSION_MINOR} + 1")
set(_md_pv_min "${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}")
set(_md_pv_max "${ParaView_VERSION_MAJOR}.${_md_paraview_next_minor}")
execute_process(COMMAND dpkg --print-architecture
  OUTPUT_VARIABLE _md_deb_arch OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if (NOT _md_deb_arch)
  set(_md_deb_arch "amd64")
endif ()
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE "${_md_deb_arch}")
set(CPACK_DEBIAN_FILE_NAME "${CPACK_PACKAGE_NAME}_${CPACK_PACKAGE_VERSION}_${_md_deb_arch}.deb")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_DEPENDS
  "paraview (>= ${_md_pv_min}), paraview (<< ${_md_pv_max}), python3-paraview (>= ${_md_pv_min}), python3-paraview (<< ${_md_pv_max})")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# dpkg-shlibdeps must find our own filters library (a private library in the plugin directory)
# when it scans the plugin and the Python extension that link it.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS
  "${CMAKE_BINARY_DIR}/${MATERIALDEFORM_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/MaterialDeformation")
# prerm: Python writes materialdeformation/__pycache__ when the package is first imported; dpkg
# does not know these files, so remove them with the package (what dh_python3's py3clean does).
configure_file("${CMAKE_CURRENT_LIST_DIR}/prerm.in" "${CMAKE_BINARY_DIR}/debian/prerm" @ONLY)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${CMAKE_BINARY_DIR}/debian/prerm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
