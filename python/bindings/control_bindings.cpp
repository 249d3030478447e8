// fesctl.Rst: the run-time RST controller with anti-windup (thesis §2.5, (2.76)-(2.77)),
// built once from a design, then stepped sample by sample.
#include <pybind11/stl.h>

#include <limits>
#include <optional>
#include <vector>

#include "bindings.hpp"
#include "fesctl/control/rst.hpp"

namespace fesctl::python {

void bind_control(py::module_& m) {
  py::class_<control::Rst>(
      m, "Rst",
      "Run-time RST controller A_aw u_bar = T r - S y + (A_aw - R) u, u = sat(u_bar) "
      "(thesis (2.76)-(2.77)); while u stays inside [u_min, u_max] this is R u = T r - S y "
      "(2.69). Built once, then step() per sample (allocation-free in C++).")
      .def(py::init([](const DesignResult& d) { return control::Rst(d.design.rst); }), py::arg("design"),
           "Rst(design): the controller of a fesctl.Design, with its actuator limits.")
      .def_static(
          "from_polynomials",
          [](const DoubleArray& R, const DoubleArray& S, const DoubleArray& T,
             std::optional<DoubleArray> A_aw, double u_min, double u_max, double Ts) {
            design::RstPolynomials p;
            p.R = poly::Polynomial(to_vector(R, "R"));
            p.S = poly::Polynomial(to_vector(S, "S"));
            p.T = poly::Polynomial(to_vector(T, "T"));
            p.A_aw = A_aw ? poly::Polynomial(to_vector(*A_aw, "A_aw")) : poly::Polynomial::constant(1.0);
            p.u_min = u_min;
            p.u_max = u_max;
            p.Ts_s = Ts;
            return control::Rst(p);
          },
          py::arg("R"), py::arg("S"), py::arg("T"), py::arg("A_aw") = py::none(),
          py::arg("u_min") = -std::numeric_limits<double>::infinity(),
          py::arg("u_max") = std::numeric_limits<double>::infinity(), py::arg("Ts") = 1.0,
          "Rst from its polynomials (lowest power of q^-1 first; R and A_aw monic, default A_aw = 1) "
          "(2.69)-(2.77). Raises ValueError naming the bad field.")
      .def("step", &control::Rst::step, py::arg("r"), py::arg("y"),
           "One sample: u(k) from the reference r(k) and the measurement y(k) (2.76)-(2.77). A non-finite r "
           "or y "
           "is counted and the last output held.")
      .def(
          "reset", &control::Rst::reset, py::arg("u0") = 0.0, py::arg("r0") = 0.0, py::arg("y0") = 0.0,
          "Fill the histories with the steady state (r0, y0, u = u0): a bumpless start from a manual output.")
      .def_property_readonly("output", &control::Rst::output, "The last u(k).")
      .def_property_readonly("unsaturated_output", &control::Rst::unsaturated_output,
                             "The last u_bar(k) (2.76).")
      .def_property_readonly("saturated", &control::Rst::saturated, "True when the last u was limited.")
      .def_property_readonly("saturation_count", &control::Rst::saturation_count, "Samples limited so far.")
      .def_property_readonly("rejected_input_count", &control::Rst::rejected_input_count,
                             "Samples with a non-finite r or y so far.")
      .def_property_readonly("u_min", &control::Rst::u_min, "Lower actuator limit.")
      .def_property_readonly("u_max", &control::Rst::u_max, "Upper actuator limit.");
}

}  // namespace fesctl::python
