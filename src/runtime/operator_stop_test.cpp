#include "fesctl/runtime/operator_stop.hpp"

#include <gtest/gtest.h>

namespace fesctl::runtime {
namespace {

TEST(OperatorStop, SeesTheInstalledFlagAndNothingWithoutOne) {
  std::atomic<bool> flag{false};
  EXPECT_FALSE(operator_stop_requested());  // nothing installed
  install_operator_stop(&flag);
  EXPECT_FALSE(operator_stop_requested());
  flag.store(true);
  EXPECT_TRUE(operator_stop_requested());
  install_operator_stop(nullptr);
  EXPECT_FALSE(operator_stop_requested());  // a set flag no longer installed stops nothing
}

}  // namespace
}  // namespace fesctl::runtime
