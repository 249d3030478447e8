#pragma once
// What the binding files (one per library area, joined in module.cpp) share: the
// conversions between numpy arrays, Python objects and the library's types.
//
// Arrays handed out own their C++ storage (no copy of the samples); arrays handed in are
// read in place through their buffer (forcecast to contiguous float64 only when needed).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <complex>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "fesctl/design/design.hpp"
#include "fesctl/design/design_spec_toml.hpp"
#include "fesctl/model/transfer_function.hpp"

namespace fesctl::python {

namespace py = pybind11;

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// fesctl.Design: the problem (plant, spec) and its analysed design, both kept because the
/// design's JSON document (design::design_to_json) names the effective spec.
struct DesignResult {
  design::DesignProblem problem;
  design::Design design;
};

/// A 1-D numpy array that takes over v's storage (moved, not copied).
py::array_t<double> to_array(std::vector<double>&& v);
py::array_t<std::complex<double>> to_array(std::vector<std::complex<double>>&& v);

/// The samples of a 1-D array or a number (read in place).
std::span<const double> as_span(const DoubleArray& a, const char* name);
std::vector<double> to_vector(const DoubleArray& a, const char* name);

/// The JSON document as Python objects (dict, list, float, int, str, bool, None), exactly as
/// json.loads reads the command line's --json output.
py::object to_python(const nlohmann::json& j);

/// The Model of a Python object: a fesctl.Model.
const model::TransferFunction& as_model(const py::handle& h);

void bind_model(py::module_& m);
void bind_ident(py::module_& m);
void bind_design(py::module_& m);
void bind_control(py::module_& m);
void bind_ilc(py::module_& m);
void bind_simulation(py::module_& m);
void bind_sessions(py::module_& m);

}  // namespace fesctl::python
