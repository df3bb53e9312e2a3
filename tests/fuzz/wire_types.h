// The message types the wire harness chooses from (first input byte).
#pragma once

#include "services/transport/messages.h"

namespace sigmaplan::fuzz {

#define SIGMAPLAN_COUNT(domain, pkg, wire) +1
inline constexpr int kWireTypes = 0 SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_COUNT);
#undef SIGMAPLAN_COUNT

}  // namespace sigmaplan::fuzz
