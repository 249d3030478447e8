#include "fesctl/ident/dataset_mat.hpp"

#include <matio.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "fesctl/ident/mat_file_check.hpp"

namespace fesctl::ident {

namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

std::size_t element_count(const matvar_t& v) {
  std::size_t n = 1;
  for (int i = 0; i < v.rank; ++i) n *= v.dims[i];
  return n;
}

// check_mat_file (read_mat) has checked every size the file declares against the bytes
// that hold it, and the element count of each variable read here, before matio saw it.
MatVar read_variable(mat_t* mat, const std::string& name) {
  Mat_Rewind(mat);
  return MatVar(Mat_VarRead(mat, name.c_str()));
}

template <typename T>
std::vector<double> convert(const matvar_t& var, std::size_t n, const std::string& path,
                            const std::string& name) {
  if (n > 0 && var.data == nullptr) {
    throw std::invalid_argument(fmt::format("{}: variable '{}' could not be read", path, name));
  }
  const T* p = static_cast<const T*>(var.data);
  return std::vector<double>(p, p + n);
}

std::vector<double> read_vector(mat_t* mat, const std::string& name, const std::string& path) {
  MatVar var = read_variable(mat, name);
  if (!var) throw std::invalid_argument(fmt::format("{}: no variable named '{}'", path, name));
  if (var->isComplex) {
    throw std::invalid_argument(fmt::format("{}: variable '{}' is complex", path, name));
  }
  const std::size_t n = element_count(*var);
  if (var->rank != 2 || (var->dims[0] != 1 && var->dims[1] != 1)) {
    throw std::invalid_argument(fmt::format("{}: variable '{}' is not a vector ({} x {})", path,
                                            name, var->dims[0], var->rank > 1 ? var->dims[1] : 1));
  }
  std::vector<double> out;
  switch (var->class_type) {
    case MAT_C_DOUBLE:
      out = convert<double>(*var, n, path, name);
      break;
    case MAT_C_SINGLE:
      out = convert<float>(*var, n, path, name);
      break;
    case MAT_C_INT8:
      out = convert<std::int8_t>(*var, n, path, name);
      break;
    case MAT_C_UINT8:
      out = convert<std::uint8_t>(*var, n, path, name);
      break;
    case MAT_C_INT16:
      out = convert<std::int16_t>(*var, n, path, name);
      break;
    case MAT_C_UINT16:
      out = convert<std::uint16_t>(*var, n, path, name);
      break;
    case MAT_C_INT32:
      out = convert<std::int32_t>(*var, n, path, name);
      break;
    case MAT_C_UINT32:
      out = convert<std::uint32_t>(*var, n, path, name);
      break;
    default:
      throw std::invalid_argument(
          fmt::format("{}: variable '{}' is not a real numeric array", path, name));
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (!std::isfinite(out[k])) {
      throw std::invalid_argument(fmt::format("{}: variable '{}' has the non-finite value {} at index {}",
                                              path, name, out[k], k + 1));
    }
  }
  return out;
}

std::string read_string(mat_t* mat, const std::string& name) {
  MatVar var = read_variable(mat, name);
  if (!var || var->class_type != MAT_C_CHAR || var->data == nullptr) return "";
  const bool wide = var->data_type == MAT_T_UINT16 || var->data_type == MAT_T_UTF16;
  const std::size_t n = element_count(*var);
  std::string out;
  if (wide) {
    const auto* p = static_cast<const std::uint16_t*>(var->data);
    for (std::size_t i = 0; i < n; ++i) out.push_back(p[i] < 128 ? static_cast<char>(p[i]) : '?');
  } else {
    const auto* p = static_cast<const char*>(var->data);
    out.assign(p, p + n);
  }
  return out;
}

void write_variable(mat_t* mat, const std::string& path, const std::string& name,
                    enum matio_classes cls, enum matio_types type, std::size_t rows,
                    std::size_t cols, const void* data) {
  std::size_t dims[2] = {rows, cols};
  // matio does not modify the data when writing; the cast only satisfies its C API.
  MatVar var(Mat_VarCreate(name.c_str(), cls, type, 2, dims, const_cast<void*>(data),
                           MAT_F_DONT_COPY_DATA));
  if (!var || Mat_VarWrite(mat, var.get(), MAT_COMPRESSION_NONE) != 0) {
    throw std::runtime_error(fmt::format("{}: writing variable '{}' failed", path, name));
  }
}

}  // namespace

Dataset read_mat(const std::string& path, const MatVariables& variables) {
  // Before matio opens the file (Mat_Open already reads a v4 file's first header).
  std::vector<std::string> read{variables.input, variables.output, variables.input + "_unit",
                                variables.output + "_unit"};
  if (!variables.Ts_s) read.push_back(variables.sample_time);
  check_mat_file(path, read);
  MatFile mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw std::invalid_argument(fmt::format("mat: cannot open '{}' as a MAT file", path));
  std::vector<double> u = read_vector(mat.get(), variables.input, path);
  std::vector<double> y = read_vector(mat.get(), variables.output, path);
  if (u.size() != y.size()) {
    throw std::invalid_argument(fmt::format("{}: '{}' has {} samples but '{}' has {}", path,
                                            variables.input, u.size(), variables.output, y.size()));
  }
  double Ts = 0.0;
  if (variables.Ts_s) {
    Ts = *variables.Ts_s;
  } else {
    const std::vector<double> ts = read_vector(mat.get(), variables.sample_time, path);
    if (ts.size() != 1) {
      throw std::invalid_argument(fmt::format("{}: sample-time variable '{}' has {} elements, not 1",
                                              path, variables.sample_time, ts.size()));
    }
    Ts = ts[0];
  }
  SignalInfo in{variables.input, read_string(mat.get(), variables.input + "_unit")};
  SignalInfo out{variables.output, read_string(mat.get(), variables.output + "_unit")};
  try {
    return Dataset(std::move(u), std::move(y), Ts, in, out);
  } catch (const std::invalid_argument& e) {
    // e.g. a sample time <= 0 (found by fuzzing): the message names the file as well
    throw std::invalid_argument(fmt::format("{}: {}", path, e.what()));
  }
}

void write_mat(const Dataset& data, const std::string& path) {
  if (data.input().name == data.output().name) {
    throw std::invalid_argument(
        fmt::format("mat: input and output share the name '{}'", data.input().name));
  }
  MatFile mat(Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5));
  if (!mat) throw std::invalid_argument(fmt::format("mat: cannot create '{}'", path));
  write_variable(mat.get(), path, data.input().name, MAT_C_DOUBLE, MAT_T_DOUBLE, data.size(), 1,
                 data.u().data());
  write_variable(mat.get(), path, data.output().name, MAT_C_DOUBLE, MAT_T_DOUBLE, data.size(), 1,
                 data.y().data());
  const double Ts = data.Ts_s();
  write_variable(mat.get(), path, "Ts_s", MAT_C_DOUBLE, MAT_T_DOUBLE, 1, 1, &Ts);
  for (const SignalInfo* s : {&data.input(), &data.output()}) {
    if (s->unit.empty()) continue;
    write_variable(mat.get(), path, s->name + "_unit", MAT_C_CHAR, MAT_T_UINT8, 1, s->unit.size(),
                   s->unit.data());
  }
}

}  // namespace fesctl::ident
