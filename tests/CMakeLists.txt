# Shared test support, linked into every module's test program.
add_library(fesctl_test_support OBJECT support/allocation_counter.cpp)
target_include_directories(fesctl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
fesctl_sanitize(fesctl_test_support)
