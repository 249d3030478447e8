// prepare_output_folder: an output folder holds one run (docs/sessions.md).
#include "fesctl/sessions/common/output_folder.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_output_dir.hpp"

namespace fesctl::sessions {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p) { std::ofstream(p) << "x\n"; }

TEST(OutputFolder, CreatesAMissingFolderAndAcceptsAnEmptyOne) {
  const fs::path root = fesctl::test::fresh_output_dir("output_folder_create");
  prepare_output_folder((root / "a/b").string(), false);
  EXPECT_TRUE(fs::is_directory(root / "a/b"));
  prepare_output_folder((root / "a/b").string(), false);  // empty: fine
}

TEST(OutputFolder, RefusesANonEmptyFolderWithoutReplace) {
  const fs::path root = fesctl::test::fresh_output_dir("output_folder_refuse");
  touch(root / "summary.json");
  try {
    prepare_output_folder(root.string(), false);
    FAIL() << "a non-empty folder was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--replace"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(root.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(root / "summary.json"));  // nothing was touched
}

TEST(OutputFolder, ReplaceRemovesThePreviousRunOnly) {
  const fs::path root = fesctl::test::fresh_output_dir("output_folder_replace");
  touch(root / "session.log");
  touch(root / "report.html");
  fs::create_directories(root / "logs");
  touch(root / "logs/prbs.csv");
  prepare_output_folder(root.string(), true);
  EXPECT_TRUE(fs::is_directory(root));
  EXPECT_TRUE(fs::is_empty(root));
}

TEST(OutputFolder, ReplaceRefusesAFolderThatHoldsNoRun) {
  const fs::path root = fesctl::test::fresh_output_dir("output_folder_not_a_run");
  touch(root / "thesis.tex");
  EXPECT_THROW(prepare_output_folder(root.string(), true), std::invalid_argument);
  EXPECT_TRUE(fs::exists(root / "thesis.tex"));
}

TEST(OutputFolder, RefusesAFileAndAnEmptyName) {
  const fs::path root = fesctl::test::fresh_output_dir("output_folder_file");
  touch(root / "f");
  EXPECT_THROW(prepare_output_folder((root / "f").string(), true), std::invalid_argument);
  EXPECT_THROW(prepare_output_folder("", false), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::sessions
