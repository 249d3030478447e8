fesctl_module(NAME ilc DEPS fesctl::model Eigen3::Eigen nlohmann_json::nlohmann_json)
