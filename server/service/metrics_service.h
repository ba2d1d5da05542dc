// graspd/server/service/metrics_service.h: the metrics graspd exports, and the gRPC server
// interceptor that counts every call.
//
// Names follow go-grpc-prometheus so existing dashboards read them:
//   graspd_grpc_server_handled_total{grpc_service,grpc_method,grpc_code}   counter
//   graspd_grpc_server_handling_seconds{grpc_service,grpc_method}          histogram
//   graspd_trial_outcomes_total{outcome}     outcomes sent to clients (HELD, SLIPPED, ...)
//   graspd_trials_in_flight                  physics trials running now
//   graspd_worker_queue_depth, graspd_workers_busy, graspd_workers   (read from the pool)
// The interceptor sees every call, whatever handler path finishes it, so no handler has to
// remember to count. A method that is not in a registered service is labelled "unknown" so a
// client cannot grow the label sets without bound.
#pragma once

#include <grpcpp/support/server_interceptor.h>

#include <memory>

#include "server/service/metrics_registry.h"

namespace graspd::service {

class WorkerPool;

class ServiceMetrics {
 public:
  // Registers the families on `registry`, which must outlive this object.
  explicit ServiceMetrics(MetricsRegistry& registry);

  // Adds the pool's gauges; `pool` must outlive every later Render of the registry.
  void WatchPool(const WorkerPool& pool);

  MetricsRegistry& registry() { return registry_; }
  MetricFamily<Counter>& handled() { return handled_; }
  MetricFamily<Histogram>& handling_seconds() { return handling_seconds_; }
  MetricFamily<Counter>& trial_outcomes() { return trial_outcomes_; }
  Gauge& trials_in_flight() { return trials_in_flight_; }

  // One factory for grpc::ServerBuilder::experimental().SetInterceptorCreators.
  std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> InterceptorFactory();

 private:
  MetricsRegistry& registry_;
  MetricFamily<Counter>& handled_;
  MetricFamily<Histogram>& handling_seconds_;
  MetricFamily<Counter>& trial_outcomes_;
  Gauge& trials_in_flight_;
};

// Counts a trial in graspd_trials_in_flight for its lifetime; a null `metrics` counts nothing.
class TrialInFlight {
 public:
  explicit TrialInFlight(ServiceMetrics* metrics)
      : gauge_(metrics ? &metrics->trials_in_flight() : nullptr) {
    if (gauge_) gauge_->Increment();
  }
  ~TrialInFlight() {
    if (gauge_) gauge_->Decrement();
  }
  TrialInFlight(const TrialInFlight&) = delete;
  TrialInFlight& operator=(const TrialInFlight&) = delete;

 private:
  Gauge* gauge_;
};

// The canonical upper-case name of a gRPC status code ("OK", "UNAVAILABLE", ...).
const char* StatusCodeName(int code);

}  // namespace graspd::service
