cmake_minimum_required(VERSION 3.22)
project(fesctl VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FESCTL_WERROR "Treat warnings as errors" OFF)
option(FESCTL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FESCTL_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(FESCTL_BUILD_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)

include(cmake/FesctlModule.cmake)
# The version is written once, in project() above; code reads it from the generated
# "fesctl/version.hpp" (target fesctl_version): `fesctl --version` and every JSON document.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/fesctl/version.hpp @ONLY)
add_library(fesctl_version INTERFACE)
target_include_directories(fesctl_version INTERFACE ${PROJECT_BINARY_DIR}/generated)
add_subdirectory(tests)
enable_testing()

# Modules in dependency order (architecture.md); a module folder is picked up as soon as it
# has a CMakeLists.txt, so work on one module never edits this file.
set(FESCTL_MODULES config poly model ident design control ilc estimation stim devices plants simulation
    runtime report emulator sessions)
foreach(module IN LISTS FESCTL_MODULES)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt")
    add_subdirectory(src/${module})
  endif()
endforeach()

add_subdirectory(apps/fesctl)
if(FESCTL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(FESCTL_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
