#include "fesctl/ident/dataset_mat.hpp"

#include <matio.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <tuple>
#include <utility>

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

namespace fesctl::ident {
namespace {

// Hostile MAT files built byte by byte (layout: MATLAB "MAT-File Format", level 5 and 4);
// each is refused by check_mat_file before matio reads it, naming the variable and sizes.
void put32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
std::string tag(std::uint32_t type, std::uint32_t nbytes) {
  std::string s;
  put32(s, type);
  put32(s, nbytes);
  return s;
}
std::string v5_header() {
  std::string h(128, ' ');
  h[124] = 0x00;  // version 0x0100, little-endian ("IM")
  h[125] = 0x01;
  h[126] = 'I';
  h[127] = 'M';
  return h;
}
// The contents of a miMATRIX double variable: rows x cols declared, `data` as its data
// whose tag declares `data_nbytes`.
std::string double_matrix(const std::string& name, std::uint32_t rows, std::uint32_t cols,
                          std::uint32_t data_nbytes, const std::string& data) {
  std::string c = tag(6, 8);  // array flags: miUINT32, class mxDOUBLE (6)
  put32(c, 6);
  put32(c, 0);
  c += tag(5, 8);  // dimensions: miINT32
  put32(c, rows);
  put32(c, cols);
  c += tag(1, static_cast<std::uint32_t>(name.size())) + name;  // name: miINT8, padded to 8
  c.append((8 - name.size() % 8) % 8, '\0');
  c += tag(9, data_nbytes) + data;  // miDOUBLE
  return c;
}
std::string element(std::uint32_t type, const std::string& contents) {
  return tag(type, static_cast<std::uint32_t>(contents.size())) + contents;
}
std::string doubles(std::initializer_list<double> v) {
  std::string s;
  for (double d : v) s.append(reinterpret_cast<const char*>(&d), sizeof d);
  return s;
}

std::string refusal(const std::string& bytes, const std::string& file) {
  const std::string path = (fesctl::test::fresh_output_dir("dataset_mat_check") / file).string();
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    read_mat(path, MatVariables{});
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    return e.what();
  }
  ADD_FAILURE() << file << " was read";
  return "";
}

TEST(DatasetMatCheck, DimensionsDeclaringMoreThanTheDataHoldsAreRefused) {
  // 'u' declares 1000 x 1 doubles (8000 bytes) and holds 2 (16 bytes): by hand.
  const std::string file = v5_header() + element(14, double_matrix("u", 1000, 1, 16, doubles({1, 2})));
  EXPECT_THAT(refusal(file, "dims.mat"), HasSubstr("variable 'u' declares 1000 x 1 = 1000 elements (8000 "
                                                   "bytes as type 9) but its data holds 16 bytes"));
}

TEST(DatasetMatCheck, AnElementLargerThanTheFileIsRefused) {
  // The data tag declares 8000 bytes; 16 follow it.
  std::string file = v5_header() + element(14, double_matrix("u", 1000, 1, 8000, doubles({1, 2})));
  EXPECT_THAT(refusal(file, "data.mat"),
              HasSubstr("variable 'u' declares 8000 bytes of data but only 16 follow its tag"));
  // The element's own tag declares 1 MB; the file holds 72 bytes after it.
  file = v5_header() + tag(14, 1'000'000) + double_matrix("u", 2, 1, 16, doubles({1, 2}));
  EXPECT_THAT(
      refusal(file, "element.mat"),
      HasSubstr("the element at byte 128 declares 1000000 bytes but the file holds 72 after its tag"));
}

TEST(DatasetMatCheck, MoreElementsThanTheLimitAreRefusedBeforeTheirDataIsLookedAt) {
  // 20 million x 1 declared: above kMaxMatElements whatever the data.
  const std::string file = v5_header() + element(14, double_matrix("y", 20'000'000, 1, 16, doubles({1, 2})));
  EXPECT_THAT(refusal(file, "limit.mat"),
              HasSubstr("variable 'y' declares 20000000 x 1 = 20000000 elements, more than 10000000"));
  // The same element count in a variable fesctl does not read is only checked against its data.
  const std::string other = v5_header() + element(14, double_matrix("z", 20'000'000, 1, 16, doubles({1, 2})));
  EXPECT_THAT(refusal(other, "other.mat"),
              HasSubstr("variable 'z' declares 20000000 x 1 = 20000000 elements (160000000 bytes"));
}

TEST(DatasetMatCheck, ACellDeclaringMoreElementsThanItHoldsIsRefused) {
  // matio would allocate a pointer per declared cell (16 GB here) before reading any.
  std::string c = tag(6, 8);  // array flags: class mxCELL (1)
  put32(c, 1);
  put32(c, 0);
  c += tag(5, 8);
  put32(c, 0x7fffffffu);
  put32(c, 1);
  c += tag(1, 1) + std::string("c\0\0\0\0\0\0\0", 8);
  EXPECT_THAT(
      refusal(v5_header() + element(14, c), "cell.mat"),
      HasSubstr("variable 'c' declares 2147483647 x 1 = 2147483647 elements but holds 0 bytes for them"));
}

TEST(DatasetMatCheck, ATruncatedTagIsRefused) {
  const std::string good = element(14, double_matrix("u", 2, 1, 16, doubles({1, 2})));
  // 5 bytes of a second element's tag after the first.
  EXPECT_THAT(refusal(v5_header() + good + std::string(5, '\x0e'), "tag.mat"),
              HasSubstr("the element at byte 208 has its tag cut short: 5 bytes left of 8"));
  // The name tag of 'u' cut off: dims end the element.
  std::string cut = double_matrix("u", 2, 1, 16, doubles({1, 2})).substr(0, 32 + 4);
  EXPECT_THAT(refusal(v5_header() + element(14, cut), "name.mat"),
              HasSubstr("the element at byte 128 has its name tag cut short: 4 bytes left of 8"));
}

std::string deflate(const std::string& in) {
  uLongf n = compressBound(static_cast<uLong>(in.size()));
  std::string out(n, '\0');
  EXPECT_EQ(compress(reinterpret_cast<Bytef*>(out.data()), &n, reinterpret_cast<const Bytef*>(in.data()),
                     static_cast<uLong>(in.size())),
            Z_OK);
  out.resize(n);
  return out;
}

TEST(DatasetMatCheck, AbsurdSizesInCompressedElementsAreRefused) {
  // A miCOMPRESSED tag declaring 4 GB - 16 on a file of a few bytes.
  std::string file = v5_header() + tag(15, 0xfffffff0u) + deflate("x");
  EXPECT_THAT(refusal(file, "compressed.mat"),
              HasSubstr("the element at byte 128 declares 4294967280 bytes but the file holds"));
  // Inflated, the matrix's name tag declares 2 GB (matio would allocate it).
  std::string inner = tag(6, 8);
  put32(inner, 6);
  put32(inner, 0);
  inner += tag(5, 8);
  put32(inner, 2);
  put32(inner, 1);
  inner += tag(1, 0x80000000u) + "u";
  file = v5_header() + element(15, deflate(element(14, inner)));
  EXPECT_THAT(
      refusal(file, "name2g.mat"),
      HasSubstr(
          "the compressed element at byte 128 declares 2147483648 bytes of name but only 1 follow its tag"));
  // Inflated, the dimensions declare more than the data holds.
  file =
      v5_header() + element(15, deflate(element(14, double_matrix("u", 4'000'000, 1, 16, doubles({1, 2})))));
  EXPECT_THAT(refusal(file, "dims_z.mat"),
              HasSubstr("variable 'u' declares 4000000 x 1 = 4000000 elements (32000000 bytes"));
  // A stream cut short.
  const std::string z = deflate(element(14, double_matrix("u", 2, 1, 16, doubles({1, 2}))));
  file = v5_header() + element(15, z.substr(0, z.size() / 2));
  EXPECT_THAT(refusal(file, "cut_z.mat"),
              HasSubstr("the compressed element at byte 128 of " + std::to_string(z.size() / 2) +
                        " compressed bytes is cut short"));
}

TEST(DatasetMatCheck, V4VariablesDeclaringMoreThanTheFileHoldsAreRefused) {
  // MAT v4 header: MOPT 0 (little-endian double full matrix), rows, columns, imaginary, name length.
  std::string file;
  for (std::uint32_t v : {0u, 1000u, 1u, 0u, 2u}) put32(file, v);
  file += std::string("u\0", 2) + doubles({1, 2});
  EXPECT_THAT(refusal(file, "v4.mat"), HasSubstr("variable 'u' declares 1000 x 1 = 1000 elements (8000 "
                                                 "bytes) but the file holds 16 after its name"));
  std::string name;
  for (std::uint32_t v : {0u, 2u, 1u, 0u, 0x7fffffffu}) put32(name, v);
  EXPECT_THAT(refusal(name + "u", "v4name.mat"),
              HasSubstr("the v4 variable at byte 0 declares a name of 2147483647 bytes but the file holds 1 "
                        "after its header"));
}

// What matio writes itself passes the check: compressed MAT5 and MAT4, read back equal.
TEST(DatasetMatCheck, FilesMatioWritesCompressedOrV4AreRead) {
  const std::string dir = fesctl::test::fresh_output_dir("dataset_mat_check_ok").string();
  const double u[3] = {1.0, 2.5, -3.0};
  const double y[3] = {0.5, 0.25, 0.125};
  const double Ts = 0.02;
  for (const auto& [version, compression, file] : {std::tuple{MAT_FT_MAT5, MAT_COMPRESSION_ZLIB, "z.mat"},
                                                   std::tuple{MAT_FT_MAT4, MAT_COMPRESSION_NONE, "v4.mat"}}) {
    const std::string path = dir + "/" + file;
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, version);
    ASSERT_NE(mat, nullptr);
    for (const auto& [name, data, n] :
         {std::tuple{"u", u, 3}, std::tuple{"y", y, 3}, std::tuple{"Ts_s", &Ts, 1}}) {
      std::size_t dims[2] = {static_cast<std::size_t>(n), 1};
      matvar_t* v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(data),
                                  MAT_F_DONT_COPY_DATA);
      ASSERT_EQ(Mat_VarWrite(mat, v, compression), 0);
      Mat_VarFree(v);
    }
    Mat_Close(mat);
    const Dataset d = read_mat(path, MatVariables{});
    EXPECT_EQ(d.u(), std::vector<double>(u, u + 3)) << file;
    EXPECT_EQ(d.y(), std::vector<double>(y, y + 3)) << file;
    EXPECT_DOUBLE_EQ(d.Ts_s(), Ts) << file;
  }
}

}  // namespace
}  // namespace fesctl::ident

namespace fesctl::ident {
namespace {

// Found by fuzzing (fuzz/seeds/dataset_mat/negative_sample_time_v4.hex): a v4 file whose
// Ts_s is negative was refused by Dataset without naming the file.
TEST(DatasetMatCheck, ASampleTimeBelowZeroIsRefusedNamingTheFile) {
  std::string file;
  for (const auto& [name, values] :
       {std::pair{std::string("u"), doubles({1, 2})}, std::pair{std::string("y"), doubles({3, 4})},
        std::pair{std::string("Ts_s"), doubles({-0.05})}}) {
    for (std::uint32_t v : {0u, static_cast<std::uint32_t>(values.size() / 8), 1u, 0u,
                            static_cast<std::uint32_t>(name.size() + 1)}) {
      put32(file, v);
    }
    file += name + '\0' + values;
  }
  EXPECT_THAT(refusal(file, "ts.mat"), HasSubstr("Ts_s must be a positive finite number, got -0.05"));
}

}  // namespace
}  // namespace fesctl::ident
