// The sessions `fesctl session` knows: one line per session folder.
#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/crank_estimation/crank_estimation_session.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_registration.hpp"
#include "fesctl/sessions/ergometer_calibration/ergometer_calibration_session.hpp"
#include "fesctl/sessions/ergometer_training/ergometer_training_session.hpp"
#include "fesctl/sessions/isotonic/isotonic_registration.hpp"
#include "fesctl/sessions/knee/knee_registration.hpp"
#include "fesctl/sessions/latency_sweep/latency_sweep_session.hpp"
#include "fesctl/sessions/motor_assisted_trike/motor_assisted_trike_session.hpp"
#include "fesctl/sessions/motor_cadence/motor_cadence_session.hpp"
#include "fesctl/sessions/pattern_finding/pattern_finding_session.hpp"
#include "fesctl/sessions/strength_training/strength_training_session.hpp"
#include "fesctl/sessions/work_rate/work_rate_session.hpp"

namespace fesctl::sessions {

const std::vector<SessionDefinition>& session_registry() {
  // one line per session (clang-format would pack them)
  // clang-format off
  static const std::vector<SessionDefinition> sessions = {
      isotonic_cadence_session(),
      drop_foot_ilc_session(),
      knee_session(),
      ergometer_calibration_session(),
      crank_estimation_session(),
      motor_cadence_session(),
      ergometer_isokinetic_session(),
      ergometer_isotonic_session(),
      pattern_finding_session(),
      latency_sweep_session(),
      strength_training_session(),
      work_rate_session(),
      motor_assisted_trike_session(),
  };
  // clang-format on
  return sessions;
}

}  // namespace fesctl::sessions
