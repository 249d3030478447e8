#pragma once
// `fesctl session drop-foot-ilc`: the registration of the drop-foot ILC session.
#include "fesctl/sessions/common/session_definition.hpp"

namespace fesctl::sessions {

SessionDefinition drop_foot_ilc_session();

}  // namespace fesctl::sessions
