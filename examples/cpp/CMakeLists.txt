# Two small programs that use the installed fesctl library the way a researcher would.
#   cmake --install build --prefix /tmp/fesctl          # from the fesctl checkout
#   cmake -S examples/cpp -B build-examples -DCMAKE_PREFIX_PATH=/tmp/fesctl
#   cmake --build build-examples && build-examples/design_m1_lqg && build-examples/rst_loop_step
cmake_minimum_required(VERSION 3.22)
project(fesctl_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(fesctl 0.1 REQUIRED)

add_executable(design_m1_lqg design_m1_lqg.cpp)
target_link_libraries(design_m1_lqg PRIVATE fesctl::design)

add_executable(rst_loop_step rst_loop_step.cpp)
target_link_libraries(rst_loop_step PRIVATE fesctl::fesctl)
