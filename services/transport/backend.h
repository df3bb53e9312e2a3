// For the backends only: a backend's typed writer or reader made from the
// MessageType the type-erased Participant interface passes.
#pragma once

#include <memory>
#include <stdexcept>
#include <utility>

#include "services/transport/messages.h"

namespace sigmaplan::transport {

/// std::make_unique<Impl<T>>(args...) as a Base, for the domain type T of `type`.
template <template <class> class Impl, class Base, class... Args>
std::unique_ptr<Base> MakeForType(msgs::MessageType type, Args&&... args) {
  switch (type) {
#define SIGMAPLAN_CASE(domain, pkg, wire) \
  case msgs::MessageType::k##domain:      \
    return std::make_unique<Impl<msgs::domain>>(std::forward<Args>(args)...);
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  throw std::logic_error("unknown message type");
}

}  // namespace sigmaplan::transport
