# A workaround for Debian 13's ParaView CMake exports, used by the top-level CMakeLists.txt:
# included before find_package(ParaView); materialdeform_fix_python_exports() after it.
#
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

# After find_package(ParaView): points the touched targets at the files that are really there.
macro (materialdeform_fix_python_exports)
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
endmacro ()
