fesctl_module(NAME emulator DEPS fesctl::base fesctl::devices fesctl::plants Threads::Threads fmt::fmt
               TEST_LABELS realtime threaded)

# An independent ScienceMode2 client (Python standard library, written from the protocol
# text) drives `fesctl emulate rehastim2 --motomed` over its pty.
if(FESCTL_BUILD_TESTS)
add_test(NAME emulator.sm2_independent_client
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/sm2_independent_client_test.py
                 $<TARGET_FILE:fesctl>)
set_tests_properties(emulator.sm2_independent_client PROPERTIES TIMEOUT 60)
set_tests_properties(emulator.sm2_independent_client PROPERTIES LABELS "realtime;threaded;emulator")
endif()
