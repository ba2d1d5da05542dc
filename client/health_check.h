// graspd/client/health_check.h: a client for grpc.health.v1.Health/Check (the stubs generated
// from proto/grpc/health/v1/health.proto into graspd_proto).
#pragma once

#include <grpcpp/channel.h>
#include <grpcpp/support/status.h>

#include <memory>
#include <string>

#include "client/channel.h"

namespace graspd::client {

enum class ServingStatus { kUnknown = 0, kServing = 1, kNotServing = 2, kServiceUnknown = 3 };

struct HealthReport {
  grpc::Status status;  // of the RPC
  ServingStatus serving = ServingStatus::kUnknown;
  bool ok() const { return status.ok() && serving == ServingStatus::kServing; }
};

// `service` "" asks about the whole server. Never throws.
HealthReport CheckHealth(const std::shared_ptr<grpc::Channel>& channel, const CallOptions& call,
                         const std::string& service = "");

std::string ServingStatusName(ServingStatus status);  // "SERVING", ...

}  // namespace graspd::client
