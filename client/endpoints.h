// graspd/client/endpoints.h: `--server` values turned into one gRPC channel target.
//
// One server: "host:port" as given (gRPC resolves it by DNS). Several: every host resolved to
// addresses here and joined into one "ipv4:a:p,b:p" (or "ipv6:") target, so a single channel
// balances over all of them with round_robin and a failed call can be retried on the next
// server. A name with a scheme ("dns:///graspd.lab:50051", "ipv4:...", "unix:...") is passed to
// gRPC unchanged and must be the only server: a Kubernetes headless Service resolves to all its
// pods that way.
#pragma once

#include <string>
#include <vector>

namespace graspd::client {

struct ChannelTarget {
  std::string target;                  // for grpc::CreateCustomChannel
  std::vector<std::string> endpoints;  // each server as "host:port" (or the one scheme name)
  std::string tls_host;                // the name a server certificate must carry by default
};

// `servers`: each element a server or a comma list of servers.
// @throws CommandError(kExitUsage) for malformed values; CommandError(kExitRpc) if a host name
//         does not resolve.
ChannelTarget ResolveTarget(const std::vector<std::string>& servers);

// Splits comma lists and trims blanks.
std::vector<std::string> SplitServerList(const std::vector<std::string>& servers);

// The round_robin service config every graspctl channel uses.
inline constexpr const char* kRoundRobinServiceConfig =
    R"({"loadBalancingConfig":[{"round_robin":{}}]})";

}  // namespace graspd::client
