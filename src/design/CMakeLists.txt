fesctl_module(NAME design DEPS fesctl::config nlohmann_json::nlohmann_json fesctl::model fesctl::poly Eigen3::Eigen)
