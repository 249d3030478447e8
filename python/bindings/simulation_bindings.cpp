// fesctl.simulate_cycling: an open-loop run of the virtual FES cyclist (rider + trike + cycle
// trainer, plants/) with its crank-angle stimulation pattern, as `fesctl simulate cycling`
// runs it, recorded at the 50 ms control rate.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "fesctl/plants/cycling_run.hpp"
#include "fesctl/plants/subject_file.hpp"

namespace fesctl::python {

namespace {

py::dict record_arrays(plants::CyclingRecord&& r) {
  py::dict d;
  d["t_s"] = to_array(std::move(r.t_s));
  d["crank_angle_rad"] = to_array(std::move(r.crank_angle_rad));
  d["cadence_rpm"] = to_array(std::move(r.cadence_rpm));
  d["true_cadence_rpm"] = to_array(std::move(r.true_cadence_rpm));
  d["pulse_width_us"] = to_array(std::move(r.pulse_width_us));
  d["resistance_Nms"] = to_array(std::move(r.resistance_Nms));
  d["active_torque_Nm"] = to_array(std::move(r.active_torque_Nm));
  d["trainer_power_W"] = to_array(std::move(r.trainer_power_W));
  return d;
}

}  // namespace

void bind_simulation(py::module_& m) {
  m.def(
      "simulate_cycling",
      [](const py::object& pulse_width_us, const std::string& subject_name, double duration_s,
         std::uint64_t seed, std::optional<std::variant<double, std::string>> resistance,
         double start_cadence_rpm) {
        const plants::VirtualSubject subject = plants::load_subject(subject_name);
        plants::CyclingRunOptions options;
        options.duration_s = duration_s;
        options.seed = seed;
        options.start_cadence_rpm = start_cadence_rpm;
        if (resistance) {
          if (const double* r = std::get_if<double>(&*resistance)) {
            if (!std::isfinite(*r) || *r < 0.0)
              throw std::invalid_argument("resistance = " + std::to_string(*r) + " N m s/rad must be >= 0");
            options.resistance = {{0.0, *r}};
          } else {
            options.resistance = plants::parse_resistance_schedule(std::get<std::string>(*resistance));
          }
        }
        options.validate();
        const auto n = static_cast<std::size_t>(std::llround(duration_s / options.sample_period_s));
        std::vector<double> widths;
        if (py::isinstance<py::float_>(pulse_width_us) || py::isinstance<py::int_>(pulse_width_us)) {
          widths.assign(n, pulse_width_us.cast<double>());
        } else {
          widths = to_vector(pulse_width_us.cast<DoubleArray>(), "pulse_width_us");
          if (widths.size() != n) {
            throw std::invalid_argument("pulse_width_us has " + std::to_string(widths.size()) +
                                        " samples; duration_s / 0.05 s = " + std::to_string(n) +
                                        " are needed");
          }
        }
        for (std::size_t k = 0; k < widths.size(); ++k) {
          if (!std::isfinite(widths[k]) || widths[k] < 0.0) {
            throw std::invalid_argument("pulse_width_us[" + std::to_string(k) +
                                        "] = " + std::to_string(widths[k]) + " must be >= 0");
          }
        }
        plants::CyclingRecord record;
        {
          py::gil_scoped_release unlocked;
          record = plants::simulate_cycling(subject, options, [&widths](std::size_t k) { return widths[k]; });
        }
        return record_arrays(std::move(record));
      },
      py::arg("pulse_width_us"), py::arg("subject") = "S1", py::arg("duration_s") = 60.0, py::arg("seed") = 1,
      py::arg("resistance") = py::none(), py::arg("start_cadence_rpm") = 50.0,
      "Open-loop run of the virtual FES cyclist, as `fesctl simulate cycling`: subject 'S1', 'S2' or a "
      "subject "
      "TOML file; pulse_width_us a constant or one value per 50 ms sample (e.g. fesctl.prbs(...)); "
      "resistance "
      "None (the subject's), N m s/rad, or a schedule 't0:R0,t1:R1'. Returns a dict of arrays: t_s, "
      "crank_angle_rad, cadence_rpm, true_cadence_rpm, pulse_width_us, resistance_Nms, active_torque_Nm, "
      "trainer_power_W.");
}

}  // namespace fesctl::python
