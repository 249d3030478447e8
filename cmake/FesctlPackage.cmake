# The installable library: `find_package(fesctl)` + `target_link_libraries(app fesctl::fesctl)`
# (every module) or a single module such as fesctl::design, from an install prefix.
include(CMakePackageConfigHelpers)

get_property(fesctl_library_targets GLOBAL PROPERTY FESCTL_LIBRARY_TARGETS)
add_library(fesctl_all INTERFACE)
add_library(fesctl::fesctl ALIAS fesctl_all)
set_target_properties(fesctl_all PROPERTIES EXPORT_NAME fesctl)
target_link_libraries(fesctl_all INTERFACE ${fesctl_library_targets})
install(TARGETS fesctl_all EXPORT fesctlTargets)
install(TARGETS fesctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(fesctl_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/fesctl)
install(EXPORT fesctlTargets NAMESPACE fesctl:: DESTINATION ${fesctl_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fesctlConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/fesctlConfig.cmake
                              INSTALL_DESTINATION ${fesctl_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fesctlConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fesctlConfig.cmake ${PROJECT_BINARY_DIR}/fesctlConfigVersion.cmake
        DESTINATION ${fesctl_cmake_dir})
