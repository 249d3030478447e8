#include "fesctl/ident/dataset_csv.hpp"

#include <cstdio>
#include <filesystem>
#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_output_dir.hpp"

namespace fesctl::ident {
namespace {

using ::testing::HasSubstr;

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(DatasetCsv, ReadsColumnsByNameWithUnitsAndTime) {
  const std::string text =
      "# Test PRBS, subject S1\n"
      "t_s,extra,pulse_width [us],cadence [rpm]\n"
      "0,9,200,41.5\n"
      "0.05,9,250,41.25\n"
      "0.1,9,250,42\n";
  CsvColumns cols;
  cols.input = "pulse_width";
  cols.output = "cadence";
  const Dataset d = dataset_from_csv_text(text, cols);
  EXPECT_EQ(d.size(), 3u);
  EXPECT_NEAR(d.Ts_s(), 0.05, 1e-15);
  EXPECT_EQ(d.input().unit, "us");
  EXPECT_EQ(d.output().unit, "rpm");
  EXPECT_DOUBLE_EQ(d.u()[1], 250.0);
  EXPECT_DOUBLE_EQ(d.y()[1], 41.25);
}

TEST(DatasetCsv, SemicolonSeparatedWithGivenSampleTime) {
  CsvColumns cols;
  cols.Ts_s = 0.02;
  const Dataset d = dataset_from_csv_text("u;y\n1;2\n3;4\n", cols);
  EXPECT_DOUBLE_EQ(d.Ts_s(), 0.02);
  EXPECT_DOUBLE_EQ(d.y()[1], 4.0);
}

TEST(DatasetCsv, ErrorsNameColumnRowAndValue) {
  CsvColumns cols;
  EXPECT_THAT(what_of([&] { dataset_from_csv_text("t_s,u,z\n0,1,2\n1,1,2\n", cols, "rec.csv"); }),
              AllOf(HasSubstr("rec.csv"), HasSubstr("'y'"), HasSubstr("t_s, u, z")));
  EXPECT_THAT(what_of([&] { dataset_from_csv_text("t_s,u,y\n0,1,2\n0.05,NaN,2\n", cols); }),
              AllOf(HasSubstr("line 3"), HasSubstr("'u'"), HasSubstr("'NaN'")));
  EXPECT_THAT(what_of([&] { dataset_from_csv_text("t_s,u,y\n0,1,2\n0.05,,2\n", cols); }),
              AllOf(HasSubstr("line 3"), HasSubstr("'u'")));
  EXPECT_THAT(what_of([&] {
                dataset_from_csv_text("t_s,u,y\n0,1,2\n0.05,1,2\n0.10,1,2\n0.2,1,2\n0.25,1,2\n", cols);
              }),
              AllOf(HasSubstr("non-uniform"), HasSubstr("line 5"), HasSubstr("t = 0.2")));
  EXPECT_THAT(what_of([&] { dataset_from_csv_text("t_s,u,y\n0,1,2\n", cols); }),
              HasSubstr("1 data rows are too few"));
  EXPECT_THAT(what_of([&] { dataset_from_csv_text("u,y\n0,1\n1,2\n", cols); }),
              HasSubstr("no sample time"));
  EXPECT_THAT(what_of([&] { dataset_from_csv_text("t_s,u,y\n0,1,2\n0.05,1\n", cols); }),
              HasSubstr("line 3: 2 cells"));
  CsvColumns wrong_ts = cols;
  wrong_ts.Ts_s = 0.1;
  EXPECT_THAT(what_of([&] { dataset_from_csv_text("t_s,u,y\n0,1,2\n0.05,1,2\n", wrong_ts); }),
              HasSubstr("instead of Ts = 0.1"));
}

TEST(DatasetCsv, FileRoundTripIsExact) {
  const std::vector<double> u{200.0, 1.0 / 3.0, -2.5e-7, 300.0};
  const std::vector<double> y{41.1, 42.123456789012345, 0.1 + 0.2, -7.0};
  const Dataset d(u, y, 0.05, {"pw", "us"}, {"cad", "rpm"});
  const std::string path = (fesctl::test::fresh_output_dir("ident_csv") / "rt.csv").string();
  write_csv(d, path);
  CsvColumns cols;
  cols.input = "pw";
  cols.output = "cad";
  const Dataset back = read_csv(path, cols);
  std::remove(path.c_str());
  EXPECT_EQ(back.u(), u);
  EXPECT_EQ(back.y(), y);
  EXPECT_NEAR(back.Ts_s(), 0.05, 1e-15);
  EXPECT_EQ(back.input().unit, "us");
  EXPECT_THAT(what_of([&] { read_csv("/nonexistent/x.csv", cols); }), HasSubstr("/nonexistent/x.csv"));
}

}  // namespace
}  // namespace fesctl::ident
