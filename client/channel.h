// graspd/client/channel.h: gRPC channels and per-call settings (deadline, bearer token) for
// graspctl.
//
// Every channel uses round_robin (endpoints.h) and accepts replies of any size (trajectories
// can exceed gRPC's 4 MiB default). TLS is optional: a CA file to trust the server, and a
// client certificate and key for mutual TLS. The bearer token is sent as call metadata
// `authorization: Bearer TOKEN` on every call.
#pragma once

#include <grpcpp/channel.h>
#include <grpcpp/client_context.h>
#include <grpcpp/support/status.h>

#include <memory>
#include <string>

#include "client/endpoints.h"

namespace graspd::client {

struct TlsFiles {
  std::string ca_file;      // PEM roots to trust; empty with TLS on: the system's roots
  std::string cert_file;    // PEM client certificate chain (mutual TLS), with key_file
  std::string key_file;     // PEM client private key
  std::string server_name;  // expected name in the server's certificate; empty: the host's
  bool enabled() const { return !ca_file.empty() || !cert_file.empty() || !key_file.empty(); }
};

// @throws CommandError(kExitUsage) if a TLS file cannot be read or cert/key come alone.
std::shared_ptr<grpc::Channel> MakeChannel(const ChannelTarget& target, const TlsFiles& tls);

// What every call carries.
struct CallOptions {
  double timeout_s = 0.0;  // deadline from the start of the call; <= 0: none
  std::string token;       // bearer token; empty: no authorization metadata

  void Apply(grpc::ClientContext* context) const;
};

// "UNAVAILABLE", "NOT_FOUND", ...
std::string StatusCodeName(grpc::StatusCode code);
// "UNAVAILABLE: failed to connect to all addresses"
std::string FormatStatus(const grpc::Status& status);

}  // namespace graspd::client
