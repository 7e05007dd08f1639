# The VTK-free numerical core: plain C++17 + Eigen (+ CHOLMOD when asked for).
add_library(MaterialDeformCore STATIC
  BlendWeights.cxx
  DualGraph.cxx
  LearnStiffness.cxx
  MaterialDeformer.cxx
  Shapes.cxx
  SparseSPDSolver.cxx
  Stiffness.cxx
  Transforms.cxx)
set_target_properties(MaterialDeformCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(MaterialDeformCore PUBLIC cxx_std_17)
target_include_directories(MaterialDeformCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(MaterialDeformCore PUBLIC Eigen3::Eigen)
if (MATERIALDEFORM_USE_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
  target_include_directories(MaterialDeformCore PRIVATE "${CHOLMOD_INCLUDE_DIR}")
  target_link_libraries(MaterialDeformCore PRIVATE "${CHOLMOD_LIBRARY}")
  target_compile_definitions(MaterialDeformCore PRIVATE MDCORE_HAVE_CHOLMOD)
endif ()
