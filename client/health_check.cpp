#include "client/health_check.h"

#include "grpc/health/v1/health.grpc.pb.h"

namespace graspd::client {

HealthReport CheckHealth(const std::shared_ptr<grpc::Channel>& channel, const CallOptions& call,
                         const std::string& service) {
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  call.Apply(&context);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  HealthReport report;
  report.status = stub->Check(&context, request, &response);
  if (report.status.ok()) {
    const int status = response.status();
    report.serving =
        status >= 0 && status <= 3 ? static_cast<ServingStatus>(status) : ServingStatus::kUnknown;
  }
  return report;
}

std::string ServingStatusName(ServingStatus status) {
  switch (status) {
    case ServingStatus::kServing:
      return "SERVING";
    case ServingStatus::kNotServing:
      return "NOT_SERVING";
    case ServingStatus::kServiceUnknown:
      return "SERVICE_UNKNOWN";
    default:
      return "UNKNOWN";
  }
}

}  // namespace graspd::client
