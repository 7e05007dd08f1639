cmake_minimum_required(VERSION 3.12)
# C is required: ParaView's config runs FindMPI/FindHDF5 C checks.
project(MaterialDeformation VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()
option(MATERIALDEFORM_USE_CHOLMOD "Build the CHOLMOD backend of the solver seam (benchmark comparison)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(ParaView REQUIRED)
include(GNUInstallDirs)
include(CTest)
set(BUILD_SHARED_LIBS ON) # otherwise the plugin is a static archive

# VTK-free numerical core (its own library, unit-tested and benchmarked on its own).
add_subdirectory(Filters/Core)

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS ${plugins}
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}")

if (BUILD_TESTING)
  add_subdirectory(Testing)
  add_subdirectory(examples)
endif ()
