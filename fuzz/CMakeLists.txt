# libFuzzer harnesses, one per protocol decoder. Needs clang (scripts/fuzz.sh configures a
# separate clang build). The codec sources are compiled straight into each harness so that
# they carry the fuzzer's coverage instrumentation.
set(codec_sources ${PROJECT_SOURCE_DIR}/src/devices/sm2_frame.cpp
                  ${PROJECT_SOURCE_DIR}/src/devices/sm2_messages.cpp
                  ${PROJECT_SOURCE_DIR}/src/devices/sm1_codec.cpp
                  ${PROJECT_SOURCE_DIR}/src/devices/stimulator.cpp)
foreach(harness sm2_stream sm2_message sm1_stream)
  add_executable(fuzz_${harness} ${harness}_fuzz.cpp ${codec_sources})
  # The codec sources see the include roots of the modules they belong to and use.
  target_include_directories(fuzz_${harness} PRIVATE ${PROJECT_BINARY_DIR}/include/base
                             ${PROJECT_BINARY_DIR}/include/stim ${PROJECT_BINARY_DIR}/include/devices)
  target_compile_options(fuzz_${harness} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
  fesctl_warnings(fuzz_${harness})
endforeach()
