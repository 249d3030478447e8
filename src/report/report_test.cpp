#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/html_report.hpp"
#include "test_output_dir.hpp"

namespace fesctl::report {
namespace {

std::string temp_dir() {
  return fesctl::test::fresh_output_dir("report").string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Figure bode_like() {
  Figure f;
  f.name = "bode_test";
  Panel p;
  p.title = "|S| and |T|";
  p.xlabel = "omega [rad/s]";
  p.ylabel = "magnitude [dB]";
  p.log_x = true;
  p.x_markers = {5.24};
  Series s;
  s.title = "S_test";
  for (int k = 0; k < 50; ++k) {
    const double w = std::pow(10.0, -2.0 + 3.5 * k / 49.0);
    s.x.push_back(w);
    s.y.push_back(20.0 * std::log10(w / std::sqrt(1 + w * w)));
  }
  p.series.push_back(s);
  f.panels.push_back(p);
  Panel q;
  q.title = "second panel";
  Series y;
  y.title = "y";
  y.x = {0.0, 1.0, 2.0};
  y.y = {1.0, std::nan(""), 3.0};
  y.style = "steps";
  q.series.push_back(y);
  f.panels.push_back(q);
  return f;
}

TEST(Base64, RfcTestVectors) {
  // RFC 4648 §10
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
}

TEST(HtmlReport, EscapesTextAndChecksTables) {
  EXPECT_EQ(html_escape("a<b & \"c\"'"), "a&lt;b &amp; &quot;c&quot;&#39;");
  HtmlReport r("Report <1>");
  r.heading("Model");
  r.key_values({{"dc gain", "0.23 rpm/us"}});
  r.table({"a", "b"}, {{"1", "2"}});
  EXPECT_THROW(r.table({"a", "b"}, {{"1"}}), std::invalid_argument);
  EXPECT_THROW(r.heading("x", 7), std::invalid_argument);
  const std::string html = r.html();
  EXPECT_NE(html.find("<title>Report &lt;1&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<th>dc gain</th><td>0.23 rpm/us</td>"), std::string::npos);
  EXPECT_THROW(r.figure("/nonexistent.svg", "x"), std::runtime_error);
}

TEST(GnuplotScript, HoldsTheDataAndTheLogAxis) {
  const std::string script = gnuplot_script(bode_like(), "/tmp/x'y.svg", "svg");
  EXPECT_NE(script.find("set output '/tmp/x''y.svg'"), std::string::npos);
  EXPECT_NE(script.find("set logscale x"), std::string::npos);
  EXPECT_NE(script.find("set multiplot layout 2,1"), std::string::npos);
  EXPECT_NE(script.find("0.01 "), std::string::npos);  // first Bode frequency
  EXPECT_NE(script.find("S\\_test"), std::string::npos);  // '_' escaped for enhanced text
  EXPECT_THROW(gnuplot_script(bode_like(), "/tmp/x", "pdf"), std::invalid_argument);
  Figure bad = bode_like();
  bad.panels[0].series[0].x[0] = 0.0;  // not drawable on a log axis
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = bode_like();
  bad.panels[1].series[0].y.pop_back();
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.name = "a b";
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(GnuplotRenderer, WritesSvgAndPngThatTheReportEmbeds) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const std::string dir = temp_dir();
  const std::string svg = dir + "/bode.svg";
  const std::string png = dir + "/bode.png";
  render_figure(bode_like(), svg, "svg");
  render_figure(bode_like(), png, "png");
  EXPECT_TRUE(std::filesystem::exists(svg + ".gp"));  // the script, for restyling by hand
  const std::string svg_text = slurp(svg);
  EXPECT_NE(svg_text.find("<svg"), std::string::npos);
  EXPECT_NE(svg_text.find("second panel"), std::string::npos);
  const std::string png_bytes = slurp(png);
  ASSERT_GT(png_bytes.size(), 8u);
  EXPECT_EQ(png_bytes.substr(1, 3), "PNG");
  HtmlReport r("t");
  r.figure(svg, "Bode");
  r.figure(png, "Bode png");
  const std::string html = r.html();
  EXPECT_NE(html.find("data:image/svg+xml;base64," + base64_encode(svg_text).substr(0, 40)), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  r.write(dir + "/report.html");
  EXPECT_TRUE(std::filesystem::exists(dir + "/report.html"));
}

}  // namespace
}  // namespace fesctl::report
