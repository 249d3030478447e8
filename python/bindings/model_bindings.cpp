// fesctl.Model: the discrete plant x(k) = q^-nk B(q^-1)/A(q^-1) u(k) (thesis (2.1)-(2.3)),
// its step metrics, frequency response and unity-feedback margins (2.16)-(2.20).
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "fesctl/design/closed_loop.hpp"
#include "fesctl/design/design_json.hpp"
#include "fesctl/model/step_info.hpp"
#include "fesctl/model/step_info_json.hpp"

namespace fesctl::python {

namespace {

using model::TransferFunction;

std::string polynomial_text(const poly::Polynomial& p) { return p.to_string(); }

}  // namespace

void bind_model(py::module_& m) {
  py::class_<TransferFunction>(
      m, "Model",
      "Discrete transfer function x(k) = q^-nk B(q^-1)/A(q^-1) u(k) (thesis (2.1)-(2.3)).\n\n"
      "Coefficients are given lowest power of q^-1 first, as the seeds write them; A is\n"
      "normalised to a_0 = 1. Ts is the sample time in s.")
      .def(py::init([](const DoubleArray& num, const DoubleArray& den, int nk, double Ts) {
             return TransferFunction(poly::Polynomial(to_vector(num, "num")),
                                     poly::Polynomial(to_vector(den, "den")), nk, Ts);
           }),
           py::arg("num"), py::arg("den"), py::arg("nk"), py::arg("Ts"),
           "Model(num, den, nk, Ts): B = num, A = den (lowest power of q^-1 first), delay nk samples, sample "
           "time Ts in s. Raises ValueError naming the value for Ts <= 0, nk < 0, den[0] == 0 or NaN.")
      .def_property_readonly(
          "num",
          [](const TransferFunction& G) { return to_array(std::vector<double>(G.B().coefficient_vector())); },
          "B(q^-1), lowest power first (thesis (2.2)).")
      .def_property_readonly(
          "den",
          [](const TransferFunction& G) { return to_array(std::vector<double>(G.A().coefficient_vector())); },
          "A(q^-1), monic, lowest power first (thesis (2.3)).")
      .def_property_readonly("nk", &TransferFunction::nk, "Input delay in samples (q^-nk).")
      .def_property_readonly("Ts", &TransferFunction::Ts_s, "Sample time in s.")
      .def_property_readonly("dc_gain", &TransferFunction::dc_gain,
                             "B(1)/A(1); raises ValueError for an integrating plant (A(1) = 0).")
      .def_property_readonly(
          "poles", [](const TransferFunction& G) { return to_array(G.poles()); },
          "z-plane poles (roots of A) as a complex array.")
      .def_property_readonly(
          "zeros", [](const TransferFunction& G) { return to_array(G.zeros()); },
          "Finite z-plane zeros (roots of B) as a complex array.")
      .def("is_stable", &TransferFunction::is_stable, "True when every pole lies inside the unit circle.")
      .def(
          "step_info",
          [](const TransferFunction& G) { return to_python(model::to_json(model::step_info(G))); },
          "Step metrics as MATLAB's stepinfo (10-90 % rise time, 2 % settling time, overshoot), the keys of "
          "`fesctl model info --json`: rise_time_s, settling_time_s, overshoot_pct, undershoot_pct, peak, "
          "peak_time_s. Raises ValueError for an unstable or integrating model.")
      .def(
          "step",
          [](const TransferFunction& G, std::optional<int> n) {
            return to_array(G.step_response(n.value_or(model::step_horizon(G))));
          },
          py::arg("n") = py::none(),
          "Unit step response y(0..n-1) from rest (default n: until settled, as `fesctl model step`).")
      .def(
          "impulse", [](const TransferFunction& G, int n) { return to_array(G.impulse_response(n)); },
          py::arg("n"), "Markov parameters h_0..h_{n-1} (h_k = 0 for k < nk).")
      .def(
          "simulate",
          [](const TransferFunction& G, const DoubleArray& u) {
            return to_array(G.simulate(to_vector(u, "u")));
          },
          py::arg("u"), "Response x = q^-nk B/A u from zero initial conditions (thesis (2.1)).")
      .def(
          "frequency_response",
          [](const TransferFunction& G, const DoubleArray& w_rad_s) {
            const std::span<const double> w = as_span(w_rad_s, "w");
            std::vector<std::complex<double>> out;
            out.reserve(w.size());
            for (double x : w) out.push_back(G.frequency_response(x));
            return to_array(std::move(out));
          },
          py::arg("w"), "G(e^{j w Ts}) at the angular frequencies w (rad/s) as a complex array.")
      .def(
          "margins",
          [](const TransferFunction& L) {
            return to_python(design::to_json(design::unity_feedback_margins(L)));
          },
          "Gain, phase and delay margins and max |S| (2.16)-(2.20) of this loop L = q^-nk B/A under unity "
          "negative feedback: the keys of `fesctl model margins --json` (gain, phase_deg, delay_s, "
          "max_sensitivity, w_*_rad_s; a margin without crossover is None).")
      .def("__repr__", [](const TransferFunction& G) {
        return "Model(q^-" + std::to_string(G.nk()) + " (" + polynomial_text(G.B()) + ") / (" +
               polynomial_text(G.A()) + "), Ts=" + std::to_string(G.Ts_s()) + ")";
      });
}

}  // namespace fesctl::python
