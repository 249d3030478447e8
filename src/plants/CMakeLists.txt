fesctl_module(NAME plants DEPS fesctl::config fesctl::stim nlohmann_json::nlohmann_json fesctl::model Eigen3::Eigen)
# Test-only: the presets are checked with the identification module (the library itself
# does not depend on it).
if(TARGET fesctl_plants_tests AND TARGET fesctl::ident)
  target_link_libraries(fesctl_plants_tests PRIVATE fesctl::ident)
  target_compile_definitions(fesctl_plants_tests PRIVATE FESCTL_HAVE_IDENT=1)
endif()
