// graspd/client/local_server.h: a graspd process started for the duration of one command.
//
// With no --server, graspctl runs its own graspd (the embedded default); tests and benchmarks
// reuse this class. Start: `graspd --listen 127.0.0.1:0 ARGS...`; graspd picks a free port and
// prints `graspd listening on 127.0.0.1:PORT` on stdout when ready; we then wait for
// grpc.health.v1 to say SERVING. Stop: SIGTERM (graspd drains its work), wait up to the grace
// period, then SIGKILL. graspd's stderr (and the rest of its stdout) go to a log file, kept
// when graspd fails and shown in the error. The child gets PR_SET_PDEATHSIG(SIGTERM): if the
// thread that started it dies (kill -9 of graspctl) graspd is told to stop too, so start it
// from a thread that lives as long as the server should (the main thread).
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "client/exit_codes.h"

namespace graspd::client {

struct LocalServerOptions {
  std::string binary;                   // empty: FindGraspdBinary("")
  std::vector<std::string> extra_args;  // passed to graspd after --listen
  double start_timeout_s = 60.0;        // until the listening line and SERVING
  double stop_grace_s = 10.0;           // SIGTERM to SIGKILL
  std::string log_path;                 // empty: a temporary file, removed after a clean stop
};

// The graspd executable: `explicit_path` if given, else $GRASPD_BINARY, else `graspd` next to
// this executable, else ../server/graspd from it (the build tree), else graspd on PATH.
// @throws CommandError(kExitLocalServer) listing the places tried.
std::string FindGraspdBinary(const std::string& explicit_path);

class LocalServer {
 public:
  // Starts graspd and waits until it serves. @throws CommandError(kExitLocalServer) with the
  // reason and the end of graspd's log.
  explicit LocalServer(LocalServerOptions options);
  ~LocalServer();  // Stop()
  LocalServer(const LocalServer&) = delete;
  LocalServer& operator=(const LocalServer&) = delete;

  const std::string& address() const { return address_; }  // "127.0.0.1:PORT"
  pid_t pid() const { return pid_; }
  const std::string& log_path() const { return log_path_; }

  // SIGTERM, then SIGKILL after the grace period. Returns the wait status (see waitpid(2));
  // idempotent.
  int Stop();

 private:
  void Start();
  std::string LogTail() const;

  LocalServerOptions options_;
  std::string address_;
  std::string log_path_;
  bool remove_log_ = false;
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  int log_fd_ = -1;
  int wait_status_ = 0;
  std::thread drain_;  // copies graspd's stdout to the log after the listening line
};

}  // namespace graspd::client
