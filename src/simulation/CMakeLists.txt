fesctl_module(NAME simulation DEPS fesctl::plants fesctl::devices fesctl::control fesctl::design)
# Test-only: the knee tests identify the virtual knee (seed 003 §2.1) before designing.
if(TARGET fesctl_simulation_tests AND TARGET fesctl::ident)
  target_link_libraries(fesctl_simulation_tests PRIVATE fesctl::ident)
endif()
