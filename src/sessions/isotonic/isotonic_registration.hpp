#pragma once
// `fesctl session isotonic-cadence`: the registration of the isotonic session.
#include "fesctl/sessions/common/session_definition.hpp"

namespace fesctl::sessions {

SessionDefinition isotonic_cadence_session();

}  // namespace fesctl::sessions
