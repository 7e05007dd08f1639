# VTK regression image tests reproducing the paper's figures. One executable; the first
# argument names the test. Each test asserts measured properties of the deformation and
# compares the rendering with Testing/Data/Baseline/<TestName>.png.
set(figure_tests
  TestFig1TentacleCurl
  TestFig4BarTwistBend
  TestFig10AnisotropicBar
  TestFig14ScaledHead)

set(figure_sources)
foreach (name IN LISTS figure_tests)
  list(APPEND figure_sources "${name}.cxx")
endforeach ()

# The test driver: dispatches on argv[1], disables floating point exceptions (Mesa
# llvmpipe raises SIGFPE otherwise).
set(figure_driver "${CMAKE_CURRENT_BINARY_DIR}/MaterialDeformFigureTests.cxx")
set(figure_declarations "")
set(figure_entries "")
foreach (name IN LISTS figure_tests)
  string(APPEND figure_declarations "int ${name}(int argc, char* argv[]);\n")
  string(APPEND figure_entries "  { \"${name}\", &${name} },\n")
endforeach ()
configure_file(MaterialDeformFigureTests.cxx.in "${figure_driver}" @ONLY)

add_executable(MaterialDeformFigureTests "${figure_driver}" ${figure_sources})
target_include_directories(MaterialDeformFigureTests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(MaterialDeformFigureTests
  PRIVATE
    MaterialDeform::Filters
    MaterialDeformCore
    VTK::CommonCore
    VTK::CommonDataModel
    VTK::FiltersSources
    VTK::InteractionStyle
    VTK::RenderingCore
    VTK::RenderingFreeType
    VTK::RenderingOpenGL2
    VTK::TestingRendering)
vtk_module_autoinit(TARGETS MaterialDeformFigureTests MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType)

set(figure_baselines "${CMAKE_CURRENT_SOURCE_DIR}/../Data/Baseline")
set(figure_output "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${figure_output}")
foreach (name IN LISTS figure_tests)
  add_test(NAME MaterialDeform.${name}
    COMMAND MaterialDeformFigureTests ${name} -V "${figure_baselines}/${name}.png" -T "${figure_output}")
  # VTK errors printed by the filter fail the test even if it returns 0.
  set_tests_properties(MaterialDeform.${name} PROPERTIES
    FAIL_REGULAR_EXPRESSION "(\n|^)ERROR: |ERR\\|"
    LABELS "MaterialDeform;Figures")
endforeach ()

# Sanitized build: Mesa unloads its llvmpipe driver (swrast_dri.so) before exit, and LeakSanitizer
# then reports the blocks only the driver's globals pointed to as leaks (2 x 56 bytes, the same
# with a bare vtkRenderWindow and none of this project's code). Preloading the driver keeps it
# mapped, so its globals stay roots: no report, and leak detection stays on for these tests.
set(mesa_driver)
if (NOT MATERIALDEFORM_SANITIZE STREQUAL "OFF")
  find_file(MATERIALDEFORM_MESA_SWRAST swrast_dri.so
    PATHS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri" "/usr/lib/dri" NO_DEFAULT_PATH)
  if (MATERIALDEFORM_MESA_SWRAST)
    set(mesa_driver PRELOAD "${MATERIALDEFORM_MESA_SWRAST}")
  endif ()
endif ()
materialdeform_sanitize_tests(${mesa_driver})
