// graspd/server/service/auth.h: who may call, and how the server proves who it is.
//
// Bearer tokens: when the config has a token, every GraspService call must carry the metadata
// "authorization: Bearer <token>"; a missing or wrong one is UNAUTHENTICATED (the comparison
// takes the same time whatever the token). The health service stays open so that load
// balancers and probes can reach it.
// TLS: with a certificate and key the server speaks TLS only; with a client CA it also
// requires and verifies a client certificate (mutual TLS).
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "server/service/server_config.h"

namespace graspd::service {

class TokenCheck {
 public:
  explicit TokenCheck(std::string token) : token_(std::move(token)) {}
  bool enabled() const { return !token_.empty(); }
  // OK, or UNAUTHENTICATED with a reason that does not reveal the token.
  grpc::Status Check(const grpc::ServerContextBase& context) const;

 private:
  std::string token_;
};

// Insecure credentials, or TLS ones from the config's files. InvalidArgument if a file is
// unreadable.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerConfig& config);

bool ConstantTimeEquals(std::string_view a, std::string_view b);

}  // namespace graspd::service
