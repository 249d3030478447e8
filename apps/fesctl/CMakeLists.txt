# The fesctl command line. Every cmd_*.cpp registers its own subcommands
# (command_registry.hpp); it is compiled straight into the program so that its static
# registrar is kept by the linker.
file(GLOB command_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp")
add_executable(fesctl main.cpp command_registry.cpp ${command_sources})
target_include_directories(fesctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fesctl PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      PkgConfig::TOMLPP Threads::Threads)
# Link every module that exists; the CLI is the top of the dependency table.
foreach(module IN LISTS FESCTL_MODULES)
  if(TARGET fesctl_${module})
    target_link_libraries(fesctl PRIVATE fesctl_${module})
  endif()
endforeach()
fesctl_warnings(fesctl)
fesctl_sanitize(fesctl)

# Exit codes and messages of the command line (tests/cli_test.sh).
if(FESCTL_BUILD_TESTS)
foreach(cli_case IN ITEMS prbs_stopped unknown_key bad_devices hardware_needs_channels motomed_spin_up_limit)
  add_test(NAME cli.${cli_case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_test.sh $<TARGET_FILE:fesctl> ${cli_case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
endif()
