#include "client/channel.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include "client/exit_codes.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

std::string ReadPem(const std::string& path, const char* flag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(Cat(flag, " '", path, "': cannot read the file"));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::shared_ptr<grpc::Channel> MakeChannel(const ChannelTarget& target, const TlsFiles& tls) {
  grpc::ChannelArguments arguments;
  arguments.SetServiceConfigJSON(kRoundRobinServiceConfig);
  arguments.SetMaxReceiveMessageSize(-1);
  arguments.SetMaxSendMessageSize(-1);
  // Each channel its own connections: two channels to the same server in one process (tests,
  // health checks per endpoint) must not share a failing subchannel.
  arguments.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  if (tls.enabled()) {
    if (tls.cert_file.empty() != tls.key_file.empty()) {
      throw UsageError("--tls-cert and --tls-key go together (mutual TLS)");
    }
    grpc::SslCredentialsOptions options;
    if (!tls.ca_file.empty()) options.pem_root_certs = ReadPem(tls.ca_file, "--tls-ca");
    if (!tls.cert_file.empty()) {
      options.pem_cert_chain = ReadPem(tls.cert_file, "--tls-cert");
      options.pem_private_key = ReadPem(tls.key_file, "--tls-key");
    }
    credentials = grpc::SslCredentials(options);
    const std::string& name = tls.server_name.empty() ? target.tls_host : tls.server_name;
    // An ipv4:/ipv6: list has no host name of its own to check the certificate against.
    if (!name.empty()) arguments.SetSslTargetNameOverride(name);
  } else {
    credentials = grpc::InsecureChannelCredentials();
  }
  return grpc::CreateCustomChannel(target.target, credentials, arguments);
}

void CallOptions::Apply(grpc::ClientContext* context) const {
  if (timeout_s > 0.0) {
    context->set_deadline(std::chrono::system_clock::now() +
                          std::chrono::duration_cast<std::chrono::system_clock::duration>(
                              std::chrono::duration<double>(timeout_s)));
  }
  if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
}

std::string StatusCodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return Cat("CODE_", static_cast<int>(code));
  }
}

std::string FormatStatus(const grpc::Status& status) {
  std::string text = StatusCodeName(status.error_code());
  if (!status.error_message().empty()) text += ": " + status.error_message();
  return text;
}

}  // namespace graspd::client
