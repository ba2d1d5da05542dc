// graspd/client/server_session.h: the server a graspctl command talks to.
//
// Either the servers of --server (one channel, round_robin over all of them) or, with no
// --server, a local graspd started for the command (local_server.h) and stopped when the
// session ends.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "client/channel.h"
#include "client/grasp_client.h"
#include "client/local_server.h"

namespace graspd::client {

struct GlobalOptions {
  std::vector<std::string> servers;  // --server (repeatable, comma lists)
  double timeout_s = 0.0;            // --timeout; 0: the command's default
  TlsFiles tls;
  std::string token;
  std::string graspd_binary;             // --graspd
  std::vector<std::string> graspd_args;  // --graspd-arg
  std::string graspd_log;                // --graspd-log
  bool quiet = false;
};

class ServerSession {
 public:
  // @throws CommandError: kExitUsage for bad flags, kExitLocalServer if graspd cannot start.
  ServerSession(const GlobalOptions& options, double default_timeout_s);
  ~ServerSession();

  const GraspClient& client() const { return *client_; }
  const ChannelTarget& target() const { return target_; }
  const std::shared_ptr<grpc::Channel>& channel() const { return client_->channel(); }
  const CallOptions& call_options() const { return client_->call_options(); }
  const GlobalOptions& options() const { return options_; }
  bool is_local() const { return local_ != nullptr; }
  // Stops a local graspd now (idempotent; the destructor does it otherwise). Ends the session:
  // client() must not be used afterwards.
  void StopLocal();

 private:
  GlobalOptions options_;
  std::unique_ptr<LocalServer> local_;
  ChannelTarget target_;
  std::unique_ptr<GraspClient> client_;
};

}  // namespace graspd::client
