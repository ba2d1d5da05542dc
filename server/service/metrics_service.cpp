// graspd/server/service/metrics_service.cpp
#include "server/service/metrics_service.h"

#include <google/protobuf/descriptor.h>

#include <chrono>
#include <string>

#include "graspd/v1/grasp_service.pb.h"
#include "server/service/worker_pool.h"

namespace graspd::service {
namespace {

// From a millisecond (FK, plugin lists) to the five minutes a long evaluation may take.
const std::vector<double> kLatencyBounds = {0.001, 0.0025, 0.005, 0.01,  0.025, 0.05,
                                            0.1,   0.25,   0.5,   1.0,   2.5,   5.0,
                                            10.0,  30.0,   60.0,  120.0, 300.0};

constexpr std::string_view kEvaluateMethod = "/graspd.v1.GraspService/EvaluateGrasps";

// "/pkg.Service/Method" split in two; both "unknown" unless the method is one graspd serves.
std::pair<std::string, std::string> ServiceAndMethod(const char* path) {
  const std::string full = path ? path : "";
  const auto slash = full.rfind('/');
  if (full.size() < 3 || full.front() != '/' || slash == 0 || slash == std::string::npos) {
    return {"unknown", "unknown"};
  }
  std::string service = full.substr(1, slash - 1);
  std::string method = full.substr(slash + 1);
  // gRPC's own health service is built without the C++ descriptor; every other service graspd
  // registers is generated code and so in the generated pool.
  const bool known = service == "grpc.health.v1.Health" ||
                     google::protobuf::DescriptorPool::generated_pool()->FindMethodByName(
                         service + "." + method) != nullptr;
  if (!known) return {"unknown", "unknown"};
  return {std::move(service), std::move(method)};
}

std::string OutcomeLabel(v1::Outcome outcome) {
  std::string name = v1::Outcome_Name(outcome);
  constexpr std::string_view kPrefix = "OUTCOME_";
  if (name.rfind(kPrefix, 0) == 0) name = name.substr(kPrefix.size());
  return name.empty() ? std::string("UNKNOWN") : name;
}

class RpcMetricsInterceptor final : public grpc::experimental::Interceptor {
 public:
  RpcMetricsInterceptor(ServiceMetrics& metrics, const char* path)
      : metrics_(metrics), start_(std::chrono::steady_clock::now()) {
    auto [service, method] = ServiceAndMethod(path);
    is_evaluate_ = path != nullptr && kEvaluateMethod == path;
    service_ = std::move(service);
    method_ = std::move(method);
  }
  // A call torn down without sending a status (the client vanished first) still counts.
  ~RpcMetricsInterceptor() override {
    if (!recorded_) Record(grpc::StatusCode::CANCELLED);
  }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    using grpc::experimental::InterceptionHookPoints;
    if (is_evaluate_ &&
        methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_MESSAGE)) {
      // The unserialised message is the event the reactor passed to StartWrite.
      const auto* event = static_cast<const v1::EvaluateGraspsEvent*>(methods->GetSendMessage());
      if (event != nullptr && event->has_outcome()) {
        metrics_.trial_outcomes()
            .WithLabels({OutcomeLabel(event->outcome().trial().outcome())})
            .Increment();
      }
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS) &&
        !recorded_) {
      Record(methods->GetSendStatus().error_code());
    }
    methods->Proceed();
  }

 private:
  void Record(grpc::StatusCode code) {
    recorded_ = true;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    metrics_.handled().WithLabels({service_, method_, StatusCodeName(code)}).Increment();
    metrics_.handling_seconds().WithLabels({service_, method_}).Observe(seconds);
  }

  ServiceMetrics& metrics_;
  const std::chrono::steady_clock::time_point start_;
  std::string service_;
  std::string method_;
  bool is_evaluate_ = false;
  bool recorded_ = false;
};

class RpcMetricsInterceptorFactory final
    : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit RpcMetricsInterceptorFactory(ServiceMetrics& metrics) : metrics_(metrics) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    return new RpcMetricsInterceptor(metrics_, info->method());
  }

 private:
  ServiceMetrics& metrics_;
};

}  // namespace

const char* StatusCodeName(int code) {
  static constexpr const char* kNames[] = {"OK",
                                           "CANCELLED",
                                           "UNKNOWN",
                                           "INVALID_ARGUMENT",
                                           "DEADLINE_EXCEEDED",
                                           "NOT_FOUND",
                                           "ALREADY_EXISTS",
                                           "PERMISSION_DENIED",
                                           "RESOURCE_EXHAUSTED",
                                           "FAILED_PRECONDITION",
                                           "ABORTED",
                                           "OUT_OF_RANGE",
                                           "UNIMPLEMENTED",
                                           "INTERNAL",
                                           "UNAVAILABLE",
                                           "DATA_LOSS",
                                           "UNAUTHENTICATED"};
  if (code < 0 || code >= static_cast<int>(std::size(kNames))) return "UNKNOWN";
  return kNames[code];
}

ServiceMetrics::ServiceMetrics(MetricsRegistry& registry)
    : registry_(registry),
      handled_(registry.AddCounter("graspd_grpc_server_handled_total",
                                   "RPCs completed on the server, by method and status code.",
                                   {"grpc_service", "grpc_method", "grpc_code"})),
      handling_seconds_(registry.AddHistogram(
          "graspd_grpc_server_handling_seconds",
          "Time from the start of an RPC to its status being sent, in seconds.",
          {"grpc_service", "grpc_method"}, kLatencyBounds)),
      trial_outcomes_(registry.AddCounter(
          "graspd_trial_outcomes_total",
          "Candidate outcomes streamed to clients by EvaluateGrasps, by outcome.", {"outcome"})),
      trials_in_flight_(
          registry
              .AddGauge("graspd_trials_in_flight", "Physics trials running on the worker pool now.")
              .WithLabels({})) {}

void ServiceMetrics::WatchPool(const WorkerPool& pool) {
  registry_.AddGaugeFunction("graspd_worker_queue_depth", "Jobs accepted and waiting for a worker.",
                             [&pool] { return static_cast<double>(pool.queued()); });
  registry_.AddGaugeFunction("graspd_workers_busy", "Workers running a job now.",
                             [&pool] { return static_cast<double>(pool.running()); });
  // Fixed for the pool's life; read now, since Stop() empties the thread list.
  registry_.AddGaugeFunction("graspd_workers", "Worker threads in the pool.",
                             [workers = static_cast<double>(pool.workers())] { return workers; });
}

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>
ServiceMetrics::InterceptorFactory() {
  return std::make_unique<RpcMetricsInterceptorFactory>(*this);
}

}  // namespace graspd::service
