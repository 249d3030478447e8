# libFuzzer harnesses, one per protocol decoder and one per reader of files a user hands in
# (TOML session/spec files, CSV and MAT datasets). Needs clang (scripts/fuzz.sh configures a
# separate clang build). The codec sources are compiled straight into each harness so that
# they carry the fuzzer's coverage instrumentation.
set(codec_sources ${PROJECT_SOURCE_DIR}/src/devices/rehastim2/sm2_frame.cpp
                  ${PROJECT_SOURCE_DIR}/src/devices/rehastim2/sm2_messages.cpp
                  ${PROJECT_SOURCE_DIR}/src/devices/rehastim1/sm1_codec.cpp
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

# The file readers: the same recipe, each with the sources it needs.
set(fuzz_options -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
add_executable(fuzz_toml_reader toml_reader_fuzz.cpp ${PROJECT_SOURCE_DIR}/src/config/toml_reader.cpp)
target_include_directories(fuzz_toml_reader PRIVATE ${PROJECT_BINARY_DIR}/include/base
                           ${PROJECT_BINARY_DIR}/include/config)
target_link_libraries(fuzz_toml_reader PRIVATE PkgConfig::TOMLPP fmt::fmt)
foreach(harness dataset_csv dataset_mat)
  add_executable(fuzz_${harness} ${harness}_fuzz.cpp ${PROJECT_SOURCE_DIR}/src/ident/dataset.cpp
                 ${PROJECT_SOURCE_DIR}/src/ident/${harness}.cpp)
  target_include_directories(fuzz_${harness} PRIVATE ${PROJECT_BINARY_DIR}/include/ident)
  target_link_libraries(fuzz_${harness} PRIVATE fmt::fmt)
endforeach()
# The MAT reader checks a file's sizes (zlib inflates its compressed elements) before matio reads it.
target_sources(fuzz_dataset_mat PRIVATE ${PROJECT_SOURCE_DIR}/src/ident/mat_file_check.cpp)
target_link_libraries(fuzz_dataset_mat PRIVATE PkgConfig::MATIO PkgConfig::ZLIB)
foreach(harness toml_reader dataset_csv dataset_mat)
  target_compile_options(fuzz_${harness} PRIVATE ${fuzz_options})
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
  fesctl_warnings(fuzz_${harness})
endforeach()
