// fesctl.ilc: iterative learning control with variable pass length (Seel/Schauer/Raisch
// 2013): the lifted matrix P (3), learning matrices (§4), the convergence analysis of
// Theorem 1 (5) as `fesctl ilc analyze` prints it, and the run-time learner of law (1).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.hpp"
#include "fesctl/ilc/convergence.hpp"
#include "fesctl/ilc/convergence_analysis.hpp"
#include "fesctl/ilc/learner.hpp"
#include "fesctl/ilc/learning_matrices.hpp"
#include "fesctl/ilc/lifted_model.hpp"

namespace fesctl::python {

namespace {

using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

}  // namespace

void bind_ilc(py::module_& m) {
  py::module_ ilc = m.def_submodule(
      "ilc",
      "Iterative learning control with variable pass length (Seel/Schauer/Raisch 2013): lifted "
      "system (3), learning matrices (§4), convergence indicator gamma = ||I - P L||_1 (5), learner (1).");
  ilc.def(
      "analyze",
      [](const model::TransferFunction& G, int pass_length, std::optional<int> phase_lead, double lambda_min,
         double lambda_max, double lambda_step, std::optional<double> l1, std::optional<double> l2) {
        ilc::ConvergenceAnalysisOptions o;
        o.pass_length = pass_length;
        o.phase_lead = phase_lead;
        o.lambda_min = lambda_min;
        o.lambda_max = lambda_max;
        o.lambda_step = lambda_step;
        o.l1 = l1;
        o.l2 = l2;
        ilc::ConvergenceAnalysis a;
        {
          py::gil_scoped_release unlocked;
          a = ilc::analyze_convergence(G, o);
        }
        return to_python(a.to_json());
      },
      py::arg("model"), py::arg("pass_length") = 40, py::arg("phase_lead") = py::none(),
      py::arg("lambda_min") = 0.0, py::arg("lambda_max") = 2.0, py::arg("lambda_step") = 0.05,
      py::arg("l1") = py::none(), py::arg("l2") = py::none(),
      "Convergence analysis of `fesctl ilc analyze` (Theorem 1 (5), Bild 6) as a dict with its keys: gamma "
      "and gamma_2norm of L_diag(lambda) over the lambda grid, monotone_lambda_max, best_lambda, best_gamma, "
      "and with l1, l2 the gamma of L_inv(l1, l2). phase_lead defaults to the relative degree.");
  ilc.def(
      "relative_degree", [](const model::TransferFunction& G) { return ilc::relative_degree(G); },
      py::arg("model"), "Index of the first non-zero Markov parameter (nk plus leading zeros of B).");
  ilc.def(
      "lifted_matrix",
      [](const model::TransferFunction& G, int pass_length, std::optional<int> phase_lead) {
        return ilc::lifted_matrix(G, pass_length, phase_lead);
      },
      py::arg("model"), py::arg("pass_length"), py::arg("phase_lead") = py::none(),
      "The lifted matrix P (3) (pass_length x pass_length) with phase lead phi (default: relative degree).");
  ilc.def("diagonal_learning_matrix", &ilc::diagonal_learning_matrix, py::arg("pass_length"), py::arg("lam"),
          "L_diag(lambda) = lambda I (§4).");
  ilc.def("inversion_learning_matrix", &ilc::inversion_learning_matrix, py::arg("pass_length"), py::arg("l1"),
          py::arg("l2"),
          "L_inv(l1, l2) (§4): l1 on the diagonal, l2 (n - d)/(n - 1) on the d-th subdiagonal.");
  ilc.def(
      "convergence_gamma",
      [](const MatrixRef& P, const MatrixRef& L) { return ilc::convergence_gamma(P, L); }, py::arg("P"),
      py::arg("L"),
      "gamma = ||I - P L||_1 (5): monotone convergence of the maximum-pass-length error iff gamma <= 1.");

  py::class_<ilc::VariablePassLengthLearner>(ilc, "Learner",
                                             "Variable-pass-length learner, law (1): u_{j+1} = sat(Q (u_j + "
                                             "L H_{n_j} w(e_j))), e_j = r - y_j, from the "
                                             "first n_j samples of the last pass.")
      .def(py::init([](const MatrixRef& L, const MatrixRef& Q, const VectorRef& reference,
                       const VectorRef& first_profile, double u_min, double u_max, double high_angle_weight) {
             ilc::LearnerOptions o;
             o.u_min = u_min;
             o.u_max = u_max;
             o.high_angle_weight = high_angle_weight;
             return ilc::VariablePassLengthLearner(L, Q, reference, first_profile, o);
           }),
           py::arg("L"), py::arg("Q"), py::arg("reference"), py::arg("first_profile"), py::arg("u_min") = 0.0,
           py::arg("u_max") = 1.0, py::arg("high_angle_weight") = 1.0,
           "Learner(L, Q, reference, first_profile, u_min=0, u_max=1, high_angle_weight=1): L and Q n_bar x "
           "n_bar, reference and first_profile of length n_bar; high_angle_weight < 1 is the asymmetric law "
           "of "
           "§6.")
      .def_property_readonly(
          "profile", [](const ilc::VariablePassLengthLearner& l) { return Eigen::VectorXd(l.profile()); },
          "The profile u_j to apply in the next pass.")
      .def(
          "learn", [](ilc::VariablePassLengthLearner& l, const DoubleArray& y) { l.learn(as_span(y, "y")); },
          py::arg("y"), "One learning step (1) from the n_j = len(y) samples measured in the pass just run.")
      .def_property_readonly("last_error_l1", &ilc::VariablePassLengthLearner::last_error_l1,
                             "||H_{n_j} e_j||_1 of the last learn() (6).")
      .def_property_readonly("last_pass_length", &ilc::VariablePassLengthLearner::last_pass_length,
                             "n_j of the last learn().")
      .def_property_readonly("pass_length_max", &ilc::VariablePassLengthLearner::pass_length_max, "n_bar.")
      .def_property_readonly(
          "faults",
          [](const ilc::VariablePassLengthLearner& l) {
            py::dict d;
            d["excess_samples"] = l.faults().excess_samples;
            d["non_finite_samples"] = l.faults().non_finite_samples;
            d["clipped_inputs"] = l.faults().clipped_inputs;
            return d;
          },
          "Counts of ignored samples beyond n_bar, passes cut at a non-finite sample, clipped profile "
          "entries.");
}

}  // namespace fesctl::python
