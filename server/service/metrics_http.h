// graspd/server/service/metrics_http.h: the HTTP endpoint Prometheus scrapes (GET /metrics).
//
// Served by civetweb (Debian's libcivetweb1) on its own small thread pool, apart from gRPC, so a
// scrape never waits behind evaluations and a slow scraper never holds a gRPC thread. Only
// GET/HEAD /metrics answer (200, text format 0.0.4); other paths are 404, other methods 405.
// No files are served (civetweb has no document root here).
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "server/service/metrics_registry.h"

struct mg_context;
struct mg_connection;

namespace graspd::service {

class MetricsHttpServer {
 public:
  // Listens on `listen` (host:port, port 0 picks a free one; IPv4, or [IPv6] if civetweb has
  // it: Debian 12's does not) and serves `registry`, which must outlive the server.
  // FailedPrecondition if it cannot listen.
  static absl::StatusOr<std::unique_ptr<MetricsHttpServer>> Start(const std::string& listen,
                                                                  const MetricsRegistry& registry);
  ~MetricsHttpServer();  // Stop()
  MetricsHttpServer(const MetricsHttpServer&) = delete;
  MetricsHttpServer& operator=(const MetricsHttpServer&) = delete;

  int port() const { return port_; }
  std::string address() const;  // host:port actually bound
  // Stops serving; waits for scrapes in progress. Idempotent.
  void Stop();

 private:
  MetricsHttpServer(std::string host, const MetricsRegistry& registry)
      : host_(std::move(host)), registry_(registry) {}
  static int HandleRequest(mg_connection* connection, void* self);

  std::string host_;
  const MetricsRegistry& registry_;
  mg_context* context_ = nullptr;
  int port_ = 0;
};

}  // namespace graspd::service
