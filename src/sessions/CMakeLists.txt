# Experiment procedures (the top of the module table). The library does not link the
# emulator; only the tests that run a session through the emulated devices do.
fesctl_module(NAME sessions
              DEPS fesctl::config fesctl::model fesctl::ident fesctl::design fesctl::control
                   fesctl::ilc fesctl::stim fesctl::devices fesctl::plants fesctl::simulation
                   fesctl::runtime fesctl::report
                   PkgConfig::TOMLPP nlohmann_json::nlohmann_json fmt::fmt
              TEST_DEPS fesctl::emulator
              TEST_LABELS integration)
