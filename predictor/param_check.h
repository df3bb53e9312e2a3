// One-line range checks for parameter structs, shared by every layer:
// RequireParam(m.samples > 0, "mppi.samples", "> 0", m.samples) throws
// std::invalid_argument("mppi.samples must be > 0, got -3").
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace sigmaplan {

template <typename T>
void RequireParam(bool ok, const std::string& field, const char* what, const T& got) {
  if (!ok) {
    std::ostringstream os;
    os << field << " must be " << what << ", got " << got;
    throw std::invalid_argument(os.str());
  }
}

}  // namespace sigmaplan
