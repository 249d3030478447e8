# control, design: the closed-loop knee runs (seed 003 §3) step an RST controller.
# Test-only: the knee tests identify the virtual knee (seed 003 §2.1) before designing.
fesctl_module(NAME simulation DEPS fesctl::plants fesctl::devices fesctl::estimation fesctl::control
              fesctl::design nlohmann_json::nlohmann_json
              TEST_DEPS fesctl::ident)
