#pragma once
// `fesctl session knee`: the registration of the knee-angle session (seed 003).
#include "fesctl/sessions/common/session_definition.hpp"

namespace fesctl::sessions {

SessionDefinition knee_session();

}  // namespace fesctl::sessions
