// graspd/server/service/metrics_http.cpp
#include "server/service/metrics_http.h"

#include <civetweb.h>

#include <cstring>
#include <mutex>
#include <vector>

#include "server/common/strings.h"
#include "server/service/logging.h"

namespace graspd::service {
namespace {

// civetweb reports start-up errors through its log callback, with no connection to tell which
// server they belong to; Start runs on one thread at a time (under this mutex) and reads them.
std::mutex start_mutex;
std::string start_error;

int LogCivetweb(const struct mg_connection* connection, const char* message) {
  if (connection == nullptr) {
    start_error = message ? message : "";
  } else {
    Log(LogLevel::kWarning, "metrics http", {{"message", std::string(message ? message : "")}});
  }
  return 1;  // handled: civetweb prints nothing itself
}

// An error reply with a short text body. Not mg_send_http_error: civetweb 1.15 formats its
// va_list twice there, which crashes (seen as SIGSEGV in vsnprintf on a 404).
void Reply(mg_connection* connection, int status, const std::string& body,
           const char* allow = nullptr) {
  mg_response_header_start(connection, status);
  mg_response_header_add(connection, "Content-Type", "text/plain; charset=utf-8", -1);
  mg_response_header_add(connection, "Content-Length", std::to_string(body.size()).c_str(), -1);
  if (allow != nullptr) mg_response_header_add(connection, "Allow", allow, -1);
  mg_response_header_send(connection);
  mg_write(connection, body.data(), body.size());
}

}  // namespace

absl::StatusOr<std::unique_ptr<MetricsHttpServer>> MetricsHttpServer::Start(
    const std::string& listen, const MetricsRegistry& registry) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos) {
    return absl::InvalidArgumentError(Cat("metrics_listen '", listen, "' is not host:port"));
  }
  std::string host = listen.substr(0, colon);
  constexpr unsigned kIpv6Feature = 8;  // MG_FEATURES_IPV6
  if (host.rfind('[', 0) == 0 && mg_check_feature(kIpv6Feature) == 0) {
    return absl::FailedPreconditionError(
        Cat("cannot serve metrics on ", listen,
            ": this civetweb is built without IPv6; use an IPv4 address such as 0.0.0.0"));
  }
  // civetweb takes numeric addresses only.
  const std::string bind_host = host == "localhost" ? "127.0.0.1" : host;
  const std::string ports = Cat(bind_host, ":", listen.substr(colon + 1));
  std::unique_ptr<MetricsHttpServer> self(new MetricsHttpServer(host, registry));

  static std::once_flag init;
  std::call_once(init, [] { mg_init_library(0); });
  const char* options[] = {
      "listening_ports", ports.c_str(),       "num_threads", "2",    "request_timeout_ms",
      "10000",           "enable_keep_alive", "no",          nullptr};
  mg_callbacks callbacks;
  std::memset(&callbacks, 0, sizeof callbacks);
  callbacks.log_message = LogCivetweb;
  {
    std::lock_guard lock(start_mutex);
    start_error.clear();
    self->context_ = mg_start(&callbacks, self.get(), options);
    if (self->context_ == nullptr) {
      return absl::FailedPreconditionError(
          Cat("cannot serve metrics on ", listen, ": ",
              start_error.empty() ? "civetweb refused to start" : start_error));
    }
  }
  mg_set_request_handler(self->context_, "/", &MetricsHttpServer::HandleRequest, self.get());
  mg_server_port bound[4];
  const int count = mg_get_server_ports(self->context_, 4, bound);
  if (count < 1 || bound[0].port <= 0) {
    return absl::FailedPreconditionError(
        Cat("cannot serve metrics on ", listen, ": civetweb reports no listening port"));
  }
  self->port_ = bound[0].port;
  return self;
}

MetricsHttpServer::~MetricsHttpServer() {
  Stop();
}

void MetricsHttpServer::Stop() {
  if (context_ != nullptr) {
    mg_stop(context_);
    context_ = nullptr;
  }
}

std::string MetricsHttpServer::address() const {
  return Cat(host_, ":", port_);
}

int MetricsHttpServer::HandleRequest(mg_connection* connection, void* self_pointer) {
  const auto& self = *static_cast<const MetricsHttpServer*>(self_pointer);
  const mg_request_info* request = mg_get_request_info(connection);
  const std::string uri = request->local_uri ? request->local_uri : "";
  const std::string method = request->request_method ? request->request_method : "";
  if (uri != "/metrics") {
    Reply(connection, 404, "graspd serves metrics at /metrics only\n");
    return 404;
  }
  if (method != "GET" && method != "HEAD") {
    Reply(connection, 405, "GET or HEAD /metrics\n", "GET, HEAD");
    return 405;
  }
  const std::string body = self.registry_.Render();
  mg_send_http_ok(connection, kMetricsContentType, static_cast<long long>(body.size()));
  if (method == "GET") mg_write(connection, body.data(), body.size());
  return 200;
}

}  // namespace graspd::service
