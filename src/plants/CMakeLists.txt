# devices: only for the pulse vocabulary (devices/stimulator.hpp), which is to move into stim.
# Test-only: the presets are checked with the identification module (the library itself
# does not depend on it).
fesctl_module(NAME plants DEPS fesctl::config fesctl::stim fesctl::model fesctl::devices Eigen3::Eigen
              TEST_DEPS fesctl::ident)
if(TARGET fesctl_plants_tests)
  target_compile_definitions(fesctl_plants_tests PRIVATE FESCTL_HAVE_IDENT=1)
endif()
