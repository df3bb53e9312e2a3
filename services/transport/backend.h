// For the backends only: a backend's typed writer or reader made from the
// MessageType the type-erased Participant interface passes.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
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

/// The files of a DDS Security enclave (ParticipantOptions::security_enclave),
/// each as the file:// URI both vendors' plugins take.
struct EnclaveFiles {
  std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
};

/// The files of the enclave `dir`; throws std::runtime_error naming the
/// first one missing.
inline EnclaveFiles ReadEnclave(const std::string& dir) {
  const std::filesystem::path base = std::filesystem::absolute(dir);
  auto file = [&](const char* name) {
    const std::filesystem::path path = base / name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      throw std::runtime_error("DDS Security: the enclave " + base.string() + " has no " + name +
                               " (make the keystore with deploy/security/make_keystore.sh)");
    }
    return "file://" + path.string();
  };
  return {file("identity_ca.cert.pem"),    file("cert.pem"),       file("key.pem"),
          file("permissions_ca.cert.pem"), file("governance.p7s"), file("permissions.p7s")};
}

}  // namespace sigmaplan::transport
