// fesctl.design: polynomial 2-DOF design (pole placement, LQG (2.44)-(2.47), reference model
// (2.51), plug-in repetitive control (2.66)) with its analysis (S, T, W (2.9)-(2.11), margins
// (2.16)-(2.20)), from a design file or the TOML text the Python side writes from a dict.
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "fesctl/design/closed_loop.hpp"
#include "fesctl/design/design_json.hpp"

namespace fesctl::python {

namespace {

DesignResult design_problem(design::DesignProblem problem) {
  py::gil_scoped_release unlocked;  // spectral factorisation and the margin search take a while
  design::Design d = design::design_controller(problem.plant, problem.spec);
  return DesignResult{std::move(problem), std::move(d)};
}

py::array_t<double> coeffs(const poly::Polynomial& p) {
  return to_array(std::vector<double>(p.coefficient_vector()));
}

void check_frequency(const DesignResult& r, double w) {
  const double nyquist = std::numbers::pi / r.design.plant.Ts_s();
  if (!(w >= 0.0) || !std::isfinite(w) || w > nyquist) {
    throw std::invalid_argument("w = " + std::to_string(w) +
                                " rad/s must lie in [0, pi/Ts = " + std::to_string(nyquist) + "] rad/s");
  }
}

}  // namespace

void bind_design(py::module_& m) {
  py::class_<DesignResult>(
      m, "Design",
      "A 2-DOF RST controller R u = T r - S y (2.69) with its analysis (thesis §2.3.8, §2.4, "
      "§2.5). Nothing ships unanalysed: closed-loop poles, margins (2.16)-(2.20), reference "
      "step and the repetitive stability (2.68) come with it.")
      .def_property_readonly(
          "R", [](const DesignResult& r) { return coeffs(r.design.rst.R); },
          "R(q^-1) of the controller as run (2.70)/(2.73), monic, lowest power first.")
      .def_property_readonly(
          "S", [](const DesignResult& r) { return coeffs(r.design.rst.S); },
          "S(q^-1) (2.71)/(2.74), lowest power first.")
      .def_property_readonly(
          "T", [](const DesignResult& r) { return coeffs(r.design.rst.T); },
          "T(q^-1) (2.72)/(2.75), lowest power first.")
      .def_property_readonly(
          "A_aw", [](const DesignResult& r) { return coeffs(r.design.rst.A_aw); },
          "Anti-windup observer polynomial A_aw (2.76)-(2.77).")
      .def_property_readonly(
          "u_min", [](const DesignResult& r) { return r.design.rst.u_min; }, "Lower actuator limit.")
      .def_property_readonly(
          "u_max", [](const DesignResult& r) { return r.design.rst.u_max; }, "Upper actuator limit.")
      .def_property_readonly(
          "method", [](const DesignResult& r) { return design::to_string(r.design.spec.method); },
          "'lqg' or 'pole_placement'.")
      .def_property_readonly(
          "Ts", [](const DesignResult& r) { return r.design.plant.Ts_s(); }, "Sample time in s.")
      .def_property_readonly(
          "plant", [](const DesignResult& r) { return r.design.plant; },
          "The plant the design is for, as a Model.")
      .def_property_readonly(
          "closed_loop_poles",
          [](const DesignResult& r) {
            return to_array(std::vector<poly::Complex>(r.design.analysis->closed_loop_poles));
          },
          "Roots of A R + q^-nk B S of the controller as run (2.12), a complex array.")
      .def_property_readonly(
          "stable", [](const DesignResult& r) { return r.design.analysis->stable; },
          "True when every closed-loop pole lies inside the unit circle.")
      .def_property_readonly(
          "margins",
          [](const DesignResult& r) { return to_python(design::to_json(r.design.analysis->margins)); },
          "Gain, phase, delay margins and max |S| (2.16)-(2.20) of the feedback loop, the keys of `fesctl "
          "design --json`'s \"margins\" (a margin without crossover is None).")
      .def_property_readonly(
          "repetitive",
          [](const DesignResult& r) -> py::object {
            const nlohmann::json j = design::design_to_json(r.problem, r.design);
            if (!j.contains("repetitive")) return py::none();
            return to_python(j["repetitive"]);
          },
          "The plug-in repetitive controller (2.66) and its stability (2.68), the keys of `fesctl design "
          "--json`'s \"repetitive\"; None without a plug-in.")
      .def(
          "at",
          [](const DesignResult& r, const DoubleArray& w_rad_s) {
            const std::span<const double> w = as_span(w_rad_s, "w");
            const design::ClosedLoop loop(r.design.plant, r.design.rst);
            std::vector<std::complex<double>> S, T, W;
            for (double x : w) {
              check_frequency(r, x);
              const design::FrequencyPoint f = loop.at(x);
              S.push_back(f.S);
              T.push_back(f.T);
              W.push_back(f.W);
            }
            return py::make_tuple(to_array(std::move(S)), to_array(std::move(T)), to_array(std::move(W)));
          },
          py::arg("w"),
          "(S, T, W) at the angular frequencies w (rad/s), complex arrays: S = A R/P (2.9), T = q^-nk B S/P "
          "(2.11), W = A S/P (2.10), with P = A R + q^-nk B S. `fesctl design --at` prints their magnitudes.")
      .def(
          "reference_step",
          [](const DesignResult& r, int n) {
            return to_array(design::ClosedLoop(r.design.plant, r.design.rst).reference_step_response(n));
          },
          py::arg("n"),
          "Output y(0..n-1) of the closed loop (plant and controller as designed, no saturation) for a unit "
          "reference step: T_r = q^-nk B T / P.")
      .def(
          "to_dict",
          [](const DesignResult& r, const std::vector<double>& at, const std::vector<double>& plant_gains) {
            for (double w : at) check_frequency(r, w);
            for (double g : plant_gains)
              if (!(g > 0.0) || !std::isfinite(g))
                throw std::invalid_argument("plant_gain " + std::to_string(g) + " must be > 0");
            return to_python(design::design_to_json(r.problem, r.design, at, plant_gains));
          },
          py::arg("at") = std::vector<double>{}, py::arg("plant_gains") = std::vector<double>{},
          "The document of `fesctl design --json --at ... --plant-gain ...` (without fesctl_version and "
          "command): RST, factors, closed-loop poles, margins, reference step, repetitive, at, robustness.");

  m.def(
      "_design_file",
      [](const std::string& path) { return design_problem(design::load_design_problem(path)); },
      py::arg("path"), "Design from a TOML design file (docs/design.md); fesctl.design() calls it.");
  m.def(
      "_design_toml",
      [](const std::string& text, const std::string& source) {
        return design_problem(design::parse_design_problem(text, source));
      },
      py::arg("text"), py::arg("source"), "Design from TOML text; fesctl.design() calls it for a dict.");
}

}  // namespace fesctl::python
