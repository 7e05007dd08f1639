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
# Debian 13 (ParaView 5.13.2, python3-paraview 5.13.2+dfsg-3) ships ParaView's and VTK's Python
# extension modules as e.g. vtkmodules/vtkCommonCore.cpython-313-x86_64-linux-gnu.so, while its
# CMake exports (VTKPython-, ParaViewPython- and ParaViewPythonIncubator-targets-debug.cmake)
# name them vtkCommonCore.so: their existence check makes find_package(ParaView) a fatal error.
# Before the config is read, each such check is skipped (CMake >= 3.28 skips the files of a
# target whose _cmake_import_check_xcframework_for_<target> is a directory); after it, the
# targets' IMPORTED_LOCATION is set to the file that is really there. Only targets whose named
# file is missing and whose <name>.cpython-*.so exists are touched: a no-op on Debian 12
# (ParaView 5.11's exports name the files it installs) and on a fixed package.
set(_md_python_target_fixes)
if (CMAKE_VERSION VERSION_GREATER_EQUAL "3.28")
  set(_md_pv_dirs)
  if (ParaView_DIR)
    list(APPEND _md_pv_dirs "${ParaView_DIR}")
  endif ()
  foreach (_md_prefix IN LISTS CMAKE_PREFIX_PATH CMAKE_SYSTEM_PREFIX_PATH)
    file(GLOB _md_found LIST_DIRECTORIES TRUE
      "${_md_prefix}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-*" "${_md_prefix}/lib/cmake/paraview-*")
    foreach (_md_dir IN LISTS _md_found)
      get_filename_component(_md_dir "${_md_dir}" REALPATH)
      list(APPEND _md_pv_dirs "${_md_dir}")
    endforeach ()
  endforeach ()
  list(REMOVE_DUPLICATES _md_pv_dirs)
  foreach (_md_dir IN LISTS _md_pv_dirs)
    file(GLOB _md_exports "${_md_dir}/*Python*-targets-*.cmake" "${_md_dir}/vtk/*Python*-targets-*.cmake")
    foreach (_md_export IN LISTS _md_exports)
      # The export's _IMPORT_PREFIX: 4 levels above paraview-5.13/, 5 above paraview-5.13/vtk/.
      get_filename_component(_md_prefix "${_md_export}" DIRECTORY)
      get_filename_component(_md_prefix "${_md_prefix}" REALPATH)
      if (_md_prefix MATCHES "/vtk$")
        get_filename_component(_md_prefix "${_md_prefix}" DIRECTORY)
      endif ()
      foreach (_md_i RANGE 1 4)
        get_filename_component(_md_prefix "${_md_prefix}" DIRECTORY)
      endforeach ()
      string(REGEX MATCH "-([A-Za-z]+)\\.cmake$" _md_config "${_md_export}")
      string(TOUPPER "${CMAKE_MATCH_1}" _md_config)
      file(STRINGS "${_md_export}" _md_lines REGEX "^list\\(APPEND _cmake_import_check_files_for_")
      foreach (_md_line IN LISTS _md_lines)
        if (NOT _md_line MATCHES "_cmake_import_check_files_for_([^ ]+) \"\\\$\\{_IMPORT_PREFIX\\}([^\"]+)\\.so\"")
          continue ()
        endif ()
        set(_md_target "${CMAKE_MATCH_1}")
        set(_md_named "${_md_prefix}${CMAKE_MATCH_2}")
        if (EXISTS "${_md_named}.so")
          continue ()
        endif ()
        file(GLOB _md_real "${_md_named}.cpython-*.so")
        list(LENGTH _md_real _md_count)
        if (_md_count EQUAL 1)
          get_filename_component(_md_real_dir "${_md_real}" DIRECTORY)
          set("_cmake_import_check_xcframework_for_${_md_target}" "${_md_real_dir}")
          list(APPEND _md_python_target_fixes "${_md_target}|${_md_config}|${_md_real}")
        endif ()
      endforeach ()
    endforeach ()
  endforeach ()
endif ()
find_package(ParaView REQUIRED)
foreach (_md_fix IN LISTS _md_python_target_fixes)
  string(REPLACE "|" ";" _md_fix "${_md_fix}")
  list(GET _md_fix 0 _md_target)
  list(GET _md_fix 1 _md_config)
  list(GET _md_fix 2 _md_real)
  unset("_cmake_import_check_xcframework_for_${_md_target}")
  if (TARGET "${_md_target}")
    set_target_properties("${_md_target}" PROPERTIES "IMPORTED_LOCATION_${_md_config}" "${_md_real}")
  endif ()
endforeach ()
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
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}")

if (BUILD_TESTING)
  add_subdirectory(Testing)
  add_subdirectory(examples)
endif ()
