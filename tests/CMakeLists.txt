# Shared test support, linked into every module's test program.
add_library(fesctl_test_support OBJECT support/allocation_counter.cpp)
target_include_directories(fesctl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
fesctl_warnings(fesctl_test_support)
fesctl_sanitize(fesctl_test_support)

# The support's own tests: the allocation guard must see what it claims to count.
add_executable(fesctl_test_support_tests support/allocation_counter_test.cpp)
target_link_libraries(fesctl_test_support_tests PRIVATE fesctl_test_support Eigen3::Eigen
                      Threads::Threads GTest::gtest GTest::gtest_main)
fesctl_warnings(fesctl_test_support_tests)
fesctl_sanitize(fesctl_test_support_tests)
include(GoogleTest)
gtest_discover_tests(fesctl_test_support_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     DISCOVERY_TIMEOUT 60)
