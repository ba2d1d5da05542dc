// graspd/server/service/server.h: one running graspd: plugins, worker pool, gRPC server with
// health and reflection.
//
// Start() binds the listen address with port reuse off (gRPC shares a port between processes by
// default, which would let two servers split the traffic silently; graspd refuses instead).
// BeginShutdown() marks health NOT_SERVING, stops accepting calls and lets in-flight calls
// drain for the grace period before cancelling them; Wait() returns when all is done.
// With metrics_listen set, a Prometheus endpoint (metrics_http.h) serves the call counts and
// latencies every call records through an interceptor (metrics_service.h).
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "server/plugin/registry.h"
#include "server/service/grasp_service.h"
#include "server/service/hand_models.h"
#include "server/service/metrics_http.h"
#include "server/service/metrics_registry.h"
#include "server/service/metrics_service.h"
#include "server/service/server_config.h"
#include "server/service/servo_service.h"
#include "server/service/worker_pool.h"

namespace graspd::service {

class GraspdServer {
 public:
  // Loads plugins (refusals are logged and do not stop the server), starts the pool and gRPC.
  // FailedPrecondition when the address cannot be bound (for example, in use).
  static absl::StatusOr<std::unique_ptr<GraspdServer>> Start(ServerConfig config);
  ~GraspdServer();

  int port() const { return port_; }
  std::string address() const;  // host:port actually bound
  // The metrics endpoint's host:port actually bound; empty when metrics are off.
  std::string metrics_address() const;
  const plugin::PluginRegistry& registry() const { return registry_; }

  void BeginShutdown();
  void Wait();

 private:
  GraspdServer() = default;
  ServerConfig config_;
  plugin::PluginRegistry registry_;
  HandModels hands_;
  std::unique_ptr<ObjectStore> objects_;
  std::unique_ptr<WorkerPool> pool_;
  // Null when metrics are off. Declared before the services and the gRPC server, whose
  // interceptor factory refers to them, so they are destroyed after.
  std::unique_ptr<MetricsRegistry> metrics_registry_;
  std::unique_ptr<ServiceMetrics> metrics_;
  std::unique_ptr<GraspServiceImpl> service_;
  std::unique_ptr<ServoServiceImpl> servo_service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  // The endpoint reads the pool's gauges, so it stops first (in the destructor and Wait).
  std::unique_ptr<MetricsHttpServer> metrics_http_;
};

}  // namespace graspd::service
