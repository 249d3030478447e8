# The fesctl command line. Every cmd_*.cpp registers its own subcommands
# (command_registry.hpp); it is compiled straight into the program so that its static
# registrar is kept by the linker.
file(GLOB command_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp")
# The live view (--live): live_server.cpp and its page, live/live.html with uPlot
# (third_party/uplot) inlined into a generated C++ source, so the page works offline.
set(live_page_inputs ${CMAKE_CURRENT_SOURCE_DIR}/live/live.html
    ${PROJECT_SOURCE_DIR}/third_party/uplot/uPlot.iife.min.js ${PROJECT_SOURCE_DIR}/third_party/uplot/uPlot.min.css)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/live_page.cpp
  COMMAND ${CMAKE_COMMAND} -DPAGE=${CMAKE_CURRENT_SOURCE_DIR}/live/live.html
          -DJS=${PROJECT_SOURCE_DIR}/third_party/uplot/uPlot.iife.min.js
          -DCSS=${PROJECT_SOURCE_DIR}/third_party/uplot/uPlot.min.css -DOUT=${CMAKE_CURRENT_BINARY_DIR}/live_page.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/live/embed_page.cmake
  DEPENDS ${live_page_inputs} ${CMAKE_CURRENT_SOURCE_DIR}/live/embed_page.cmake
  COMMENT "Embedding the live view's page")
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(fesctl main.cpp command_registry.cpp live_server.cpp ${CMAKE_CURRENT_BINARY_DIR}/live_page.cpp
                      ${command_sources})
target_include_directories(fesctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fesctl PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      PkgConfig::TOMLPP PkgConfig::HTTPLIB Threads::Threads fesctl_version)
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
foreach(cli_case IN ITEMS prbs_stopped unknown_key bad_devices hardware_needs_channels motomed_spin_up_limit
                         model_refused design_refused)
  add_test(NAME cli.${cli_case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_test.sh $<TARGET_FILE:fesctl> ${cli_case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# The result tables of README.md and docs/*.md are what the code computes now
# (scripts/result-tables.py runs the sessions and designs behind them, about 4 s).
add_test(NAME docs.result_tables
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/result-tables.py --fesctl $<TARGET_FILE:fesctl> --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.result_tables PROPERTIES LABELS integration)

# One CTest case per row of tests/cli_cases.txt (cli.table.<row>): help, a good call, bad flags
# and values, exit codes and the JSON shape of every subcommand (tests/cli_table_test.py).
set(cli_table ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_cases.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${cli_table})
# Only the row names are taken out of the file (its checks hold ';' and '[', which CMake lists mangle).
file(READ ${cli_table} cli_table_text)
string(REGEX MATCHALL "\n[a-z0-9_]+ +\\|" cli_rows "\n${cli_table_text}")
foreach(cli_row IN LISTS cli_rows)
  string(REGEX MATCH "[a-z0-9_]+" cli_row_name "${cli_row}")
  add_test(NAME cli.table.${cli_row_name}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_table_test.py $<TARGET_FILE:fesctl>
                   ${PROJECT_VERSION} ${cli_table} ${cli_row_name}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# The hostile-input table (tests/hostile_cases.txt): several hundred bad inputs over every
# subcommand and file kind, one CTest case per group of rows (cli.hostile.<group>, the word
# before the first '_' of a row's name), each command cut off after a few seconds, refused
# rows checked to leave no result, accepted ones to write only finite numbers.
set(hostile_table ${CMAKE_CURRENT_SOURCE_DIR}/tests/hostile_cases.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${hostile_table})
file(READ ${hostile_table} hostile_text)
string(REGEX MATCHALL "\n[a-z0-9]+_" hostile_prefixes "\n${hostile_text}")
list(REMOVE_DUPLICATES hostile_prefixes)
foreach(hostile_prefix IN LISTS hostile_prefixes)
  string(REGEX MATCH "[a-z0-9]+" hostile_group "${hostile_prefix}")
  add_test(NAME cli.hostile.${hostile_group}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_table_test.py $<TARGET_FILE:fesctl>
                   ${PROJECT_VERSION} ${hostile_table} --group ${hostile_group} --strict
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.hostile.${hostile_group} PROPERTIES LABELS hostile TIMEOUT 120)
endforeach()
# The table's generated block is what the command line declares now (scripts/hostile-rows.py
# from `fesctl options --json`): a new option without rows or a changed bound fails here.
add_test(NAME cli.hostile_rows_current
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/hostile-rows.py --fesctl $<TARGET_FILE:fesctl> --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.hostile_rows_current PROPERTIES LABELS hostile)
endif()

# kill -9 of a session running in real time through the emulator: every journal on disk
# parses and loses at most the last second (tests/crash_safe_logs_test.py; wall-clock time).
if(FESCTL_BUILD_TESTS)
  add_test(NAME cli.crash_safe_logs
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/crash_safe_logs_test.py $<TARGET_FILE:fesctl>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.crash_safe_logs PROPERTIES LABELS realtime TIMEOUT 120)
endif()

# A simulated session gives the same summary when its threads run one at a time
# (valgrind --tool=none: the recorder's writer thread starved, as on a loaded machine). Not
# in the sanitizer builds: valgrind cannot run their programs.
find_program(FESCTL_VALGRIND valgrind)
if(FESCTL_BUILD_TESTS AND FESCTL_VALGRIND AND NOT FESCTL_SANITIZE AND NOT FESCTL_TSAN)
  add_test(NAME cli.serialised_threads
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/serialised_threads_test.py $<TARGET_FILE:fesctl>
                   ${FESCTL_VALGRIND}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.serialised_threads PROPERTIES LABELS "integration:sessions" TIMEOUT 300)
endif()

# The live view (--live): its HTTP endpoints and the stop path (tests/live_http_test.py), and
# the page in headless Chromium (tests/browser/, puppeteer-core from npm; label
# integration:browser). Both run a --realtime session for a few seconds of wall time.
if(FESCTL_BUILD_TESTS)
  add_test(NAME live.http_endpoints
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/live_http_test.py $<TARGET_FILE:fesctl>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(live.http_endpoints PROPERTIES LABELS "integration:live" TIMEOUT 120)
  add_test(NAME live.browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser/run_live_browser_test.sh $<TARGET_FILE:fesctl>
                   ${PROJECT_BINARY_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(live.browser PROPERTIES LABELS "integration:browser" TIMEOUT 180)
endif()
