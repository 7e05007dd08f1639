find_package(GTest REQUIRED)
add_executable(CoreTests TestCore.cxx)
target_link_libraries(CoreTests PRIVATE MaterialDeformCore GTest::gtest GTest::gtest_main)
gtest_discover_tests(CoreTests TEST_PREFIX "Core.")
