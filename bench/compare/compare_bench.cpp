// The fesctl side of scripts/bench-compare.sh: the tasks bench/compare/octave_tasks.m times in
// GNU Octave with the control package, on the same problems. `compare_bench --write-problems DIR`
// writes the problems (polynomials of the M1 design, the ARX data) for the Octave side and exits;
// otherwise a Google Benchmark program.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <string>
#include <vector>

#include "fesctl/control/rst.hpp"
#include "fesctl/design/design.hpp"
#include "fesctl/design/lqg.hpp"
#include "fesctl/design/pole_placement.hpp"
#include "fesctl/ident/arx.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/ident/synthetic.hpp"
#include "fesctl/model/filter.hpp"
#include "fesctl/model/frequency_response.hpp"

namespace {

using namespace fesctl;

// M1 (Schauer et al., at 2002 Tabelle 2) with the LQG cadence design of §3.3.
model::TransferFunction m1_plant() {
  return model::TransferFunction(poly::Polynomial{0.0035}, poly::Polynomial{1.0, -0.985}, 3, 0.05);
}
design::DesignSpec m1_spec() {
  design::DesignSpec s;
  s.method = design::Method::lqg;
  s.Rd = {design::WeightingFactor::integrator()};
  s.Sd = {design::WeightingFactor::sinusoid(5.24)};
  s.rho = 0.1;
  s.observer_rise_time_s = 1.0;
  s.reference_rise_time_s = 2.0;
  return s;
}
// The motor cadence model (thesis (5.34)) with the pole placement of §5.7.
model::TransferFunction motor_plant() {
  return model::TransferFunction(poly::Polynomial{0.3217}, poly::Polynomial{1.0, -0.4576}, 3, 0.02);
}
design::DesignSpec motor_spec() {
  design::DesignSpec s;
  s.method = design::Method::pole_placement;
  s.Rd = {design::WeightingFactor::integrator()};
  s.Sd = {design::WeightingFactor::nyquist()};
  s.separation = design::Separation::incomplete;
  s.reference_rise_time_s = 0.10;
  s.observer_rise_time_s = 0.08;
  return s;
}
ident::Dataset arx_data() {  // bench/ident_bench.cpp's 4000-sample problem
  ident::PolynomialModel truth;
  truth.structure = ident::ModelStructure::armax;
  truth.A = poly::Polynomial{1.0, -1.5, 0.7};
  truth.B = poly::Polynomial{1.0, 0.5};
  truth.C = poly::Polynomial{1.0, -0.9, 0.14};
  truth.nk = 2;
  truth.Ts_s = 0.05;
  ident::PrbsOptions p;
  p.samples = 4000;
  p.hold_samples = 3;
  p.seed = 11;
  return ident::simulate_model(truth, ident::prbs(p), 0.5, 21);
}

void BM_Compare_LqgDesign(benchmark::State& state) {
  const auto plant = m1_plant();
  const auto spec = m1_spec();
  for (auto _ : state) benchmark::DoNotOptimize(design::synthesize(plant, spec));
}
BENCHMARK(BM_Compare_LqgDesign)->Unit(benchmark::kMicrosecond);

void BM_Compare_PolePlacement(benchmark::State& state) {
  const auto plant = motor_plant();
  const auto spec = motor_spec();
  for (auto _ : state) benchmark::DoNotOptimize(design::synthesize(plant, spec));
}
BENCHMARK(BM_Compare_PolePlacement)->Unit(benchmark::kMicrosecond);

// The task of Octave's dlqr alone, on the polynomials the spec gives (the row above also turns
// the spec into them and adds the pre-filter and the RST assembly): the LQ-optimal closed-loop
// polynomial by spectral factorisation (2.46) and the controller from (2.47), with the checks
// (C1)-(C4) and (2.48).
void BM_Compare_LqgDesignFromPolynomials(benchmark::State& state) {
  const design::Design d = design::synthesize(m1_plant(), m1_spec());
  design::LqgProblem p;
  p.A = d.plant.A();
  p.B_delayed = d.plant.delayed_numerator();
  p.Rd = d.Rd;
  p.Sd = d.Sd;
  p.rho = d.spec.rho;
  p.C = *d.C;
  for (auto _ : state) benchmark::DoNotOptimize(design::solve_lqg(p));
}
BENCHMARK(BM_Compare_LqgDesignFromPolynomials)->Unit(benchmark::kMicrosecond);

// The task of Octave's place alone: R̄, S̄ from Ā, B̄ and Ā_cl ((2.30), the same augmented
// plant and poles octave_tasks.m gives place).
void BM_Compare_PolePlacementFromPolynomials(benchmark::State& state) {
  const design::Design d = design::synthesize(motor_plant(), motor_spec());
  const poly::Polynomial A_bar = d.Rd_bar * d.A_minus;
  const poly::Polynomial B_bar = d.Sd_bar * d.B_minus.shifted(d.plant.nk());
  for (auto _ : state) benchmark::DoNotOptimize(design::place_poles(A_bar, B_bar, d.A_cl_bar));
}
BENCHMARK(BM_Compare_PolePlacementFromPolynomials)->Unit(benchmark::kMicrosecond);

void BM_Compare_Margins(benchmark::State& state) {
  const design::Design d = design::synthesize(m1_plant(), m1_spec());
  for (auto _ : state) {
    const design::ClosedLoop loop(d.plant, d.feedback_rst);
    benchmark::DoNotOptimize(loop.margins());
  }
}
BENCHMARK(BM_Compare_Margins)->Unit(benchmark::kMicrosecond);

void BM_Compare_LqgDesignWithMargins(benchmark::State& state) {
  const auto plant = m1_plant();
  const auto spec = m1_spec();
  for (auto _ : state) {
    const design::Design d = design::synthesize(plant, spec);
    benchmark::DoNotOptimize(design::ClosedLoop(d.plant, d.feedback_rst).margins());
  }
}
BENCHMARK(BM_Compare_LqgDesignWithMargins)->Unit(benchmark::kMicrosecond);

void BM_Compare_FrequencyResponse1000(benchmark::State& state) {
  const auto plant = m1_plant();
  const std::vector<double> w = model::log_frequency_grid(1e-2, std::numbers::pi / 0.05, 1000);
  for (auto _ : state) benchmark::DoNotOptimize(model::frequency_response(plant, w));
}
BENCHMARK(BM_Compare_FrequencyResponse1000)->Unit(benchmark::kMicrosecond);

// The complex response alone, what Octave's freqresp returns (the row above adds magnitude,
// dB and the continuous phase).
void BM_Compare_FrequencyResponse1000Values(benchmark::State& state) {
  const auto plant = m1_plant();
  const std::vector<double> w = model::log_frequency_grid(1e-2, std::numbers::pi / 0.05, 1000);
  for (auto _ : state) benchmark::DoNotOptimize(model::frequency_response_values(plant, w));
}
BENCHMARK(BM_Compare_FrequencyResponse1000Values)->Unit(benchmark::kMicrosecond);

// One hour at 20 Hz (72000 samples): the M1 RST controller on the M1 plant, reference steps
// of 10 rpm every minute.
void BM_Compare_ClosedLoopHour20Hz(benchmark::State& state) {
  const design::Design d = design::synthesize(m1_plant(), m1_spec());
  const model::TransferFunction& p = d.plant;
  for (auto _ : state) {
    control::Rst c(d.rst);
    model::StreamingFilter plant(p.delayed_numerator(), p.A());
    double y = 0.0, sum = 0.0;
    for (int k = 0; k < 72000; ++k) {
      const double r = 40.0 + 10.0 * ((k / 1200) % 2);
      const double u = c.step(r, y);
      y = plant.step(u);
      sum += y;
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_Compare_ClosedLoopHour20Hz)->Unit(benchmark::kMicrosecond);

void BM_Compare_Arx4000(benchmark::State& state) {
  const ident::Dataset data = arx_data();
  for (auto _ : state) {
    ident::Estimate e = ident::arx(data, ident::ModelOrders{2, 1, 0, 0, 0, 2});
    benchmark::DoNotOptimize(e.theta.data());
  }
}
BENCHMARK(BM_Compare_Arx4000)->Unit(benchmark::kMicrosecond);

void write_row(std::ofstream& out, const std::string& name, const poly::Polynomial& p) {
  out << name << " = [";
  for (const double c : p.coeffs()) out << ' ' << std::setprecision(17) << c;
  out << " ];\n";
}

void write_problems(const std::string& dir) {
  const design::Design m1 = design::synthesize(m1_plant(), m1_spec());
  std::ofstream out(dir + "/problems.m");
  out << "% written by compare_bench --write-problems (bench/compare/compare_bench.cpp)\n";
  const poly::Polynomial AR = m1.plant.A() * m1.feedback_rst.R;
  const poly::Polynomial BS = m1.plant.delayed_numerator() * m1.feedback_rst.S;
  write_row(out, "m1_AR", AR);
  write_row(out, "m1_BS", BS);
  write_row(out, "m1_A", m1.plant.A());
  write_row(out, "m1_Bd", m1.plant.delayed_numerator());
  write_row(out, "m1_Rd", m1.Rd);
  write_row(out, "m1_Sd", m1.Sd);
  write_row(out, "m1_closed_num", m1.plant.delayed_numerator() * m1.rst.T);
  write_row(out, "m1_closed_den", m1.plant.A() * m1.rst.R + m1.plant.delayed_numerator() * m1.rst.S);
  const design::Design motor = design::synthesize(motor_plant(), motor_spec());
  write_row(out, "motor_Abar", motor.Rd_bar * motor.A_minus);
  write_row(out, "motor_Bbar", motor.Sd_bar * motor.B_minus.shifted(motor.plant.nk()));
  write_row(out, "motor_Acl", motor.A_cl_bar);
  out << "m1_rho = " << m1_spec().rho << ";\n";
  const ident::Dataset data = arx_data();
  std::ofstream csv(dir + "/arx_data.csv");
  csv << std::setprecision(17);
  for (std::size_t i = 0; i < data.u().size(); ++i) csv << data.u()[i] << ',' << data.y()[i] << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--write-problems") == 0) {
    write_problems(argv[2]);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
