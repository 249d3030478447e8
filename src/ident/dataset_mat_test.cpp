#include "fesctl/ident/dataset_mat.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_output_dir.hpp"

namespace fesctl::ident {
namespace {

using ::testing::HasSubstr;

TEST(DatasetMat, RoundTripKeepsValuesSampleTimeAndUnits) {
  const std::vector<double> u{200, 250, 250, 1.0 / 3.0};
  const std::vector<double> y{41.5, 41.25, 42, -1e-9};
  const Dataset d(u, y, 0.05, {"pulse_width", "us"}, {"cadence", "rpm"});
  const std::string path = (fesctl::test::fresh_output_dir("ident_mat") / "rt.mat").string();
  write_mat(d, path);
  MatVariables vars;
  vars.input = "pulse_width";
  vars.output = "cadence";
  const Dataset back = read_mat(path, vars);
  EXPECT_EQ(back.u(), u);
  EXPECT_EQ(back.y(), y);
  EXPECT_DOUBLE_EQ(back.Ts_s(), 0.05);
  EXPECT_EQ(back.input().unit, "us");
  EXPECT_EQ(back.output().unit, "rpm");

  MatVariables missing = vars;
  missing.output = "torque";
  try {
    read_mat(path, missing);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'torque'"));
  }
  std::remove(path.c_str());
  EXPECT_THROW(read_mat(path, vars), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::ident

namespace fesctl::ident {
namespace {

// A file the MAT fuzzer found (fuzz/seeds/dataset_mat/string_longer_than_its_data.hex): a
// char variable whose dims declare more characters than its data holds. It used to be
// read past its buffer (AddressSanitizer); now it loads or is refused with a message
// naming the file, and never reads beyond the data.
TEST(DatasetMat, AVariableDeclaringMoreThanItHoldsIsNotReadPastItsData) {
  std::ifstream hex_file("fuzz/seeds/dataset_mat/string_longer_than_its_data.hex");
  ASSERT_TRUE(hex_file) << "run from the source root";
  std::string hex((std::istreambuf_iterator<char>(hex_file)), std::istreambuf_iterator<char>());
  std::string bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  const std::string path = (fesctl::test::fresh_output_dir("dataset_mat_hostile") / "hostile.mat").string();
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    const Dataset d = read_mat(path, MatVariables{});
    EXPECT_EQ(d.u().size(), d.y().size());
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(path));
  }
}

}  // namespace
}  // namespace fesctl::ident
