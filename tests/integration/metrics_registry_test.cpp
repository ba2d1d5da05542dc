// Tests of graspd's Prometheus registry and text exposition (server/service/metrics_*.h): exact
// text for known values, escaping, cumulative buckets, and refusals of bad names. Lives with the
// integration tests because the endpoint test (metrics_endpoint_test.py) scrapes the same text
// from a real graspd.
#include "server/service/metrics_registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "server/service/metrics_service.h"
#include "server/service/metrics_text.h"
#include "server/service/server_config.h"

namespace graspd::service {
namespace {

// A counter with labels renders HELP, TYPE and one line per child in label order.
TEST(MetricsRegistry, CounterText) {
  MetricsRegistry registry;
  auto& calls = registry.AddCounter("rpc_total", "Calls.", {"method", "code"});
  calls.WithLabels({"B", "OK"}).Increment(2);
  calls.WithLabels({"A", "OK"}).Increment();
  EXPECT_EQ(registry.Render(),
            "# HELP rpc_total Calls.\n"
            "# TYPE rpc_total counter\n"
            "rpc_total{method=\"A\",code=\"OK\"} 1\n"
            "rpc_total{method=\"B\",code=\"OK\"} 2\n");
}

// A histogram's buckets are cumulative, +Inf equals the count, and bounds are inclusive.
TEST(MetricsRegistry, HistogramBucketsAreCumulative) {
  MetricsRegistry registry;
  auto& latency = registry.AddHistogram("lat_seconds", "Latency.", {}, {0.25, 1.0});
  Histogram& h = latency.WithLabels({});
  // Binary fractions, so that the sum is exact.
  h.Observe(0.125);
  h.Observe(0.25);  // on the bound: in le="0.25"
  h.Observe(0.5);
  h.Observe(7.0);
  EXPECT_EQ(registry.Render(),
            "# HELP lat_seconds Latency.\n"
            "# TYPE lat_seconds histogram\n"
            "lat_seconds_bucket{le=\"0.25\"} 2\n"
            "lat_seconds_bucket{le=\"1\"} 3\n"
            "lat_seconds_bucket{le=\"+Inf\"} 4\n"
            "lat_seconds_sum 7.875\n"
            "lat_seconds_count 4\n");
}

// Label values escape backslash, quote and newline; HELP escapes backslash and newline only.
TEST(MetricsRegistry, Escaping) {
  MetricsRegistry registry;
  registry.AddGauge("g", "a \"quoted\" \\ help\nline two", {"path"})
      .WithLabels({"C:\\dir \"x\"\nend"})
      .Set(-1.5);
  EXPECT_EQ(registry.Render(),
            "# HELP g a \"quoted\" \\\\ help\\nline two\n"
            "# TYPE g gauge\n"
            "g{path=\"C:\\\\dir \\\"x\\\"\\nend\"} -1.5\n");
}

// Special values are written the way Prometheus reads them.
TEST(MetricsText, NumberFormats) {
  EXPECT_EQ(FormatMetricValue(0.0), "0");
  EXPECT_EQ(FormatMetricValue(12345678.0), "12345678");
  EXPECT_EQ(FormatMetricValue(0.25), "0.25");
  EXPECT_EQ(FormatMetricValue(1e-9), "1e-09");
  EXPECT_EQ(FormatMetricValue(std::numeric_limits<double>::infinity()), "+Inf");
  EXPECT_EQ(FormatMetricValue(-std::numeric_limits<double>::infinity()), "-Inf");
  EXPECT_EQ(FormatMetricValue(std::nan("")), "NaN");
  // Shortest round trip: parsing the text gives the same double back.
  const double third = 1.0 / 3.0;
  EXPECT_EQ(std::stod(FormatMetricValue(third)), third);
}

// Bad names, repeated names, reserved labels and bad bounds are refused with the reason.
TEST(MetricsRegistry, RefusesBadDefinitions) {
  MetricsRegistry registry;
  registry.AddCounter("ok_total", "fine");
  auto message = [](auto&& define) {
    try {
      define();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message([&] { registry.AddCounter("ok_total", "again"); }).find("twice"),
            std::string::npos);
  EXPECT_NE(message([&] { registry.AddCounter("1bad", "x"); }).find("1bad"), std::string::npos);
  EXPECT_NE(message([&] { registry.AddCounter("c", "x", {"__reserved"}); }).find("__reserved"),
            std::string::npos);
  EXPECT_NE(message([&] { registry.AddHistogram("h", "x", {"le"}, {1.0}); }).find("'le'"),
            std::string::npos);
  EXPECT_NE(message([&] {
              registry.AddHistogram("h2", "x", {}, {1.0, 1.0});
            }).find("increasing"),
            std::string::npos);
  EXPECT_NE(message([&] {
              registry.AddCounter("c2", "x", {"a"}).WithLabels({"1", "2"});
            }).find("2 label values for 1"),
            std::string::npos);
  EXPECT_NE(
      message([&] { registry.AddCounter("c3", "x").WithLabels({}).Increment(-1); }).find("< 0"),
      std::string::npos);
}

// Concurrent increments from several threads are all counted (atomic updates, no lost adds).
TEST(MetricsRegistry, ConcurrentIncrements) {
  MetricsRegistry registry;
  auto& family = registry.AddCounter("n_total", "n", {"t"});
  auto& histogram = registry.AddHistogram("h_seconds", "h", {}, {0.5}).WithLabels({});
  constexpr int kThreads = 4, kEach = 10000;
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&] {
      for (int k = 0; k < kEach; ++k) {
        family.WithLabels({"x"}).Increment();
        histogram.Observe(0.25);
      }
    });
  }
  for (auto& thread : threads)
    thread.join();
  EXPECT_EQ(family.WithLabels({"x"}).value(), kThreads * kEach);
  EXPECT_EQ(histogram.snapshot().count, std::uint64_t{kThreads * kEach});
  EXPECT_EQ(histogram.snapshot().cumulative.front(), std::uint64_t{kThreads * kEach});
}

// A gauge function is read at each scrape.
TEST(MetricsRegistry, GaugeFunctionReadsAtScrape) {
  MetricsRegistry registry;
  int depth = 3;
  registry.AddGaugeFunction("depth", "Queue depth.", [&depth] { return double(depth); });
  EXPECT_NE(registry.Render().find("\ndepth 3\n"), std::string::npos);
  depth = 5;
  EXPECT_NE(registry.Render().find("\ndepth 5\n"), std::string::npos);
}

// The service's status-code names are gRPC's canonical ones.
TEST(ServiceMetrics, StatusCodeNames) {
  EXPECT_STREQ(StatusCodeName(0), "OK");
  EXPECT_STREQ(StatusCodeName(8), "RESOURCE_EXHAUSTED");
  EXPECT_STREQ(StatusCodeName(14), "UNAVAILABLE");
  EXPECT_STREQ(StatusCodeName(16), "UNAUTHENTICATED");
  EXPECT_STREQ(StatusCodeName(99), "UNKNOWN");
}

// graspd's flags after argv[0], parsed and validated.
absl::StatusOr<ServerConfig> Parse(std::initializer_list<const char*> flags) {
  const char* argv[8] = {"graspd"};
  int argc = 1;
  for (const char* flag : flags)
    argv[argc++] = flag;
  return ParseServerConfig(argc, argv, nullptr);
}

// Metrics are off by default; a loopback address is accepted as given.
TEST(MetricsConfig, OffByDefaultLoopbackAccepted) {
  absl::StatusOr<ServerConfig> config = Parse({});
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->metrics_listen, "");
  for (const char* address : {"127.0.0.1:9464", "localhost:0", "[::1]:9464"}) {
    config = Parse({"--metrics-listen", address});
    ASSERT_TRUE(config.ok()) << address << ": " << config.status();
    EXPECT_EQ(config->metrics_listen, address);
  }
}

// Beyond loopback needs --metrics-allow-remote (plain HTTP, no token), and the message says so.
TEST(MetricsConfig, RemoteNeedsExplicitPermission) {
  absl::StatusOr<ServerConfig> refused = Parse({"--metrics-listen", "0.0.0.0:9464"});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(refused.status().message().find("metrics_listen = '0.0.0.0:9464'"), std::string::npos)
      << refused.status();
  EXPECT_NE(refused.status().message().find("metrics_allow_remote"), std::string::npos);
  EXPECT_TRUE(Parse({"--metrics-listen", "0.0.0.0:9464", "--metrics-allow-remote"}).ok());
}

// Addresses the endpoint cannot use are refused before anything starts.
TEST(MetricsConfig, RefusesMalformedAddresses) {
  for (const char* address : {"9464", "127.0.0.1:", "127.0.0.1:http", "127.0.0.1:99999", ":9464",
                              "unix:/tmp/metrics.sock"}) {
    absl::StatusOr<ServerConfig> config = Parse({"--metrics-listen", address});
    ASSERT_FALSE(config.ok()) << address;
    EXPECT_NE(config.status().message().find("metrics_listen"), std::string::npos)
        << config.status();
  }
}

}  // namespace
}  // namespace graspd::service
