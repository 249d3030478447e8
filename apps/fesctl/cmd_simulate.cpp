// fesctl simulate cycling --subject S1|S2|FILE --duration-s T --seed K --out run.csv
//     (--pulse-width-us P | --prbs-mean-us M --prbs-amplitude-us A --prbs-hold H)
//     [--resistance R | --resistance-schedule "0:0.4,60:0.6"] [--start-cadence-rpm C] [--json]
// fesctl simulate subject S1|S2|FILE   prints the subject as a TOML file to start from.
//
// Open-loop runs of the virtual FES cyclist (rider + trike + cycle trainer, plants/) with
// its crank-angle stimulation pattern (stim/), recorded at the 50 ms control rate.
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli_numbers.hpp"
#include "command_registry.hpp"
#include "fesctl/ident/prbs.hpp"
#include "fesctl/plants/cycling_run.hpp"
#include "fesctl/plants/subject_file.hpp"
#include "finite_output.hpp"
#include "json_document.hpp"

namespace {

using namespace fesctl;

struct CyclingArgs {
  std::string subject = "S1";
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  std::string out;
  std::optional<double> pulse_width_us;
  std::optional<double> prbs_mean_us;
  std::optional<double> prbs_amplitude_us;
  int prbs_hold = 40;
  std::optional<double> resistance;
  std::string resistance_schedule;
  double start_cadence_rpm = 50.0;
  bool json = false;
};

void run_cycling(const CyclingArgs& a) {
  if (!(a.duration_s > 0.0)) throw std::invalid_argument("--duration-s must be > 0, got " + std::to_string(a.duration_s));
  const plants::VirtualSubject subject = plants::load_subject(a.subject);
  plants::CyclingRunOptions options;
  options.duration_s = a.duration_s;
  options.seed = a.seed;
  options.start_cadence_rpm = a.start_cadence_rpm;
  if (a.resistance && !a.resistance_schedule.empty()) {
    throw std::invalid_argument("--resistance-Nms and --resistance-schedule exclude each other");
  }
  if (a.resistance) {
    if (!std::isfinite(*a.resistance) || *a.resistance < 0.0) {
      throw std::invalid_argument("--resistance-Nms must be >= 0, got " + std::to_string(*a.resistance));
    }
    options.resistance = {{0.0, *a.resistance}};
  } else if (!a.resistance_schedule.empty()) {
    options.resistance = plants::parse_resistance_schedule(a.resistance_schedule);
  }
  const bool prbs = a.prbs_mean_us || a.prbs_amplitude_us;
  if (prbs == a.pulse_width_us.has_value()) {
    throw std::invalid_argument("give either --pulse-width-us or --prbs-mean-us with --prbs-amplitude-us");
  }
  const std::size_t n = static_cast<std::size_t>(std::llround(a.duration_s / options.sample_period_s));
  std::vector<double> widths;
  if (prbs) {
    if (!a.prbs_mean_us || !a.prbs_amplitude_us) {
      throw std::invalid_argument("--prbs-mean-us and --prbs-amplitude-us go together");
    }
    if (a.prbs_hold < 1) {
      throw std::invalid_argument("--prbs-hold-samples must be >= 1, got " + std::to_string(a.prbs_hold));
    }
    if (*a.prbs_amplitude_us < 0.0 || *a.prbs_mean_us - *a.prbs_amplitude_us < 0.0) {
      throw std::invalid_argument("--prbs-mean-us minus --prbs-amplitude-us must be >= 0");
    }
    ident::PrbsOptions o;  // maximum-length sequence, each bit held prbs_hold samples
    o.samples = static_cast<int>(n);
    o.hold_samples = a.prbs_hold;
    o.mean = *a.prbs_mean_us;
    o.amplitude = *a.prbs_amplitude_us;
    widths = ident::prbs(o);
  } else {
    if (!std::isfinite(*a.pulse_width_us) || *a.pulse_width_us < 0.0) {
      throw std::invalid_argument("--pulse-width-us must be >= 0, got " + std::to_string(*a.pulse_width_us));
    }
    widths.assign(n, *a.pulse_width_us);
  }
  // The record logs the commanded width; the pattern would deliver at most its channels'
  // limit, so a larger command is refused rather than logged as if delivered.
  double limit_us = std::numeric_limits<double>::infinity();
  for (const auto& ch : subject.pattern.channels) limit_us = std::min(limit_us, ch.limits.max_pulse_width_us);
  const double widest_us = prbs ? *a.prbs_mean_us + *a.prbs_amplitude_us : *a.pulse_width_us;
  if (widest_us > limit_us) {
    throw std::invalid_argument(
        fmt::format("{} = {} us exceeds the subject's pulse-width limit of {} us",
                    prbs ? "--prbs-mean-us + --prbs-amplitude-us" : "--pulse-width-us", widest_us, limit_us));
  }
  const auto start = std::chrono::steady_clock::now();
  const plants::CyclingRecord record =
      plants::simulate_cycling(subject, options, [&widths](std::size_t k) { return widths[k]; });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& [name, column] : {std::pair{"cadence_rpm", &record.cadence_rpm},
                                     {"crank_angle_rad", &record.crank_angle_rad},
                                     {"active_torque_Nm", &record.active_torque_Nm},
                                     {"trainer_power_W", &record.trainer_power_W}}) {
    fesctl::app::require_finite_samples(*column, fmt::format("simulate cycling: {}", name));
  }
  if (!a.out.empty()) {
    std::ofstream file(a.out);
    if (!file) throw std::invalid_argument("--out: cannot write '" + a.out + "'");
    plants::write_cycling_csv(record, file);
    file.close();  // a full disk shows when the buffer is written out
    if (!file) throw std::runtime_error("--out: writing '" + a.out + "' failed (disk full or I/O error)");
  } else if (!a.json) {
    plants::write_cycling_csv(record, std::cout);
  }
  double mean = 0.0;
  for (double c : record.true_cadence_rpm) mean += c;
  mean /= static_cast<double>(std::max<std::size_t>(record.size(), 1));
  if (a.json) {
    const nlohmann::json j = fesctl::app::json_document("simulate cycling", {{"subject", subject.cyclist.name},
                     {"samples", record.size()},
                     {"sample_period_s", options.sample_period_s},
                     {"duration_s", a.duration_s},
                     {"seed", a.seed},
                     {"mean_cadence_rpm", mean},
                     {"final_cadence_rpm", record.size() ? record.cadence_rpm.back() : 0.0},
                     {"out", a.out},
                     {"wall_time_s", wall_s}});
    fesctl::app::print_json(j);
  } else if (!a.out.empty()) {
    std::cout << "wrote " << record.size() << " samples (" << a.duration_s << " s, mean cadence " << mean
              << " rpm) to " << a.out << "\n";
  }
}

CLI::App& simulate_command(CLI::App& root) {
  try {
    return *root.get_subcommand_ptr("simulate");
  } catch (const CLI::OptionNotFound&) {
    CLI::App* simulate = root.add_subcommand("simulate", "Run a virtual patient open loop");
    simulate->require_subcommand(1);
    return *simulate;
  }
}

const fesctl::app::CommandRegistrar registrar{"simulate", [](CLI::App& root) {
  CLI::App& simulate = simulate_command(root);
  auto a = std::make_shared<CyclingArgs>();
  CLI::App* cycling = simulate.add_subcommand(
      "cycling",
      "Virtual FES cyclist (rider + trike + cycle trainer) with its stimulation pattern, open loop; "
      "CSV at 50 ms: t_s, crank_angle_rad, cadence_rpm, true_cadence_rpm, pulse_width_us, resistance, "
      "active_torque_Nm, trainer_power_W");
  fesctl::app::add_path(cycling, "--subject", a->subject, "preset S1 or S2, or a subject TOML file")
      ->capture_default_str();
  using fesctl::app::add_number;
  // A day of cycling at 50 ms is 1.7 million samples; longer runs are refused at once.
  add_number(cycling, "--duration-s", a->duration_s, "simulated time in s",
             {.min = 0, .max = 86400, .min_open = true})
      ->capture_default_str();
  add_number(cycling, "--seed", a->seed, "seed of the subject's noise (>= 0)", {.min = 0, .max = 1.8e19})
      ->capture_default_str();
  fesctl::app::add_path(cycling, "--out", a->out, "CSV file (default: standard output)");
  // Pulse widths: the subject's channels' limit is checked once the subject is read.
  add_number(cycling, "--pulse-width-us", a->pulse_width_us, "constant common pulse width in us",
             {.min = 0, .max = 1000});
  add_number(cycling, "--prbs-mean-us", a->prbs_mean_us, "PRBS mean pulse width M in us",
             {.min = 0, .max = 1000});
  add_number(cycling, "--prbs-amplitude-us", a->prbs_amplitude_us, "PRBS amplitude A in us (levels M-A, M+A)",
             {.min = 0, .max = 1000, .min_open = true});
  add_number(cycling, "--prbs-hold-samples,--prbs-hold", a->prbs_hold,
             "each PRBS level is held a multiple of H samples (50 ms)", {.min = 1, .max = 100'000})
      ->capture_default_str();
  add_number(cycling, "--resistance-Nms,--resistance", a->resistance,
             "trainer resistance in N m s/rad (default: the subject's)", {.min = 0, .max = 100});
  cycling->add_option("--resistance-schedule", a->resistance_schedule,
                      "resistance steps 't0:R0,t1:R1,...' (t in s, R in N m s/rad)");
  add_number(cycling, "--start-cadence-rpm", a->start_cadence_rpm, "cadence at t = 0 (after a push-off)",
             {.min = -300, .max = 300})
      ->capture_default_str();
  cycling->add_flag("--json", a->json, "print a JSON summary (and write the CSV only with --out)");
  cycling->callback([a] { run_cycling(*a); });

  auto subject_name = std::make_shared<std::string>();
  CLI::App* subject = simulate.add_subcommand("subject", "Print a virtual subject (S1, S2 or FILE) as TOML");
  subject->add_option("subject", *subject_name, "S1, S2 or a subject TOML file")->required();
  subject->callback([subject_name] { std::cout << plants::format_subject(plants::load_subject(*subject_name)); });
}};

}  // namespace
