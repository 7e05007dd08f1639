cmake_minimum_required(VERSION 3.12)
# C is required: ParaView's config runs FindMPI/FindHDF5 C checks.
project(MaterialDeformation VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()
option(MATERIALDEFORM_USE_CHOLMOD "Build the CHOLMOD backend of the solver seam (benchmark comparison)" ON)

# Robustness builds (see README, "Sanitizers, valgrind, fuzzing").
# MATERIALDEFORM_SANITIZE=address-undefined compiles and links this project's own targets (core,
# filters module, plugin, tests, benchmarks) with ASan + UBSan; ParaView and VTK stay as installed.
# MATERIALDEFORM_FUZZ=ON (clang only) builds just the core, its gtests and the libFuzzer target
# Testing/Fuzz, all with ASan + UBSan and fuzzer coverage; ParaView is not needed for it.
set(MATERIALDEFORM_SANITIZE "OFF" CACHE STRING "Sanitizers for this project's own targets: OFF or address-undefined")
set_property(CACHE MATERIALDEFORM_SANITIZE PROPERTY STRINGS "OFF" "address-undefined")
option(MATERIALDEFORM_FUZZ "Build only the core, its tests and the libFuzzer target (clang; implies address-undefined)" OFF)
if (MATERIALDEFORM_FUZZ)
  if (NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MATERIALDEFORM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
      "-DCMAKE_C_COMPILER=clang (packages clang and libclang-rt-14-dev on Debian 12, libclang-rt-dev on 13)")
  endif ()
  set(MATERIALDEFORM_SANITIZE "address-undefined" CACHE STRING "" FORCE)
endif ()
if (MATERIALDEFORM_SANITIZE STREQUAL "address-undefined")
  set(MATERIALDEFORM_SANITIZE_FLAGS
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # Directory scope: every target defined below (all of them ours); imported ParaView/VTK
  # targets and the find_package try_compiles above are not affected.
  add_compile_options(${MATERIALDEFORM_SANITIZE_FLAGS})
  add_link_options(${MATERIALDEFORM_SANITIZE_FLAGS})
  # pvpython and paraview are not instrumented: loading the instrumented plugin into them needs
  # the ASan runtime preloaded (it must come first in the library list). Testing/Python uses it.
  if (CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(_asan_runtime_name "libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so")
  else ()
    set(_asan_runtime_name "libasan.so")
  endif ()
  execute_process(COMMAND "${CMAKE_CXX_COMPILER}" "-print-file-name=${_asan_runtime_name}"
    OUTPUT_VARIABLE _asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(MATERIALDEFORM_ASAN_RUNTIME "${_asan_runtime}" REALPATH)
  if (NOT EXISTS "${MATERIALDEFORM_ASAN_RUNTIME}")
    message(FATAL_ERROR "MATERIALDEFORM_SANITIZE: the ASan runtime ${_asan_runtime_name} was not found")
  endif ()
  message(STATUS "MATERIALDEFORM_SANITIZE: ASan + UBSan on this project's targets; runtime ${MATERIALDEFORM_ASAN_RUNTIME}")
elseif (NOT MATERIALDEFORM_SANITIZE STREQUAL "OFF")
  message(FATAL_ERROR "MATERIALDEFORM_SANITIZE must be OFF or address-undefined (it is ${MATERIALDEFORM_SANITIZE})")
endif ()

# Called at the end of a test directory's CMakeLists: in a sanitized build, sets the
# sanitizer environment of every test defined there (and MATERIALDEFORM_SANITIZED=1, which
# timing checks read to skip themselves). HOST: the tests run an uninstrumented program
# (pvpython, paraview) that loads the instrumented plugin: preload the ASan runtime and switch
# leak detection off (Python, VTK and Qt keep their allocations to exit by design).
# PRELOAD <libs>: also preload these (after the ASan runtime, which must come first).
# Native test executables keep ASan's defaults, leak detection included.
function (materialdeform_sanitize_tests)
  cmake_parse_arguments(PARSE_ARGV 0 arg "HOST" "" "TESTS;PRELOAD")
  if (MATERIALDEFORM_SANITIZE STREQUAL "OFF")
    return ()
  endif ()
  set(tests ${arg_TESTS})
  if (NOT tests)
    get_property(tests DIRECTORY PROPERTY TESTS)
  endif ()
  set(env "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1" "MATERIALDEFORM_SANITIZED=1")
  if (arg_HOST OR arg_PRELOAD)
    list(JOIN arg_PRELOAD ":" preload)
    if (preload)
      string(PREPEND preload ":")
    endif ()
    list(APPEND env "LD_PRELOAD=${MATERIALDEFORM_ASAN_RUNTIME}${preload}")
  endif ()
  if (arg_HOST)
    list(APPEND env "ASAN_OPTIONS=detect_leaks=0")
  endif ()
  foreach (test IN LISTS tests)
    set_property(TEST "${test}" APPEND PROPERTY ENVIRONMENT ${env})
  endforeach ()
endfunction ()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(CTest)
if (MATERIALDEFORM_FUZZ)
  # Coverage feedback for libFuzzer in the core as well (the target links -fsanitize=fuzzer).
  add_compile_options(-fsanitize=fuzzer-no-link)
  # One thread in the core: libFuzzer's coverage then depends on the input only, so the fixed-seed
  # CI run (Testing/Fuzz) is reproducible.
  add_compile_definitions(MDCORE_SERIAL)
  add_subdirectory(Filters/Core)
  if (BUILD_TESTING)
    add_subdirectory(Testing/Core)
    add_subdirectory(Testing/Fuzz)
  endif ()
  return()
endif ()
# Debian 13: a workaround for ParaView's Python CMake exports there (see the file).
include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/ParaViewPythonExports.cmake")
find_package(ParaView REQUIRED)
# Install in ParaView's own layout whatever the prefix (Debian: lib/x86_64-linux-gnu), so that
# `cmake --install --prefix /usr` and the .deb put the plugin where ParaView looks for it by name.
# The build tree follows the same layout (paraview_plugin_build uses it for both).
file(RELATIVE_PATH _md_paraview_libdir "${ParaView_PREFIX_PATH}" "${ParaView_DIR}/../..")
set(MATERIALDEFORM_INSTALL_LIBDIR "${_md_paraview_libdir}" CACHE PATH
  "Library directory of the plugin, relative to the prefix (default: ParaView's)")
materialdeform_fix_python_exports()
if (_md_python_target_fixes)
  list(LENGTH _md_python_target_fixes _md_count)
  message(STATUS "ParaView's Python module targets: ${_md_count} IMPORTED_LOCATIONs set to the installed *.cpython-*.so files")
endif ()
# The Qt ParaView's GUI was built with: Qt 5 for ParaView 5.11 (Debian 12), Qt 6 for 5.13
# (Debian 13). ParaView >= 5.12 says which in PARAVIEW_QT_MAJOR_VERSION; 5.11 is Qt 5 only.
if (DEFINED PARAVIEW_QT_MAJOR_VERSION)
  set(MATERIALDEFORM_QT "Qt${PARAVIEW_QT_MAJOR_VERSION}")
else ()
  set(MATERIALDEFORM_QT "Qt5")
endif ()
include(GNUInstallDirs)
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
  LIBRARY_DESTINATION "${MATERIALDEFORM_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
  # Runtime files only, all in one install component (`python` has the rest): no
  # headers; the plugins XML goes with the plugin, not to "development".
  PLUGINS_COMPONENT paraview_plugins
  INSTALL_HEADERS OFF
  TARGET_COMPONENT paraview_plugins
  # <plugins>/MaterialDeformation.plugins.xml: lists the plugin for ParaView's plugin manager
  # (read through bin/paraview.conf on Debian 12; Debian 13 lists the plugin through a link in
  # share/paraview/plugins instead, see Plugin/CMakeLists.txt).
  PLUGINS_FILE_NAME "MaterialDeformation.plugins.xml")

# Python wrapping of the filters module: `from materialdeformation import vtkMaterialDeform`
# in pvpython, pvbatch and Debian's python3 (where ParaView's vtkmodules live).
if (PARAVIEW_USE_PYTHON)
  add_subdirectory(Plugin/Python)
endif ()

if (BUILD_TESTING)
  add_subdirectory(Testing)
  add_subdirectory(examples)
endif ()

# Debian package (cpack -G DEB in the build tree; .ci/package builds and checks it).
include(Plugin/Packaging.cmake)
