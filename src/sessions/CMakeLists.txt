# Experiment procedures (the top of the module table): they may use every module below
# but the emulator, which only their tests use (a session gets its devices handed in).
# One folder per session (isotonic/, drop_foot/) plus common/ (the rig, the session log,
# the trial record, the summary document, the shared command line); RECURSE builds them
# into one library.
fesctl_module(NAME sessions RECURSE
              DEPS fesctl::config fesctl::model fesctl::ident fesctl::design fesctl::control
                   fesctl::ilc fesctl::stim fesctl::devices fesctl::plants fesctl::estimation fesctl::simulation
                   fesctl::runtime fesctl::report
                   fesctl::version PkgConfig::TOMLPP nlohmann_json::nlohmann_json fmt::fmt CLI11::CLI11
              TEST_DEPS fesctl::emulator
              TEST_LABELS integration)
