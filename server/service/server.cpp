// graspd/server/service/server.cpp
#include "server/service/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include <chrono>

#include "server/common/strings.h"
#include "server/service/auth.h"
#include "server/service/logging.h"

namespace graspd::service {

absl::StatusOr<std::unique_ptr<GraspdServer>> GraspdServer::Start(ServerConfig config) {
  std::unique_ptr<GraspdServer> self(new GraspdServer());
  self->config_ = std::move(config);
  const ServerConfig& c = self->config_;

  for (const plugin::LoadError& e : self->registry_.LoadDirectory(c.plugin_dir)) {
    Log(LogLevel::kError, "plugin refused", {{"file", e.path.string()}, {"reason", e.message}});
  }
  for (const plugin::PluginInfo& p : self->registry_.List()) {
    Log(LogLevel::kInfo, "plugin loaded",
        {{"name", p.name}, {"version", p.version}, {"file", p.path.string()}});
  }

  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = MakeServerCredentials(c);
  if (!credentials.ok()) return credentials.status();

  self->pool_ = std::make_unique<WorkerPool>(c.workers, c.queue_capacity);
  self->objects_ = std::make_unique<ObjectStore>(c.object_cache_bytes);
  self->service_ = std::make_unique<GraspServiceImpl>(self->config_, self->registry_, self->hands_,
                                                      *self->objects_, *self->pool_);
  if (!c.metrics_listen.empty()) {
    self->metrics_registry_ = std::make_unique<MetricsRegistry>();
    self->metrics_ = std::make_unique<ServiceMetrics>(*self->metrics_registry_);
    self->metrics_->WatchPool(*self->pool_);
    self->service_->set_metrics(self->metrics_.get());
  }

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(static_cast<int>(c.max_message_bytes));
  builder.SetMaxSendMessageSize(static_cast<int>(c.max_message_bytes));
  builder.AddListeningPort(c.listen, *credentials, &self->port_);
  builder.RegisterService(self->service_.get());
  self->servo_service_ = std::make_unique<ServoServiceImpl>(
      self->config_, self->registry_, self->hands_, *self->objects_, *self->pool_);
  builder.RegisterService(self->servo_service_.get());
  if (self->metrics_) {
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> creators;
    creators.push_back(self->metrics_->InterceptorFactory());
    builder.experimental().SetInterceptorCreators(std::move(creators));
  }
  self->server_ = builder.BuildAndStart();
  if (self->server_ == nullptr || self->port_ == 0) {
    return absl::FailedPreconditionError(
        Cat("cannot listen on ", c.listen, " (address in use, or not an address of this host)"));
  }
  if (self->metrics_) {
    absl::StatusOr<std::unique_ptr<MetricsHttpServer>> http =
        MetricsHttpServer::Start(c.metrics_listen, *self->metrics_registry_);
    if (!http.ok()) return http.status();
    self->metrics_http_ = *std::move(http);
    Log(LogLevel::kInfo, "metrics serving",
        {{"address", self->metrics_http_->address()}, {"path", std::string("/metrics")}});
  }
  self->server_->GetHealthCheckService()->SetServingStatus(true);
  Log(LogLevel::kInfo, "serving",
      {{"address", self->address()},
       {"workers", static_cast<long long>(c.workers)},
       {"queue_capacity", static_cast<long long>(c.queue_capacity)},
       {"tls", !c.tls_cert.empty()},
       {"mutual_tls", !c.tls_client_ca.empty()},
       {"token", !c.auth_token.empty()}});
  return self;
}

GraspdServer::~GraspdServer() {
  if (metrics_http_) metrics_http_->Stop();
  if (server_) {
    server_->Shutdown(std::chrono::system_clock::now());
    server_->Wait();
  }
  if (pool_) pool_->Stop();
}

std::string GraspdServer::metrics_address() const {
  return metrics_http_ ? metrics_http_->address() : std::string();
}

std::string GraspdServer::address() const {
  const std::string host = config_.listen.substr(0, config_.listen.rfind(':'));
  return Cat(host, ":", port_);
}

void GraspdServer::BeginShutdown() {
  if (!server_) return;
  server_->GetHealthCheckService()->SetServingStatus(false);
  Log(LogLevel::kInfo, "shutting down", {{"grace_period_s", config_.grace_period_s}});
  const auto deadline =
      std::chrono::system_clock::now() +
      std::chrono::milliseconds(static_cast<long long>(config_.grace_period_s * 1000.0));
  server_->Shutdown(deadline);
}

void GraspdServer::Wait() {
  if (server_) server_->Wait();
  if (metrics_http_) metrics_http_->Stop();
  if (pool_) pool_->Stop();
}

}  // namespace graspd::service
