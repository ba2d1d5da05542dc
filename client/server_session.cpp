#include "client/server_session.h"

#include <cstdio>

#include "client/exit_codes.h"

namespace graspd::client {

ServerSession::ServerSession(const GlobalOptions& options, double default_timeout_s)
    : options_(options) {
  CallOptions call{options.timeout_s > 0.0 ? options.timeout_s : default_timeout_s, options.token};
  TlsFiles tls = options.tls;
  if (options.servers.empty()) {
    if (tls.enabled())
      throw UsageError("--tls-* options need --server (a local graspd has no TLS)");
    LocalServerOptions local_options;
    local_options.binary = options.graspd_binary;
    local_options.extra_args = options.graspd_args;
    local_options.log_path = options.graspd_log;
    local_ = std::make_unique<LocalServer>(local_options);
    if (!options.quiet) {
      std::fprintf(stderr, "graspctl: started a local graspd (pid %d) at %s\n",
                   static_cast<int>(local_->pid()), local_->address().c_str());
    }
    target_ = ChannelTarget{local_->address(), {local_->address()}, ""};
  } else {
    target_ = ResolveTarget(options.servers);
  }
  client_ = std::make_unique<GraspClient>(MakeChannel(target_, tls), call);
}

ServerSession::~ServerSession() {
  StopLocal();
}

void ServerSession::StopLocal() {
  if (!local_) return;
  // Close our connection first: a server draining on SIGTERM may wait for open connections.
  client_.reset();
  local_->Stop();
  local_.reset();
}

}  // namespace graspd::client
