// Tests of client/endpoints.h: --server values to one channel target.
#include "client/endpoints.h"

#include <gtest/gtest.h>

#include "client/exit_codes.h"

namespace graspd::client {
namespace {

void ExpectUsageError(const std::vector<std::string>& servers, const std::string& needle) {
  try {
    ResolveTarget(servers);
    ADD_FAILURE() << "no error for " << servers[0];
  } catch (const CommandError& e) {
    EXPECT_EQ(e.exit_code(), kExitUsage);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// One server is passed to gRPC as given.
TEST(Endpoints, OneServerAsGiven) {
  ChannelTarget target = ResolveTarget({"graspd.lab:50051"});
  EXPECT_EQ(target.target, "graspd.lab:50051");
  EXPECT_EQ(target.tls_host, "graspd.lab");
}

// Several servers, repeated or comma-separated, become one ipv4: list for round_robin.
TEST(Endpoints, ListsBecomeOneIpv4Target) {
  ChannelTarget target = ResolveTarget({"127.0.0.1:5001, 127.0.0.2:5002", "10.0.0.1:5003"});
  EXPECT_EQ(target.target, "ipv4:127.0.0.1:5001,127.0.0.2:5002,10.0.0.1:5003");
  EXPECT_EQ(target.endpoints,
            (std::vector<std::string>{"127.0.0.1:5001", "127.0.0.2:5002", "10.0.0.1:5003"}));
  EXPECT_EQ(target.tls_host, "127.0.0.1");
}

// IPv6 literals keep their brackets in an ipv6: list.
TEST(Endpoints, Ipv6Lists) {
  EXPECT_EQ(ResolveTarget({"[::1]:5001,[::1]:5002"}).target, "ipv6:[::1]:5001,[::1]:5002");
}

// A dns:/// name goes to gRPC unchanged (a headless Service resolves to every pod).
TEST(Endpoints, DnsNamePassesThrough) {
  ChannelTarget target = ResolveTarget({"dns:///graspd.default.svc:50051"});
  EXPECT_EQ(target.target, "dns:///graspd.default.svc:50051");
  EXPECT_EQ(target.tls_host, "graspd.default.svc");
}

// Malformed values are usage errors that name them.
TEST(Endpoints, RefusesMalformedServers) {
  ExpectUsageError({"dns:///a:1,127.0.0.1:2"}, "must be the only server");
  ExpectUsageError({"127.0.0.1"}, "expected host:port");
  ExpectUsageError({"127.0.0.1:0"}, "port in [1, 65535]");
  ExpectUsageError({"127.0.0.1:http"}, "port in [1, 65535]");
  ExpectUsageError({"[::1:5"}, "[IPv6]:port");
  ExpectUsageError({"127.0.0.1:1,[::1]:2"}, "all have IPv4 or all IPv6");
  ExpectUsageError({" , "}, "no server given");
}

}  // namespace
}  // namespace graspd::client
