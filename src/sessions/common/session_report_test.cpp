// finish_report: the figures and report.html every session writes.
#include "fesctl/sessions/common/session_report.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "test_output_dir.hpp"

namespace fesctl::sessions {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SessionReport, WithoutPlotsWritesTheReportWithAWarningAndNoFigureFiles) {
  const fs::path dir = fesctl::test::fresh_output_dir("session_report_no_plots");
  report::HtmlReport html("t");
  html.paragraph("body text");
  report::Figure f;
  f.name = "fig_a";
  const std::string path = finish_report(html, {f}, dir.string(), false);
  EXPECT_EQ(path, (dir / "report.html").string());
  const std::string text = read(path);
  EXPECT_NE(text.find("body text"), std::string::npos);
  EXPECT_NE(text.find("no figures (gnuplot not installed or --no-plots)"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "fig_a.svg"));
}

TEST(SessionReport, AnUnwritableFolderIsAnErrorNamingTheFile) {
  report::HtmlReport html("t");
  EXPECT_THROW(finish_report(html, {}, "/nonexistent-folder-of-fesctl", false), std::runtime_error);
}

}  // namespace
}  // namespace fesctl::sessions
