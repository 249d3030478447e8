# fesctl_module(NAME <name> [RECURSE] [DEPS <targets...>] [TEST_DEPS <targets...>]
#               [TEST_LABELS <labels...>])
#
# Builds src/<name>/*.cpp (without *_test.cpp; with RECURSE also those of its sub-folders)
# into the library fesctl_<name> (alias fesctl::<name>, exported as fesctl::<name>) and
# the *_test.cpp files into the test program fesctl_<name>_tests, registered with CTest
# (one CTest case per GoogleTest case, labelled with the module's name and with TEST_LABELS,
# "unit" when none are given; "threaded" marks the programs that the ThreadSanitizer build
# runs, "integration" and "realtime" the slower ones).
#
# Layers are enforced by include paths: headers are included as
# "fesctl/<name>/<file>.hpp", and a module's include root
# (build/include/<name>/fesctl/<name>, a link to src/<name>) is visible only to the module
# itself and to the modules that list it (directly or through their DEPS) — an include of
# a module that is not a declared dependency does not compile. TEST_DEPS adds libraries to
# the test program only (for example the emulator for the sessions' device tests).
include(GNUInstallDirs)

function(fesctl_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 cannot bound the element count when a boost::container::small_vector (polynomial
    # coefficients) is moved out of its inline buffer and warns of a read past it in Boost's
    # memmove; the count is the vector's size, at most the buffer's capacity.
    target_compile_options(${target} PRIVATE -Wno-stringop-overread)
  endif()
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
  if(FESCTL_TSAN)
    target_compile_options(${target} PRIVATE -fsanitize=thread -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=thread)
  endif()
endfunction()

# The include root of one module: <build>/include/<name>/fesctl/<name> -> src/<name>.
function(fesctl_include_root name source_dir out_var)
  set(root "${PROJECT_BINARY_DIR}/include/${name}")
  file(MAKE_DIRECTORY "${root}/fesctl")
  if(NOT EXISTS "${root}/fesctl/${name}")
    file(CREATE_LINK "${source_dir}" "${root}/fesctl/${name}" SYMBOLIC)
  endif()
  set(${out_var} "${root}" PARENT_SCOPE)
endfunction()

function(fesctl_module)
  cmake_parse_arguments(ARG "RECURSE" "NAME" "DEPS;TEST_DEPS;TEST_LABELS" ${ARGN})
  set(dir "${CMAKE_CURRENT_SOURCE_DIR}")
  if(ARG_RECURSE)
    file(GLOB_RECURSE all_sources CONFIGURE_DEPENDS "${dir}/*.cpp")
    file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS "${dir}/*_test.cpp")
  else()
    file(GLOB all_sources CONFIGURE_DEPENDS "${dir}/*.cpp")
    file(GLOB test_sources CONFIGURE_DEPENDS "${dir}/*_test.cpp")
  endif()
  set(lib_sources ${all_sources})
  if(test_sources)
    list(REMOVE_ITEM lib_sources ${test_sources})
  endif()
  set(target fesctl_${ARG_NAME})
  fesctl_include_root(${ARG_NAME} "${dir}" include_root)
  if(lib_sources)
    add_library(${target} STATIC ${lib_sources})
    set(scope PUBLIC)
    fesctl_warnings(${target})
    fesctl_sanitize(${target})
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(fesctl::${ARG_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_NAME})
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${include_root}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} ${scope} ${ARG_DEPS})

  # Installed: the library and its headers (test helpers excluded).
  install(TARGETS ${target} EXPORT fesctlTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY "${dir}/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fesctl/${ARG_NAME}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*test*" EXCLUDE)
  set_property(GLOBAL APPEND PROPERTY FESCTL_LIBRARY_TARGETS ${target})

  if(test_sources AND FESCTL_BUILD_TESTS)
    add_executable(${target}_tests ${test_sources})
    target_link_libraries(${target}_tests PRIVATE ${target} ${ARG_TEST_DEPS} fesctl_test_support
                          GTest::gtest GTest::gmock GTest::gtest_main)
    fesctl_warnings(${target}_tests)
    fesctl_sanitize(${target}_tests)
    set(labels unit)
    if(ARG_TEST_LABELS)
      set(labels ${ARG_TEST_LABELS})
    endif()
    # One label word per test, "<kinds>:<module>" (e.g. "unit-threaded:devices"):
    # gtest_discover_tests' PROPERTIES would split a list of labels into separate words,
    # and `ctest -L` takes a regular expression, so -L unit, -L threaded and -L devices
    # all select from it.
    string(JOIN "-" kinds ${labels})
    include(GoogleTest)
    gtest_discover_tests(${target}_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${kinds}:${ARG_NAME}")
  endif()
endfunction()
