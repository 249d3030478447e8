// The extension module fesctl._fesctl: the shared conversions (bindings.hpp) and the
// module definition; each library area binds itself in its own file.
#include <stdexcept>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "fesctl/version.hpp"

namespace fesctl::python {

py::array_t<double> to_array(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, owned->data(), free_when_done);
}

py::array_t<std::complex<double>> to_array(std::vector<std::complex<double>>&& v) {
  auto* owned = new std::vector<std::complex<double>>(std::move(v));
  py::capsule free_when_done(owned,
                             [](void* p) { delete static_cast<std::vector<std::complex<double>>*>(p); });
  return py::array_t<std::complex<double>>({static_cast<py::ssize_t>(owned->size())}, owned->data(),
                                           free_when_done);
}

std::span<const double> as_span(const DoubleArray& a, const char* name) {
  if (a.ndim() == 0) return {a.data(), 1};  // a number: one sample (e.g. Model(0.0035, ...))
  if (a.ndim() != 1) {
    throw std::invalid_argument(std::string(name) + ": expected a 1-D array, got " +
                                std::to_string(a.ndim()) + " dimensions");
  }
  return {a.data(), static_cast<std::size_t>(a.shape(0))};
}

std::vector<double> to_vector(const DoubleArray& a, const char* name) {
  const std::span<const double> s = as_span(a, name);
  return {s.begin(), s.end()};
}

py::object to_python(const nlohmann::json& j) {
  // Never destroyed: a static py::object would be released after the interpreter has gone.
  static const py::object* const loads = new py::object(py::module_::import("json").attr("loads"));
  return (*loads)(j.dump());
}

const model::TransferFunction& as_model(const py::handle& h) {
  return h.cast<const model::TransferFunction&>();
}

}  // namespace fesctl::python

PYBIND11_MODULE(_fesctl, m) {
  namespace fp = fesctl::python;
  m.doc() =
      "fesctl: identification, polynomial controller design (Schauer thesis chapter 2), iterative learning "
      "control and the FES cycling sessions, as a library. Errors are raised as ValueError (bad input, the "
      "message names the value) or RuntimeError.";
  m.attr("__version__") = std::string(fesctl::kVersion);
  fp::bind_model(m);
  fp::bind_ident(m);
  fp::bind_design(m);
  fp::bind_control(m);
  fp::bind_ilc(m);
  fp::bind_simulation(m);
  fp::bind_sessions(m);
}
