# Experiment procedures (the top of the module table): they may use every module below
# but the emulator, which only their tests use (a session gets its devices handed in).
# One folder per session (isotonic/, drop_foot/) plus common/ (the rig, the session log,
# the trial record, the summary document, the shared command line); RECURSE builds them
# into one library.
set(session_deps PkgConfig::TOMLPP nlohmann_json::nlohmann_json fmt::fmt CLI11::CLI11)
foreach(module IN LISTS FESCTL_MODULES)
  if(module STREQUAL "sessions")
    break()
  endif()
  if(TARGET fesctl_${module} AND NOT module STREQUAL "emulator")
    list(APPEND session_deps fesctl_${module})
  endif()
endforeach()
fesctl_module(NAME sessions RECURSE DEPS ${session_deps} TEST_DEPS fesctl::emulator)
# summary.json's fesctl_version (sessions/common/session_document.cpp)
target_compile_definitions(fesctl_sessions PRIVATE FESCTL_VERSION_STRING="${PROJECT_VERSION}")
