# fesctl_module(NAME <name> [RECURSE] [DEPS <targets...>] [TEST_DEPS <targets...>])
#
# Builds src/<name>/*.cpp (without *_test.cpp) into the library fesctl_<name>
# (alias fesctl::<name>) and src/<name>/*_test.cpp into the test program
# fesctl_<name>_tests, registered with CTest (one CTest case per GoogleTest case).
# RECURSE: the sources of the module's sub-folders go into the same library and test
# program. TEST_DEPS: libraries only the test program links (e.g. the emulator a
# session's tests run against). Headers are included as "<name>/<file>.hpp" from src/.
function(fesctl_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
  if(FESCTL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

function(fesctl_sanitize target)
  if(FESCTL_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                           -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

function(fesctl_module)
  cmake_parse_arguments(ARG "RECURSE" "NAME" "DEPS;TEST_DEPS" ${ARGN})
  if(ARG_RECURSE)
    set(glob GLOB_RECURSE)
  else()
    set(glob GLOB)
  endif()
  file(${glob} all_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  file(${glob} test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
  set(lib_sources ${all_sources})
  if(test_sources)
    list(REMOVE_ITEM lib_sources ${test_sources})
  endif()
  set(target fesctl_${ARG_NAME})
  add_library(${target} STATIC ${lib_sources})
  add_library(fesctl::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS})
  fesctl_warnings(${target})
  fesctl_sanitize(${target})
  if(test_sources)
    add_executable(${target}_tests ${test_sources})
    target_link_libraries(${target}_tests PRIVATE ${target} ${ARG_TEST_DEPS} fesctl_test_support GTest::gtest
                          GTest::gmock GTest::gtest_main)
    fesctl_warnings(${target}_tests)
    fesctl_sanitize(${target}_tests)
    include(GoogleTest)
    gtest_discover_tests(${target}_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
