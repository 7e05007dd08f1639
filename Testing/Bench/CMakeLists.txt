# Performance benchmark of the core (run it by hand on a Release build; it is not a timed
# test). Bench.Smoke only checks that the smallest cases run. The torus soup rows weld their
# input with the filters' own code (Triangulate, WeldPoints, VertexPositions of the module's
# private header vtkMaterialDeformAdapter.h).
add_executable(bench bench.cxx)
target_include_directories(bench PRIVATE "${PROJECT_SOURCE_DIR}/Filters")
target_link_libraries(bench PRIVATE MaterialDeformCore MaterialDeform::Filters VTK::CommonCore VTK::CommonDataModel)
add_test(NAME Bench.Smoke COMMAND bench --max-faces 3000 --updates 2)

# Learning stiffness from poses (cat, 9 poses; linearity in faces and poses).
add_executable(bench_learn bench_learn.cxx)
target_link_libraries(bench_learn PRIVATE MaterialDeformCore)

# Drag solver (docs/method.md, Drag) on the cat: one drag update per solver and functional.
add_executable(bench_drag bench_drag.cxx)
target_link_libraries(bench_drag PRIVATE MaterialDeformCore)

materialdeform_sanitize_tests()
if (NOT MATERIALDEFORM_SANITIZE STREQUAL "OFF")
  # bench holds the core twice: its own static copy (for the shapes the filters do not use) and
  # the one inside the filters library it needs for the soup rows' weld. The definitions are the
  # same, but ASan reports the duplicated globals as an ODR violation.
  set_property(TEST Bench.Smoke APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_odr_violation=0")
endif ()
