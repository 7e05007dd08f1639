find_package(GTest REQUIRED)
add_executable(CoreTests
  TestBlendWeights.cxx
  TestDragSolver.cxx
  TestDualGraph.cxx
  TestErrors.cxx
  TestLearnStiffness.cxx
  TestMaterialDeformer.cxx
  TestPaintDistance.cxx
  TestPaintGirth.cxx
  TestPaintStiffness.cxx
  TestReference.cxx
  TestSparseSPDSolver.cxx
  TestStiffness.cxx)
target_link_libraries(CoreTests PRIVATE MaterialDeformCore GTest::gtest GTest::gtest_main)
gtest_discover_tests(CoreTests TEST_PREFIX "Core.")
